//! Figures 7 and 8 and the comparison: the planners' paths over the total potential, with the
//! obstacles numbered clear of what is drawn.

use glam::DVec2;
use image::RgbaImage;

use super::{number_obstacles, outcome_title, outcome_words, panel_of_two};
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::{SceneVariants, Study, COMPARED};
use vortex_apf_model::planner::PlanResult;
use vortex_apf_model::scene::{Direction, FieldMode};
use vortex_apf_render::figure::{FieldFigure, MarkerKind};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::{Layer, Layers, RenderError, Style};
use vortex_apf_viewer::overlays::{plan_label, scene_figure};

pub(crate) fn conventional(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let direction = s.scene.field.direction;
    path_panel(
        p,
        s,
        o,
        o.size,
        FieldMode::Conventional,
        direction,
        "Conventional APF",
    )
}

pub(crate) fn conventional_caption(s: &Study) -> String {
    let r = s.plan(FieldMode::Conventional, s.scene.field.direction);
    let near = nearest_obstacle(r)
        .map(|(k, c)| format!(", {c:.1} from obstacle {k}"))
        .unwrap_or_default();
    format!(
        "Path of conventional APF (red) over the total potential, with the conventional force's \
         directions as arrows: it {}{near}. Saddles of the field are orange diamonds.",
        outcome_words(r)
    )
}

pub(crate) fn vortex(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let size = panel_of_two(o.size);
    let panel = |direction, title| path_panel(p, s, o, size, FieldMode::Vortex, direction, title);
    let cw = panel(Direction::Cw, "Vortex APF, clockwise")?;
    let ccw = panel(Direction::Ccw, "Vortex APF, counter-clockwise")?;
    Ok(side_by_side(&[cw, ccw]))
}

pub(crate) fn vortex_caption(s: &Study) -> String {
    let describe = |direction: Direction, words: &str| {
        let r = s.plan(FieldMode::Vortex, direction);
        let passes = s
            .blocking_obstacle()
            .and_then(|blocking| {
                nearest_obstacle_except(r, blocking).map(|(k, _)| {
                    format!(", passing obstacle {} on obstacle {k}'s side", blocking + 1)
                })
            })
            .unwrap_or_default();
        format!(
            "turning {words} ({}) it {}{passes}",
            direction,
            outcome_words(r)
        )
    };
    format!(
        "Paths of APF with the vortex field in place of the repulsion, with the vortex-mode \
         force as arrows: {}; {}.",
        describe(Direction::Cw, "clockwise"),
        describe(Direction::Ccw, "counter-clockwise")
    )
}

pub(crate) fn comparison(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene, o.grid)?;
    let plans: Vec<PlanResult> = COMPARED
        .iter()
        .map(|&(mode, direction)| s.plan(mode, direction).clone())
        .collect();
    // No arrows: the force differs from mode to mode, the potential does not.
    let style = Style {
        layers: Layers::default().without(Layer::Arrows),
        ..Style::default()
    };
    let mut fig = scene_figure(&grid, &s.scene, &plans, &style);
    fig.title = format!("Every planner on scene {}", s.scene.name);
    // The field's critical points depend on the mode; only the traps belong to every path.
    fig.markers.retain(|m| m.kind == MarkerKind::Trap);
    // The paths share their first stretch: nested bands keep every one of them in sight.
    fig.stacked_paths = true;
    let avoid = occupied(&fig);
    let bounds = s.scene.bounds;
    p.field_with(&fig, &style, o.size, |list| {
        number_obstacles(list, &s.scene, bounds, &avoid)
    })
}

pub(crate) fn comparison_caption(s: &Study) -> String {
    let lines: Vec<String> = COMPARED
        .iter()
        .map(|&(mode, direction)| {
            let r = s.plan(mode, direction);
            let name = plan_label(r);
            let name = name.split(':').next().unwrap_or_default().to_string();
            format!("{name} {}", outcome_words(r))
        })
        .collect();
    format!(
        "Every planner set-up on the same total potential: {}. The table below gives the \
         numbers.",
        lines.join("; ")
    )
}

/// One planner's path over the total potential, with that mode's force as arrows.
#[allow(clippy::too_many_arguments)]
fn path_panel(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
    size: (u32, u32),
    mode: FieldMode,
    direction: Direction,
    title: &str,
) -> Result<RgbaImage, RenderError> {
    let scene = s.scene.with_setup(mode, direction);
    let grid = p.grid(&scene, o.grid)?;
    let plan = s.plan(mode, direction).clone();
    let style = Style::default();
    let mut fig = scene_figure(&grid, &scene, std::slice::from_ref(&plan), &style);
    fig.title = format!("{title}: {}", outcome_title(&plan));
    let avoid = occupied(&fig);
    let bounds = scene.bounds;
    p.field_with(&fig, &style, size, |list| {
        number_obstacles(list, &scene, bounds, &avoid)
    })
}

/// Everything drawn on a field figure's plot that a label should not cover.
fn occupied(fig: &FieldFigure) -> Vec<DVec2> {
    let mut points: Vec<DVec2> = fig
        .paths
        .iter()
        .flat_map(|p| p.points.iter().copied())
        .collect();
    points.extend(fig.markers.iter().map(|m| m.position));
    points.extend(fig.start.iter().chain(fig.goal.iter()));
    points
}

/// The obstacle (numbered from 1) the path came closest to, and how close.
fn nearest_obstacle(r: &PlanResult) -> Option<(usize, f64)> {
    r.min_clearance
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &c)| (i + 1, c))
}

/// Like [`nearest_obstacle`], ignoring obstacle `skip` (counted from 0).
fn nearest_obstacle_except(r: &PlanResult, skip: usize) -> Option<(usize, f64)> {
    r.min_clearance
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != skip)
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &c)| (i + 1, c))
}
