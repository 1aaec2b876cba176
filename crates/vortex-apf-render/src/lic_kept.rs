//! An animation's LIC texture, kept from one frame to the next. On a software adapter the LIC
//! pass is most of a moving scene's frame, yet a moving body changes the field only near it:
//! the texture is drawn into a figure-sized float texture only where
//! [`LicLayer::changed_since`] says it may have changed, and every frame composites the whole
//! of it over its heatmap with the blend the LIC pass draws with. The kept texels are the bits
//! of the LIC shader's outputs, so each frame has the pixels that drawing the layer afresh gives.

use wgpu::util::DeviceExt;

use super::lic::LicLayer;
use super::lic_pass::{lic_pipelines, look_index, LicFrame, LicPass, BLENDS};
use super::pipelines::Viewport;
use super::RenderError;

/// Holds the bits of the LIC shader's outputs: every adapter renders to it, where some (GL)
/// cannot render to `Rgba32Float`.
const KEPT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;
/// Largest figure side kept: at 16 bytes a pixel, 256 MiB at the most.
const MAX_KEPT_SIDE: u32 = 4096;

pub struct KeptLic {
    size: [u32; 2],
    view: wgpu::TextureView,
    /// The kept texture, bound for `composite`.
    group: wgpu::BindGroup,
    /// The whole figure as the viewport, for drawing into the kept texture.
    viewport_group: wgpu::BindGroup,
    /// Drawing a layer into the kept texture: tinting, then grey.
    store: Vec<wgpu::RenderPipeline>,
    /// Compositing the kept texture into the figure with the LIC pass' blends: tinting, then
    /// grey.
    composite: Vec<wgpu::RenderPipeline>,
    /// The layer the kept texture shows.
    shown: Option<LicLayer>,
}

impl KeptLic {
    /// A kept texture for `size` figures drawn into targets of `format` by `lic`'s renderer,
    /// whose viewport bind group `viewport` lays out; `None` for a figure too large to keep
    /// (beyond [`MAX_KEPT_SIDE`] or the adapter's texture side), which is drawn afresh.
    pub(crate) fn new(
        device: &wgpu::Device,
        lic: &LicPass,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
        size: [u32; 2],
    ) -> Option<KeptLic> {
        let side = device.limits().max_texture_dimension_2d.min(MAX_KEPT_SIDE);
        if size.iter().any(|&s| s == 0 || s > side) {
            return None;
        }
        let view = kept_texture(device, size).create_view(&Default::default());
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kept lic"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 3,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kept lic"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 3,
                resource: wgpu::BindingResource::TextureView(&view),
            }],
        });
        let stores = [("fs_tint_kept", None), ("fs_grey_kept", None)];
        let composites = BLENDS.map(|blend| ("fs_kept", Some(blend)));
        Some(KeptLic {
            size,
            view,
            group,
            viewport_group: whole_figure(device, viewport, size, format.is_srgb()),
            store: lic_pipelines(device, viewport, lic.layout(), KEPT_FORMAT, &stores),
            composite: lic_pipelines(device, viewport, &layout, format, &composites),
            shown: None,
        })
    }

    /// The figure size this texture is kept for.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Brings the kept texture up to `layer`, drawing it where it changed, and returns the
    /// frame that composites the texture into the figure.
    pub(crate) fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lic: &LicPass,
        layer: &LicLayer,
        chunk_bytes: u64,
    ) -> Result<LicFrame, RenderError> {
        let look = look_index(layer);
        if let Some(area) = self.stale_area(layer) {
            let frame = lic.prepare_for(device, queue, layer, &self.store[look], chunk_bytes)?;
            self.redraw(device, queue, &frame, area);
            self.shown = Some(layer.clone());
        }
        let pipeline = self.composite[look].clone();
        LicFrame::new(device, pipeline, self.group.clone(), layer, chunk_bytes)
    }

    /// The pixels (x, y, width, height) where the kept texture may differ from `layer`'s: all of
    /// the plot at first, then what changed since the layer shown; `None` when nothing did.
    fn stale_area(&self, layer: &LicLayer) -> Option<[u32; 4]> {
        let area = match &self.shown {
            Some(shown) => layer.changed_since(shown)?,
            None => layer.to_px.rect,
        };
        let [w, h] = self.size.map(|s| s as f32);
        let (x0, x1) = (area.x.floor().max(0.0), area.right().ceil().min(w));
        let (y0, y1) = (area.y.floor().max(0.0), area.bottom().ceil().min(h));
        (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0].map(|v| v as u32))
    }

    /// Draws `frame` into the kept texture within `area` (x, y, width, height), keeping the
    /// rest.
    fn redraw(&self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &LicFrame, area: [u32; 4]) {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("kept lic"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("kept lic"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let [x, y, w, h] = area;
            pass.set_scissor_rect(x, y, w, h);
            pass.set_bind_group(0, &self.viewport_group, &[]);
            frame.draw(&mut pass);
        }
        queue.submit([encoder.finish()]);
    }
}

/// The kept texture: drawn into, and read by the compositing pass.
fn kept_texture(device: &wgpu::Device, [width, height]: [u32; 2]) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("kept lic"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: KEPT_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

/// A viewport bind group showing the whole `size` figure, with the output convention of the
/// figure's own targets (`linear_output` for an sRGB one), so the kept texels are what the LIC
/// pass would blend there.
fn whole_figure(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    size: [u32; 2],
    linear_output: bool,
) -> wgpu::BindGroup {
    let viewport = Viewport {
        origin: [0.0; 2],
        size: size.map(|s| s as f32),
        linear_output: linear_output as u32,
        _pad: [0; 3],
    };
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("kept lic viewport"),
        contents: bytemuck::bytes_of(&viewport),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kept lic viewport"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    })
}
