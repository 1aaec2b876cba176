//! The 3-D pipelines: the lit mesh and the pixel-wide lines of shaders/surface.wgsl, drawn with a
//! depth buffer into a multisampled target that resolves into the tile being read back. The
//! figure's text and markers are drawn over the resolved tile by the [`FigureRenderer`]
//! afterwards.
//!
//! [`FigureRenderer`]: crate::FigureRenderer

use bytemuck::{Pod, Zeroable};
use glam::Mat4;
use wgpu::util::DeviceExt;

use super::super::offscreen;
use super::super::pipelines::uniform_entry;
use super::super::style::Rgba;
use super::super::RenderError;

const SHADER: &str = include_str!("../../../../shaders/surface.wgsl");
/// Samples per pixel: 4 is supported for colour and depth by every WebGPU adapter.
const SAMPLES: u32 = 4;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One mesh corner. Mirrors `MeshVertex` in shaders/surface.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// 1 for lit (the surface), 0 for flat colour (the panes).
    pub lit: f32,
    pub color: Rgba,
}

/// One depth-tested segment. Mirrors `Line` in shaders/surface.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineInstance {
    pub p0: [f32; 3],
    pub p1: [f32; 3],
    pub color: Rgba,
    /// Width in pixels, and the pull towards the camera in depth units.
    pub width_lift: [f32; 2],
}

/// Mirrors `Camera` in shaders/surface.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct CameraUniform {
    to_clip: [[f32; 4]; 4],
    light: [f32; 4],
    tile_size: [f32; 2],
    _pad: [f32; 2],
}

/// What the 3-D pass draws, as plain data: triangles, lines and the camera, in box space.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceGeometry {
    /// The whole figure's size in pixels.
    pub size: [u32; 2],
    pub background: Rgba,
    /// Box space to the whole figure's clip space.
    pub to_clip: Mat4,
    /// Towards the light (xyz, box space) and the ambient share (w).
    pub light: [f32; 4],
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
    pub lines: Vec<LineInstance>,
}

pub struct SurfacePass {
    mesh: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    camera_layout: wgpu::BindGroupLayout,
}

/// A surface's buffers on the GPU, ready to draw in any number of tiles.
pub struct SurfaceFrame {
    size: [u32; 2],
    background: wgpu::Color,
    to_clip: Mat4,
    light: [f32; 4],
    camera: wgpu::Buffer,
    camera_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    lines: Option<(wgpu::Buffer, u32)>,
}

/// The multisampled colour and the depth attachments for tiles of one size.
pub struct SurfaceTargets {
    size: [u32; 2],
    color: wgpu::TextureView,
    depth: wgpu::TextureView,
}

const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32, 3 => Float32x4];
const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2];

impl SurfacePass {
    /// Pipelines for [`offscreen::FORMAT`] targets: the shader, the camera's bind group layout,
    /// and the mesh and line pipelines, which differ only in entry points, vertex buffer and
    /// whether they write depth (see `depth_tested_pipeline`).
    pub fn new(device: &wgpu::Device) -> SurfacePass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let camera_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("surface camera"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("surface"),
            bind_group_layouts: &[Some(&camera_layout)],
            immediate_size: 0,
        });
        let mesh = depth_tested_pipeline(
            device,
            &layout,
            &module,
            "surface mesh",
            "mesh",
            wgpu::VertexBufferLayout {
                array_stride: size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &MESH_ATTRIBUTES,
            },
            true,
        );
        let lines = depth_tested_pipeline(
            device,
            &layout,
            &module,
            "surface lines",
            "line",
            wgpu::VertexBufferLayout {
                array_stride: size_of::<LineInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &LINE_ATTRIBUTES,
            },
            // Lines are drawn after every triangle and hide behind them, but not behind each
            // other: they lie on the panes and the surface, so their list order is their
            // stacking order (grid, then halos, then paths). A steep line's square ends would
            // otherwise bury its neighbours in its halo.
            false,
        );
        SurfacePass {
            mesh,
            lines,
            camera_layout,
        }
    }

    /// Uploads the geometry.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        geometry: &SurfaceGeometry,
    ) -> Result<SurfaceFrame, RenderError> {
        if geometry.indices.is_empty() {
            return Err(RenderError::BadInput(
                "a surface needs at least 2x2 grid cells".into(),
            ));
        }
        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let camera = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("surface camera"),
            size: size_of::<CameraUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let camera_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("surface camera"),
            layout: &self.camera_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: camera.as_entire_binding(),
            }],
        });
        let [r, g, b, a] = geometry.background.map(f64::from);
        Ok(SurfaceFrame {
            size: geometry.size,
            background: wgpu::Color { r, g, b, a },
            to_clip: geometry.to_clip,
            light: geometry.light,
            camera,
            camera_group,
            vertices: init(
                "surface vertices",
                bytemuck::cast_slice(&geometry.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            indices: init(
                "surface indices",
                bytemuck::cast_slice(&geometry.indices),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: geometry.indices.len() as u32,
            lines: (!geometry.lines.is_empty()).then(|| {
                let buffer = init(
                    "surface lines",
                    bytemuck::cast_slice(&geometry.lines),
                    wgpu::BufferUsages::VERTEX,
                );
                (buffer, geometry.lines.len() as u32)
            }),
        })
    }

    /// Records the surface's pass for the tile of `tile_size` at `origin` (figure pixels),
    /// resolved into `resolve`. The camera is written through the queue, so submit the encoder
    /// before drawing another tile.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SurfaceTargets,
        resolve: &wgpu::TextureView,
        tile_size: [u32; 2],
        origin: [u32; 2],
        frame: &SurfaceFrame,
    ) {
        debug_assert_eq!(
            targets.size, tile_size,
            "targets made for another tile size"
        );
        let uniform = CameraUniform {
            to_clip: (tile_from_figure(frame.size, tile_size, origin) * frame.to_clip)
                .to_cols_array_2d(),
            light: frame.light,
            tile_size: tile_size.map(|v| v as f32),
            _pad: [0.0; 2],
        };
        queue.write_buffer(&frame.camera, 0, bytemuck::bytes_of(&uniform));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("surface"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.color,
                depth_slice: None,
                resolve_target: Some(resolve),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(frame.background),
                    // Only the resolved pixels are needed afterwards.
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &frame.camera_group, &[]);
        pass.set_pipeline(&self.mesh);
        pass.set_vertex_buffer(0, frame.vertices.slice(..));
        pass.set_index_buffer(frame.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..frame.index_count, 0, 0..1);
        if let Some((buffer, count)) = &frame.lines {
            pass.set_pipeline(&self.lines);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..*count);
        }
    }
}

