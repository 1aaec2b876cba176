//! One GPU device, the field evaluator and the renderers, made once and shared by every figure
//! of a set (building pipelines is the slow part on a software adapter).

use image::RgbaImage;

use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::Scene;
use vortex_apf_render::surface::{SurfaceFigure, SurfaceRenderer};
use vortex_apf_render::{
    field_draw_list, offscreen, DrawList, FieldFigure, FigureRenderer, RenderError, Style,
    DEFAULT_TILE,
};

pub struct Painter {
    pub ctx: GpuContext,
    /// Who fills field grids and traces basin maps, on this painter's device.
    pub evaluator: Evaluator,
    figures: FigureRenderer,
    surfaces: SurfaceRenderer,
}

impl Painter {
    /// Opens the device. The figures are drawn on it whatever `backend` says; `backend` only
    /// picks who computes the field grids.
    pub fn new(backend: Backend) -> Result<Painter, RenderError> {
        Ok(Painter::on(GpuContext::headless()?, backend))
    }

    /// A painter on a device already open.
    pub fn on(ctx: GpuContext, backend: Backend) -> Painter {
        Painter {
            figures: FigureRenderer::new(&ctx.device, offscreen::FORMAT),
            surfaces: SurfaceRenderer::new(&ctx.device),
            evaluator: Evaluator::on(&ctx, backend),
            ctx,
        }
    }

    /// The scene's field over its bounds, `cells` along the longer side.
    pub fn grid(&self, scene: &Scene, cells: u32) -> Result<FieldGrid, RenderError> {
        let size = scene.bounds.size();
        let scale = cells as f64 / size.max_element();
        let spec = GridSpec::new(
            scene.bounds,
            ((size.x * scale).round() as u32).max(2),
            ((size.y * scale).round() as u32).max(2),
        )
        .map_err(|e| RenderError::BadInput(e.to_string()))?;
        Ok(self.evaluator.field(scene, spec)?)
    }

    pub fn field(
        &self,
        figure: &FieldFigure,
        style: &Style,
        size: (u32, u32),
    ) -> Result<RgbaImage, RenderError> {
        self.list(&field_draw_list(figure, style, size.0, size.1)?)
    }

    /// A field figure with `extra` drawn into its list before rendering (numbers, guide lines).
    pub fn field_with(
        &self,
        figure: &FieldFigure,
        style: &Style,
        size: (u32, u32),
        extra: impl FnOnce(&mut DrawList),
    ) -> Result<RgbaImage, RenderError> {
        let mut list = field_draw_list(figure, style, size.0, size.1)?;
        extra(&mut list);
        self.list(&list)
    }

    pub fn surface(
        &self,
        figure: &SurfaceFigure,
        size: (u32, u32),
    ) -> Result<RgbaImage, RenderError> {
        self.surfaces
            .render(&self.ctx, &self.figures, figure, size.0, size.1)
    }

    /// The figures' renderer, for drawing code that takes one.
    pub fn renderer(&self) -> &FigureRenderer {
        &self.figures
    }

    fn list(&self, list: &DrawList) -> Result<RgbaImage, RenderError> {
        let frame = self
            .figures
            .prepare(&self.ctx.device, &self.ctx.queue, list)?;
        offscreen::render_tiled(&self.ctx, &self.figures, &frame, DEFAULT_TILE)
    }
}
