//! The window's graphics: the window and its GPU surface opened, the field (and basin map)
//! recomputed when stale, each frame drawn to the surface, and screenshots of the last frame.

use std::sync::Arc;
use std::time::Instant;

use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::{App, Graphics, ViewerError};
use vortex_apf_gpu::evaluator::Evaluator;
use vortex_apf_gpu::GpuContext;
use vortex_apf_render::draw_list::DrawList;
use vortex_apf_render::{render_draw_list, write_png_atomic, FigureRenderer};
use vortex_apf_viewer::frame::{self, basin_spec, field_spec};

impl App {
    pub(super) fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Graphics, ViewerError> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("vortex-apf — {}", self.state.scene.name))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::NoDisplay(e.to_string()))?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::Surface(e.to_string()))?;
        let (ctx, adapter) = GpuContext::for_surface(&instance, &surface)?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| {
                ViewerError::Surface(format!("`{}` cannot present to this window", ctx.info.name))
            })?;
        // Frames are drawn only on change, so not waiting for vertical sync costs nothing at rest
        // and, on software drivers under X, saves about 10 ms a frame while dragging.
        config.present_mode = wgpu::PresentMode::AutoNoVsync;
        // The renderer writes sRGB-encoded colours itself; a plain UNORM target spares software
        // drivers a per-pixel encode and decode when blending, and looks the same.
        let formats = surface.get_capabilities(&adapter).formats;
        if let Some(plain) = formats.iter().find(|f| !f.is_srgb()) {
            config.format = *plain;
        }
        surface.configure(&ctx.device, &config);
        let renderer = FigureRenderer::new(&ctx.device, config.format);
        let evaluator = Evaluator::on(&ctx, self.options.backend);
        Ok(Graphics {
            window,
            surface,
            config,
            ctx,
            renderer,
            evaluator,
        })
    }

    /// Saves what the window shows: the last frame's draw list, drawn offscreen by the same
    /// renderer code, so it equals `render` of the same view.
    pub(super) fn save_screenshot(&self, path: &std::path::Path) -> Result<(), ViewerError> {
        let (Some(g), Some(list)) = (&self.gfx, &self.last_list) else {
            return Err(ViewerError::Io("nothing has been drawn yet".into()));
        };
        let image = render_draw_list(&g.ctx, list)?;
        write_png_atomic(&image, path)?;
        Ok(())
    }

    /// Recomputes the field for the current view, and the basin map when it is shown and
    /// nothing is being dragged (a map per mouse move would stall the drag).
    fn refresh_field(&mut self) -> Result<(), ViewerError> {
        let g = self.gfx.as_ref().expect("the window is open");
        let size = g.window.inner_size();
        let dragging = self.state.is_dragging();
        let spec = field_spec(self.state.camera.view, (size.width, size.height), dragging)
            .map_err(|e| ViewerError::Io(e.to_string()))?;
        // The field of the time shown; a basin map starts every robot at the scene's own time.
        self.grid = Some(g.evaluator.field(&self.state.now(), spec)?);
        let scene = &self.state.scene;
        self.basins = if self.state.show_basins && !self.state.is_dragging() {
            let basin_spec = basin_spec(spec).map_err(|e| ViewerError::Io(e.to_string()))?;
            Some(g.evaluator.basins(scene, basin_spec)?)
        } else {
            None
        };
        self.field_stale = false;
        Ok(())
    }

    fn draw_list(&self, width: u32, height: u32) -> Result<DrawList, ViewerError> {
        let grid = self
            .grid
            .as_ref()
            .expect("the field is computed before drawing");
        Ok(frame::draw_list(
            &self.state,
            grid,
            self.basins.as_ref(),
            width,
            height,
        )?)
    }

    pub(super) fn frame(&mut self) -> Result<(), ViewerError> {
        let begun = Instant::now();
        if self.field_stale {
            self.refresh_field()?;
        }
        let g = self.gfx.as_ref().expect("the window is open");
        let (width, height) = (g.config.width, g.config.height);
        let list = self.draw_list(width, height)?;
        let g = self.gfx.as_mut().expect("the window is open");
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                g.surface.configure(&g.ctx.device, &g.config);
                g.window.request_redraw();
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(ViewerError::Surface(
                    "validation error while acquiring a frame".into(),
                ))
            }
        };
        let prepared = g.renderer.prepare(&g.ctx.device, &g.ctx.queue, &list)?;
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = g
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer frame"),
            });
        g.renderer.draw(
            &g.ctx.queue,
            &mut encoder,
            &view,
            [width, height],
            [0, 0],
            &prepared,
        );
        g.ctx.queue.submit([encoder.finish()]);
        g.ctx.queue.present(texture);
        if self.options.bench_frames.is_some() {
            // Count the GPU's work in the frame time, not just its recording.
            g.ctx.wait()?;
            // And the tick before it: a swarm's step is part of what a frame costs.
            let tick = std::mem::take(&mut self.tick_ms);
            self.frame_times
                .push(begun.elapsed().as_secs_f64() * 1e3 + tick);
        }
        // A validation error or a lost device ends the session with its message.
        g.ctx.check()?;
        if let Some(plot) = list.plot {
            self.plot = plot;
        }
        self.last_list = Some(list);
        self.frames_drawn += 1;
        Ok(())
    }
}
