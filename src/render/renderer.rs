//! The figure renderer: four pipelines (heatmap, LIC, shapes, text) drawing a [`DrawList`] into any
//! colour target — an offscreen texture ([`super::offscreen`]) or, for a viewer, a window's
//! surface texture. Pipelines are made once per target format; each frame is uploaded with
//! [`FigureRenderer::prepare`] and drawn, a tile at a time, with [`FigureRenderer::draw`].

use bytemuck::{Pod, Zeroable};

use super::draw_list::{DrawList, HeatQuad, HeatmapLayer};
use super::heatmap_pass::{HeatmapFrame, HeatmapPass};
use super::instances::device_chunk_bytes;
use super::lic_pass::{LicFrame, LicPass};
use super::shape_pass::{ShapeFrame, ShapePass};
use super::text_pass::{TextFrame, TextPass};
use super::RenderError;

/// Prepended to every figure shader: the viewport uniform and the colour output convention.
pub const COMMON_SHADER: &str = include_str!("../../shaders/figure_common.wgsl");

/// The part of the figure a draw covers, in figure pixels. Mirrors `Viewport` in
/// shaders/figure_common.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Viewport {
    pub origin: [f32; 2],
    pub size: [f32; 2],
    pub linear_output: u32,
    pub _pad: [u32; 3],
}

pub struct FigureRenderer {
    format: wgpu::TextureFormat,
    /// Largest instance buffer uploaded at once; longer lists go in several.
    chunk_bytes: u64,
    viewport_buffer: wgpu::Buffer,
    viewport_group: wgpu::BindGroup,
    heatmap: HeatmapPass,
    lic: LicPass,
    shapes: ShapePass,
    text: TextPass,
}

/// A frame's data on the GPU, ready to draw any number of times and tiles.
pub struct PreparedFrame {
    pub width: u32,
    pub height: u32,
    background: wgpu::Color,
    heatmap: Option<HeatmapFrame>,
    lic: Option<LicFrame>,
    shapes: Option<ShapeFrame>,
    text: Option<TextFrame>,
}

impl FigureRenderer {
    /// Pipelines for targets of `format`. With an `*Srgb` format colours are decoded to linear
    /// before output, so the stored pixels are the same as with a plain `Rgba8Unorm` target.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> FigureRenderer {
        let viewport_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("figure viewport"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let viewport_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("figure viewport"),
            size: size_of::<Viewport>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let viewport_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("figure viewport"),
            layout: &viewport_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: viewport_buffer.as_entire_binding(),
            }],
        });
        FigureRenderer {
            format,
            chunk_bytes: device_chunk_bytes(device),
            heatmap: HeatmapPass::new(device, &viewport_layout, format),
            lic: LicPass::new(device, &viewport_layout, format),
            shapes: ShapePass::new(device, &viewport_layout, format),
            text: TextPass::new(device, &viewport_layout, format),
            viewport_buffer,
            viewport_group,
        }
    }

    /// This renderer with instance buffers of at most `bytes`: smaller chunks than the device
    /// needs, to check that drawing in chunks gives the same picture as drawing at once.
    pub fn with_chunk_bytes(mut self, bytes: u64) -> FigureRenderer {
        self.chunk_bytes = bytes;
        self
    }

    /// Uploads a frame: the heatmap's values and colormap, the LIC layer's directions, the
    /// shapes, and the glyph atlas.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        list: &DrawList,
    ) -> Result<PreparedFrame, RenderError> {
        let heatmap = match &list.heatmap {
            Some(layer) if !list.heat_quads.is_empty() => Some(self.heatmap.prepare(
                device,
                queue,
                layer,
                &list.heat_quads,
                self.chunk_bytes,
            )?),
            _ => None,
        };
        let [r, g, b, a] = list.background.map(f64::from);
        let background = if self.format.is_srgb() {
            let lin = |c: f64| {
                if c <= 0.04045 {
                    c / 12.92
                } else {
                    ((c + 0.055) / 1.055).powf(2.4)
                }
            };
            wgpu::Color {
                r: lin(r),
                g: lin(g),
                b: lin(b),
                a,
            }
        } else {
            wgpu::Color { r, g, b, a }
        };
        Ok(PreparedFrame {
            width: list.width,
            height: list.height,
            background,
            heatmap,
            lic: match &list.lic {
                Some(layer) => Some(self.lic.prepare(device, queue, layer, self.chunk_bytes)?),
                None => None,
            },
            shapes: self.shapes.prepare(device, &list.shapes, self.chunk_bytes),
            text: self
                .text
                .prepare(device, queue, &list.texts, self.chunk_bytes)?,
        })
    }

    /// Swaps the frame's heatmap values for `layer`'s (same figure, another window of cells), so
    /// a tile can be drawn from just the cells it shows.
    pub fn replace_heatmap(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &mut PreparedFrame,
        layer: &HeatmapLayer,
        quads: &[HeatQuad],
    ) -> Result<(), RenderError> {
        frame.heatmap =
            Some(
                self.heatmap
                    .prepare(device, queue, layer, quads, self.chunk_bytes)?,
            );
        Ok(())
    }

    /// Records the frame's passes into `encoder`, drawing the part of the figure at `origin`
    /// (figure pixels) into `target`, which is that part's size. The viewport is written through
    /// the queue, so submit `encoder` before drawing another tile.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
    ) {
        let clear = wgpu::LoadOp::Clear(frame.background);
        self.record(queue, encoder, target, target_size, origin, frame, clear);
    }

    /// [`FigureRenderer::draw`] over what the target already holds (its background is not
    /// drawn): for labels and overlays on a picture another pass drew, such as a 3-D surface.
    pub fn draw_over(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
    ) {
        let keep = wgpu::LoadOp::Load;
        self.record(queue, encoder, target, target_size, origin, frame, keep);
    }

    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
        load: wgpu::LoadOp<wgpu::Color>,
    ) {
        let viewport = Viewport {
            origin: origin.map(|v| v as f32),
            size: target_size.map(|v| v as f32),
            linear_output: self.format.is_srgb() as u32,
            _pad: [0; 3],
        };
        queue.write_buffer(&self.viewport_buffer, 0, bytemuck::bytes_of(&viewport));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("figure"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.viewport_group, &[]);
        if let Some(h) = &frame.heatmap {
            self.heatmap.draw(&mut pass, h);
        }
        if let Some(l) = &frame.lic {
            self.lic.draw(&mut pass, l);
        }
        if let Some(s) = &frame.shapes {
            self.shapes.draw(&mut pass, s);
        }
        if let Some(t) = &frame.text {
            self.text.draw(&mut pass, t);
        }
    }
}

