//! The page's device: WebGPU when the browser offers an adapter (the field from the same WGSL
//! kernels as the desktop), else WebGL2 (drawing only; the field from the f64 CPU reference
//! compiled to wasm). Chosen once when the page opens; the page says which.

use vortex_apf_gpu::{BasinPipeline, FieldPipeline, GpuContext, GpuError, Kernel, Needs};
use vortex_apf_model::basins::{basins_cpu, BasinMap};
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::Scene;
use vortex_apf_render::draw_list::DrawList;
use vortex_apf_render::{FigureRenderer, RenderError};
use web_sys::HtmlCanvasElement;

/// Which path the page is on; `#backend` shows its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    WebGpu,
    WebGl2,
}

impl Path {
    pub fn name(self) -> &'static str {
        match self {
            Path::WebGpu => "webgpu",
            Path::WebGl2 => "webgl2",
        }
    }
}

/// The WGSL kernels, on the WebGPU path only.
struct Kernels {
    field: FieldPipeline,
    basins: BasinPipeline,
}

pub struct Gfx {
    pub path: Path,
    /// Kept for the page's life: in the browser the device stops working once its instance is
    /// dropped.
    _instance: wgpu::Instance,
    pub ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: FigureRenderer,
    kernels: Option<Kernels>,
}

impl Gfx {
    /// Opens WebGPU on `canvas`, or WebGL2 when the browser has no WebGPU adapter.
    pub async fn open(canvas: &HtmlCanvasElement) -> Result<Gfx, String> {
        let webgpu = instance(wgpu::Backends::BROWSER_WEBGPU);
        let options = wgpu::RequestAdapterOptions::default();
        // Only ask for WebGPU where the browser defines it: the instance would otherwise fall
        // through to WebGL on its own, and a canvas holds one kind of context for good.
        let adapter = match has_navigator_gpu() {
            true => webgpu.request_adapter(&options).await.ok(),
            false => None,
        };
        let (instance, path) = match adapter {
            Some(_) => (webgpu, Path::WebGpu),
            None => (instance(wgpu::Backends::GL), Path::WebGl2),
        };
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| format!("cannot draw on the canvas: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("no {} adapter: {e}", path.name()))?;
        let needs = match path {
            Path::WebGpu => Needs::Compute,
            Path::WebGl2 => Needs::Drawing,
        };
        let ctx = GpuContext::open(&adapter, needs)
            .await
            .map_err(|e| e.to_string())?;
        let mut config = surface
            .get_default_config(&adapter, canvas.width().max(1), canvas.height().max(1))
            .ok_or_else(|| format!("`{}` cannot draw on this canvas", ctx.info.name))?;
        // As on the desktop: the renderer writes sRGB-encoded colours itself.
        let formats = surface.get_capabilities(&adapter).formats;
        if let Some(plain) = formats.iter().find(|f| !f.is_srgb()) {
            config.format = *plain;
        }
        surface.configure(&ctx.device, &config);
        let renderer = FigureRenderer::new(&ctx.device, config.format);
        let kernels = (path == Path::WebGpu).then(|| Kernels {
            field: FieldPipeline::new(&ctx),
            basins: BasinPipeline::new(&ctx),
        });
        Ok(Gfx {
            path,
            _instance: instance,
            ctx,
            surface,
            config,
            renderer,
            kernels,
        })
    }

    /// The canvas size the surface is configured for.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// U_t and F_t over `spec`: the WGSL kernel on WebGPU, the f64 reference on WebGL2.
    pub async fn field(&self, scene: &Scene, spec: GridSpec) -> Result<FieldGrid, GpuError> {
        match &self.kernels {
            Some(k) => {
                k.field
                    .compute_async(&self.ctx, scene, spec, Kernel::Binned)
                    .await
            }
            None => Ok(FieldGrid::cpu(scene, spec)),
        }
    }

    /// The basin map over `spec`, on the same path as the field (the kernel steps a unicycle's
    /// robots in lockstep, as a moving scene's).
    pub async fn basins(&self, scene: &Scene, spec: GridSpec) -> Result<BasinMap, GpuError> {
        match &self.kernels {
            Some(k) => k.basins.compute_async(&self.ctx, scene, spec).await,
            None => Ok(basins_cpu(scene, spec)),
        }
    }

    /// Draws `list` on the canvas (the browser shows it when the current task ends). False when
    /// the canvas had no frame to give this time (the caller draws again next frame).
    pub fn draw(&self, list: &DrawList) -> Result<bool, String> {
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err("validation error while acquiring a frame".into())
            }
            _ => {
                self.surface.configure(&self.ctx.device, &self.config);
                return Ok(false);
            }
        };
        let prepared = self
            .renderer
            .prepare(&self.ctx.device, &self.ctx.queue, list)
            .map_err(|e: RenderError| e.to_string())?;
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("page frame"),
            });
        let size = [self.config.width, self.config.height];
        self.renderer.draw(
            &self.ctx.queue,
            &mut encoder,
            &view,
            size,
            [0, 0],
            &prepared,
        );
        self.ctx.queue.submit([encoder.finish()]);
        self.ctx.queue.present(texture);
        self.ctx.check().map_err(|e| e.to_string())?;
        Ok(true)
    }
}

fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = backends;
    wgpu::Instance::new(descriptor)
}

fn has_navigator_gpu() -> bool {
    let navigator = web_sys::window().map(|w| w.navigator());
    navigator.is_some_and(|n| {
        js_sys::Reflect::get(&n, &"gpu".into()).is_ok_and(|gpu| !gpu.is_undefined())
    })
}