/// One of the two surface pipelines: `vs_{entry}` and `fs_{entry}` of shaders/surface.wgsl drawn
/// into a [`SAMPLES`]-times multisampled [`offscreen::FORMAT`] target, depth-tested against
/// [`DEPTH_FORMAT`] and depth-writing only if `writes_depth`. Mesh and lines share everything
/// else, so it is said once here.
fn depth_tested_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    label: &str,
    entry: &str,
    buffer: wgpu::VertexBufferLayout,
    writes_depth: bool,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(&format!("vs_{entry}")),
            compilation_options: Default::default(),
            buffers: &[Some(buffer)],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(writes_depth),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: SAMPLES,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(&format!("fs_{entry}")),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: offscreen::FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl SurfaceTargets {
    pub fn new(device: &wgpu::Device, size: [u32; 2]) -> SurfaceTargets {
        let attachment = |label: &str, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size[0],
                        height: size[1],
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: SAMPLES,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        SurfaceTargets {
            size,
            color: attachment("surface colour", offscreen::FORMAT),
            depth: attachment("surface depth", DEPTH_FORMAT),
        }
    }

    pub fn size(&self) -> [u32; 2] {
        self.size
    }
}

/// Maps the whole figure's clip space onto the clip space of the tile at `origin`: the same
/// affine map of x and y that cuts the tile out of the figure's pixels.
fn tile_from_figure(figure: [u32; 2], tile: [u32; 2], origin: [u32; 2]) -> Mat4 {
    let [w, h] = figure.map(|v| v as f32);
    let [tw, th] = tile.map(|v| v as f32);
    let [ox, oy] = origin.map(|v| v as f32);
    // x_tile = x·W/tw + (W − 2·ox)/tw − 1; y_tile = y·H/th + 1 − (H − 2·oy)/th.
    Mat4::from_cols(
        glam::Vec4::new(w / tw, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, h / th, 0.0, 0.0),
        glam::Vec4::Z,
        glam::Vec4::new(
            (w - 2.0 * ox) / tw - 1.0,
            1.0 - (h - 2.0 * oy) / th,
            0.0,
            1.0,
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;
    use wgpu::naga;

    #[test]
    fn shader_validates_and_structs_match() {
        let module = naga::front::wgsl::parse_str(SHADER)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(SHADER)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(SHADER)));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let size_of_struct = |name: &str| {
            let (handle, _) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no struct {name}"));
            layouter[handle].size as usize
        };
        assert_eq!(size_of_struct("Camera"), size_of::<CameraUniform>());
        assert_eq!(
            MESH_ATTRIBUTES[3].offset + 16,
            size_of::<MeshVertex>() as u64
        );
        assert_eq!(
            LINE_ATTRIBUTES[3].offset + 8,
            size_of::<LineInstance>() as u64
        );
    }

    #[test]
    fn a_tile_sees_its_part_of_the_figure() {
        // A 200x100 figure, the tile of 50x50 at (100, 50): the figure pixel (100, 50) is the
        // tile's top-left corner, (150, 100) its bottom-right.
        let m = tile_from_figure([200, 100], [50, 50], [100, 50]);
        let figure_ndc = |px: f32, py: f32| Vec4::new(px / 100.0 - 1.0, 1.0 - py / 50.0, 0.5, 1.0);
        let top_left = m * figure_ndc(100.0, 50.0);
        let bottom_right = m * figure_ndc(150.0, 100.0);
        assert!((top_left - Vec4::new(-1.0, 1.0, 0.5, 1.0)).length() < 1e-6);
        assert!((bottom_right - Vec4::new(1.0, -1.0, 0.5, 1.0)).length() < 1e-6);
    }
}
