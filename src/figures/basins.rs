//! Basin maps as pictures: one panel per mode, side by side. `basins` draws them alone; the
//! figure set and the report include them.

use image::RgbaImage;

use super::painter::Painter;
use super::study::Study;
use super::FigureOptions;
use vortex_apf_gpu::evaluator::Evaluator;
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::{Bounds, FieldMode, Scene};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::{render_field, Layer, Layers, RenderError, Scale, Style};
use vortex_apf_viewer::overlays::basin_figure;

/// Starts along the scene's longer side: enough to show the thin failure lines, quick on a CPU.
const BASIN_CELLS: u32 = 160;

/// The basin map of `scene` in each of `modes` (in the scene's direction), with the scene each
/// was traced in.
pub fn basin_maps(
    evaluator: &Evaluator,
    scene: &Scene,
    spec: GridSpec,
    modes: &[FieldMode],
) -> Result<Vec<(Scene, BasinMap)>, RenderError> {
    modes
        .iter()
        .map(|&mode| {
            let mut s = scene.clone();
            s.field.mode = mode;
            let map = evaluator.basins(&s, spec)?;
            Ok((s, map))
        })
        .collect()
}

/// The maps side by side, one square panel of `panel` pixels each.
pub fn basins_image(
    ctx: &GpuContext,
    maps: &[(Scene, BasinMap)],
    panel: u32,
) -> Result<RgbaImage, RenderError> {
    if maps.is_empty() {
        return Err(RenderError::BadInput("no basin maps to draw".into()));
    }
    let panels = maps
        .iter()
        .map(|(s, map)| {
            let extent = extent_of(s.bounds)?;
            render_field(
                ctx,
                &basin_figure(&extent, s, map),
                &basin_style(),
                panel,
                panel,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(side_by_side(&panels))
}

/// A grid that gives a panel its axes over `bounds`; its values are never drawn.
pub fn extent_of(bounds: Bounds) -> Result<FieldGrid, RenderError> {
    let spec = GridSpec::new(bounds, 2, 2).map_err(|e| RenderError::BadInput(e.to_string()))?;
    Ok(FieldGrid::zeroed(spec))
}

/// What a basin panel draws: the outcomes in place of the heatmap, the bodies, the goal, axes,
/// title and the legend of shares.
pub fn basin_style() -> Style {
    Style {
        layers: Layers::NONE
            .with(Layer::Heatmap)
            .with(Layer::Obstacles)
            .with(Layer::Endpoints)
            .with(Layer::Axes)
            .with(Layer::Title)
            .with(Layer::Legend),
        scale: Scale::Linear,
        ..Style::default()
    }
}

/// Basin map cells over `bounds`, `longer` along its longer side.
pub fn basin_spec(bounds: Bounds, longer: u32) -> Result<GridSpec, RenderError> {
    let size = bounds.size();
    let side = |v: f64| ((longer as f64 * v / size.max_element()).round() as u32).max(2);
    GridSpec::new(bounds, side(size.x), side(size.y))
        .map_err(|e| RenderError::BadInput(e.to_string()))
}

/// The paper's modes, which the report's basin figure compares (the remedies have figures of
/// their own).
const PAPER_MODES: [FieldMode; 3] = [
    FieldMode::Conventional,
    FieldMode::Vortex,
    FieldMode::Hybrid,
];

/// The report's basin figure: every mode of the paper on the scene.
pub(super) fn basins(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let spec = basin_spec(s.scene.bounds, BASIN_CELLS)?;
    let maps = basin_maps(&p.evaluator, &s.scene, spec, &PAPER_MODES)?;
    basins_image(&p.ctx, &maps, o.size.1 * 2 / 3)
}

pub(super) fn basins_caption(s: &Study) -> String {
    format!(
        "Where each planner works from: a robot started at each of {BASIN_CELLS} starts along the \
         longer side of the world, run with the scene's planner settings, coloured by how it \
         ended (lighter: fewer steps). Vortex and hybrid modes turn {}; each legend gives the \
         share of starts per outcome. Thin lines of failure are starts aligned with an obstacle \
         and the goal; a band that ends at the iteration limit is robots circling an obstacle.",
        s.scene.field.direction
    )
}