/// A plain (not dynamically offset) uniform buffer at `binding`, as every figure pass binds one.
pub(super) fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A filterable 2-D float texture at `binding`, read by the fragment stage.
pub(super) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler at `binding`, for the fragment stage.
pub(super) fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// A sampler with bilinear filtering, clamped to the edge.
pub(super) fn linear_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// A pipeline drawing instanced quads (6 vertices per instance) with premultiplied blending.
pub(super) fn quad_pipeline(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let mut pipelines = quad_pipelines(
        device,
        label,
        shader_body,
        layouts,
        instance,
        format,
        &["fs_main"],
    );
    pipelines.remove(0)
}

/// [`quad_pipeline`] once per fragment entry point of one shader, in the order given.
pub(super) fn quad_pipelines(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
    fragment_entries: &[&str],
) -> Vec<wgpu::RenderPipeline> {
    let premultiplied: Vec<(&str, wgpu::BlendState)> = fragment_entries
        .iter()
        .map(|&e| (e, wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING))
        .collect();
    blended_quad_pipelines(
        device,
        label,
        shader_body,
        layouts,
        instance,
        format,
        &premultiplied,
    )
}

/// [`quad_pipelines`] with a blend of each entry point's own.
pub(super) fn blended_quad_pipelines(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
    fragment_entries: &[(&str, wgpu::BlendState)],
) -> Vec<wgpu::RenderPipeline> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(compose(shader_body).into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: layouts,
        immediate_size: 0,
    });
    let buffers = [Some(instance)];
    fragment_entries
        .iter()
        .map(|&(entry, blend)| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(blend),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
        .collect()
}

/// A figure shader as compiled: the common part, then the pass' own.
pub fn compose(shader_body: &str) -> String {
    format!("{COMMON_SHADER}\n{shader_body}")
}

/// A 2-D texture filled from `data` (rows of `width × bytes_per_texel`, tightly packed).
pub(super) fn texture_with_data(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    size: [u32; 2],
    bytes_per_texel: u32,
    data: &[u8],
) -> Result<wgpu::Texture, RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if size[0] > max || size[1] > max {
        return Err(RenderError::TooLarge(format!(
            "the {label} texture is {}x{}, beyond the adapter's largest texture side {max}",
            size[0], size[1]
        )));
    }
    let extent = wgpu::Extent3d {
        width: size[0],
        height: size[1],
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size[0] * bytes_per_texel),
            rows_per_image: None,
        },
        extent,
    );
    Ok(texture)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use wgpu::naga;

    /// Parses and validates a figure shader, and returns the byte size of each named struct.
    pub(crate) fn check_shader(body: &str, structs: &[&str]) -> Vec<usize> {
        let source = compose(body);
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        structs
            .iter()
            .map(|name| {
                let (handle, _) = module
                    .types
                    .iter()
                    .find(|(_, t)| t.name.as_deref() == Some(*name))
                    .unwrap_or_else(|| panic!("no struct {name}"));
                layouter[handle].size as usize
            })
            .collect()
    }

    #[test]
    fn viewport_matches_the_shader() {
        let sizes = check_shader("", &["Viewport"]);
        assert_eq!(sizes, [size_of::<Viewport>()]);
    }
}
