//! Basin maps as pictures: one panel per mode, side by side. The `basins` command draws them
//! alone; the figure set, the report and the remedies include them.

use image::RgbaImage;

use vortex_apf_gpu::evaluator::Evaluator;
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::{Bounds, FieldMode, Scene};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::{
    offscreen, render_field_on, FigureRenderer, Layer, Layers, RenderError, Scale, Style,
};
use vortex_apf_viewer::overlays::basin_figure;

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
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    basins_image_on(ctx, &renderer, maps, panel)
}

/// [`basins_image`] drawn by a renderer already built (a figure set's).
pub fn basins_image_on(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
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
            // Every robot starts at the scene's time: its bodies are drawn where they are then.
            let snapshot = s.snapshot();
            let figure = basin_figure(&extent, &snapshot, map);
            render_field_on(ctx, renderer, &figure, &basin_style(), panel, panel)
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
