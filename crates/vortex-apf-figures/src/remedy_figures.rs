//! The two remedies figures: one row per scene, one panel per remedy — its field and path
//! (`remedies`), or its basin map (`remedies_basins`). A remedy that does not apply to a scene
//! gets a panel of the bare scene saying so; the caption gives the reason.

use image::RgbaImage;

use crate::basins::{basin_style, extent_of};
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::remedies::{RemedyRun, RemedyStudy, REMEDIES, REMEDY_BASIN_CELLS, REMEDY_SCENES};
use crate::study::Study;
use vortex_apf_model::planner::Outcome;
use vortex_apf_render::panels::{side_by_side, stacked};
use vortex_apf_render::{Layer, Layers, RenderError, Style};
use vortex_apf_viewer::overlays::{basin_figure, scene_figure};

/// One square panel's side: half the figure height asked for, so a row of seven stays legible.
fn panel_side(o: &FigureOptions) -> u32 {
    (o.size.1 / 2).max(64)
}

pub(crate) fn remedies(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let study = s.remedies(&p.evaluator)?;
    rows(study, |scene, run| match &run.result {
        Ok(result) => field_panel(p, o, scene, run, &result.plan),
        Err(_) => not_applicable(p, o, scene, run),
    })
}

pub(crate) fn remedies_basins(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let study = s.remedies(&p.evaluator)?;
    rows(study, |scene, run| match &run.result {
        Ok(result) => {
            let extent = extent_of(run.scene.bounds)?;
            let mut figure = basin_figure(&extent, &run.scene, &result.basins);
            figure.title = format!("{scene} — {}", run.variant.label());
            let side = panel_side(o);
            p.field(&figure, &basin_style(), (side, side))
        }
        Err(_) => not_applicable(p, o, scene, run),
    })
}

/// One row of panels per scene, `panel` drawing each run.
fn rows(
    study: &RemedyStudy,
    mut panel: impl FnMut(&str, &RemedyRun) -> Result<RgbaImage, RenderError>,
) -> Result<RgbaImage, RenderError> {
    let rows = study
        .scenes
        .iter()
        .map(|scene| {
            let panels = scene
                .runs
                .iter()
                .map(|run| panel(scene.name, run))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(side_by_side(&panels))
        })
        .collect::<Result<Vec<_>, RenderError>>()?;
    Ok(stacked(&rows))
}

/// What every remedy panel shows of its scene: the bodies, the map, start and goal, axes and
/// title.
fn scene_layers() -> Layers {
    Layers::NONE
        .with(Layer::Obstacles)
        .with(Layer::Map)
        .with(Layer::Endpoints)
        .with(Layer::Axes)
        .with(Layer::Title)
}

/// The variant's potential with its path and, where it stopped, the trap.
fn field_panel(
    p: &Painter,
    o: &FigureOptions,
    scene: &str,
    run: &RemedyRun,
    plan: &vortex_apf_model::planner::PlanResult,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&run.scene, o.grid)?;
    // Built without the markers layer, the figure holds no critical points, only the trap
    // marker (the one that matters here); drawn with it, that marker shows.
    let build = Style {
        layers: scene_layers()
            .with(Layer::Heatmap)
            .with(Layer::Arrows)
            .with(Layer::Paths),
        ..Style::default()
    };
    let draw = Style {
        layers: build.layers.with(Layer::Markers),
        ..build.clone()
    };
    let mut figure = scene_figure(&grid, &run.scene, std::slice::from_ref(plan), &build);
    figure.title = format!(
        "{scene} — {}: {}",
        run.variant.label(),
        plan.outcome.name().replace('_', " ")
    );
    let side = panel_side(o);
    p.field(&figure, &draw, (side, side))
}

/// The bare scene, titled with the variant that does not apply to it.
fn not_applicable(
    p: &Painter,
    o: &FigureOptions,
    scene: &str,
    run: &RemedyRun,
) -> Result<RgbaImage, RenderError> {
    let extent = extent_of(run.scene.bounds)?;
    let style = Style {
        layers: scene_layers(),
        ..Style::default()
    };
    let mut figure = scene_figure(&extent, &run.scene, &[], &style);
    figure.title = format!("{scene} — {}: does not apply", run.variant.label());
    let side = panel_side(o);
    p.field(&figure, &style, (side, side))
}

/// The remedies, named as `--modes` reads them.
fn remedy_names() -> String {
    REMEDIES
        .iter()
        .map(|v| v.label())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Why a variant was left out, once per variant that was (the reasons differ by scene).
fn left_out(study: &RemedyStudy) -> String {
    let reasons: Vec<String> = study
        .scenes
        .iter()
        .flat_map(|scene| {
            scene.runs.iter().filter_map(move |run| {
                run.result
                    .as_ref()
                    .err()
                    .map(|why| format!("{} on {}: {why}", run.variant.label(), scene.name))
            })
        })
        .collect();
    if reasons.is_empty() {
        String::new()
    } else {
        format!(" Left out: {}.", reasons.join("; "))
    }
}

pub(crate) fn remedies_caption(s: &Study) -> String {
    let Some(study) = s.remedies.get() else {
        return String::new();
    };
    let reached: Vec<String> = study
        .scenes
        .iter()
        .map(|scene| {
            let names: Vec<String> = scene
                .runs
                .iter()
                .filter(|r| {
                    r.result
                        .as_ref()
                        .is_ok_and(|r| r.plan.outcome == Outcome::Reached)
                })
                .map(|r| r.variant.label())
                .collect();
            format!(
                "on {} {}",
                scene.name,
                if names.is_empty() {
                    "none does".to_string()
                } else {
                    names.join(", ")
                }
            )
        })
        .collect();
    format!(
        "Every remedy from the scene's own start, one row per scene ({}), one panel per remedy \
         ({}), each over its own potential with its force's direction as arrows; a trap is \
         marked where a robot stopped. Reaching the goal: {}.{}",
        REMEDY_SCENES.join(", "),
        remedy_names(),
        reached.join("; "),
        left_out(study)
    )
}

pub(crate) fn remedies_basins_caption(s: &Study) -> String {
    let Some(study) = s.remedies.get() else {
        return String::new();
    };
    format!(
        "The basin map of every remedy on the same scenes: a robot started at each of \
         {REMEDY_BASIN_CELLS} starts along each scene's longer side, coloured by how it ended; \
         the legends give the shares, and the report's table the median path length against \
         A*.{}",
        left_out(study)
    )
}
