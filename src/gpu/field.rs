//! The field compute pipeline: `shaders/field.wgsl` over a [`GridSpec`], in tiles.
//!
//! A tile is a band of full rows, so each tile's outputs are one contiguous run of the grid's
//! arrays. Tiles are sized so that no output binding exceeds the adapter's
//! `max_storage_buffer_binding_size` (or [`MAX_TILE_BYTES`], which bounds GPU memory) and no
//! dispatch exceeds `max_compute_workgroups_per_dimension`. While the host copies one tile out,
//! the GPU computes the next (two sets of buffers, used in turn).

use std::num::NonZeroU64;
use std::sync::mpsc;

use bytemuck::{Pod, Zeroable};
use glam::DVec2;
use wgpu::util::DeviceExt;

use super::bins::BinGrid;
use super::{GpuContext, GpuError};
use crate::grid::{FieldGrid, GridSpec};
use crate::scene::{AttractiveLaw, Direction, FieldMode, Scene, Shape};

pub const SHADER: &str = include_str!("../../shaders/field.wgsl");

/// Workgroup size of both entry points (`@workgroup_size(8, 8)`).
const WORKGROUP: u32 = 16;
/// Largest output binding, whatever the adapter allows: bounds GPU memory to about
/// 2 slots × (3 outputs + 3 staging planes) × this.
const MAX_TILE_BYTES: u64 = 32 << 20;

/// Which obstacles each cell visits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Only those registered in the cell's bin.
    Binned,
    /// All of them (`--all-pairs`), for comparison.
    AllPairs,
}

impl Kernel {
    fn entry_point(self) -> &'static str {
        match self {
            Kernel::Binned => "field_binned",
            Kernel::AllPairs => "field_all_pairs",
        }
    }
}

/// Mirrors `Params` in the shader (checked by a test against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Params {
    pub grid_min: [f32; 2],
    pub cell: [f32; 2],
    pub goal: [f32; 2],
    pub bin_min: [f32; 2],
    pub bin_inv_size: [f32; 2],
    pub bin_count: [u32; 2],
    pub width: u32,
    pub tile_rows: u32,
    pub row0: u32,
    pub obstacle_count: u32,
    pub k_a: f32,
    pub k_r: f32,
    pub d_star: f32,
    pub rho_min: f32,
    pub law: u32,
    pub mode: u32,
    pub direction: u32,
    pub _pad: u32,
}

/// Mirrors `Obstacle` in the shader.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuObstacle {
    pub center: [f32; 2],
    pub radius: f32,
    pub rho0: f32,
    pub shape: u32,
    pub first_vertex: u32,
    pub vertex_count: u32,
    pub _pad: u32,
}

/// The scene as the shader reads it, every position relative to `origin`.
struct SceneData {
    params: Params,
    obstacles: Vec<GpuObstacle>,
    vertices: Vec<[f32; 2]>,
    bins: Vec<u32>,
}

impl SceneData {
    fn new(scene: &Scene, spec: &GridSpec) -> Result<SceneData, GpuError> {
        check_f32_range(scene)?;
        // The bounds' centre: halves the largest coordinate and removes any offset of the scene
        // in the plane, which is where f32 loses its digits.
        let origin = (spec.bounds.min + spec.bounds.max) * 0.5;
        let rel = |p: DVec2| (p - origin).as_vec2().to_array();
        let mut vertices = Vec::new();
        let obstacles = scene
            .obstacles
            .iter()
            .map(|o| {
                let (shape, radius, first_vertex, vertex_count) = match &o.shape {
                    Shape::Point { .. } => (0, 0.0, 0, 0),
                    Shape::Circle { radius, .. } => (1, *radius as f32, 0, 0),
                    Shape::Polygon { vertices: vs } => {
                        let first = vertices.len() as u32;
                        vertices.extend(vs.iter().map(|&v| rel(v)));
                        (2, 0.0, first, vs.len() as u32)
                    }
                };
                GpuObstacle {
                    center: rel(o.centroid()),
                    radius,
                    rho0: o.rho0 as f32,
                    shape,
                    first_vertex,
                    vertex_count,
                    _pad: 0,
                }
            })
            .collect::<Vec<_>>();
        // A cell's f32 position can be off by a few ulps of the world's size: pad the supports
        // by more than that so the bin it rounds into still lists every obstacle it feels.
        let margin = 1e-5 * spec.bounds.size().max_element();
        let bins = BinGrid::build(&spec.bounds, &scene.obstacles, margin);
        let g = &scene.gains;
        let params = Params {
            grid_min: rel(spec.bounds.min),
            cell: spec.cell_size().as_vec2().to_array(),
            goal: rel(scene.goal),
            bin_min: rel(bins.min),
            bin_inv_size: bins.bin_size.recip().as_vec2().to_array(),
            bin_count: bins.count,
            width: spec.width,
            tile_rows: 0,
            row0: 0,
            obstacle_count: obstacles.len() as u32,
            k_a: g.k_a as f32,
            k_r: g.k_r as f32,
            d_star: g.d_star as f32,
            rho_min: g.rho_min as f32,
            law: match g.attractive {
                AttractiveLaw::Quadratic => 0,
                AttractiveLaw::Conic => 1,
                AttractiveLaw::Hybrid => 2,
            },
            mode: match scene.field.mode {
                FieldMode::Conventional => 0,
                FieldMode::Vortex => 1,
                FieldMode::Hybrid => 2,
            },
            direction: match scene.field.direction {
                Direction::Cw => 0,
                Direction::Ccw => 1,
                Direction::Auto => 2,
            },
            _pad: 0,
        };
        Ok(SceneData {
            params,
            obstacles,
            vertices,
            bins: bins.table,
        })
    }
}

/// The largest force and potential the gains allow must be finite in f32 (the f64 model has
/// room for far more): |F_r| ≤ k_r / ρ_min³ and U_r ≤ k_r / (2 ρ_min²) per obstacle.
fn check_f32_range(scene: &Scene) -> Result<(), GpuError> {
    const LIMIT: f64 = 1e36;
    let g = &scene.gains;
    let n = scene.obstacles.len().max(1) as f64;
    let inv = 1.0 / g.rho_min;
    let force = g.k_r * n * inv.powi(3);
    let diagonal = scene.bounds.size().length();
    let pull = g.k_a * diagonal * diagonal.max(g.d_star);
    if inv.powi(3) > LIMIT || force > LIMIT || pull > LIMIT {
        return Err(GpuError::OutOfF32Range(format!(
            "with k_r = {}, rho_min = {} and k_a = {} the field reaches {:.1e}, beyond f32",
            g.k_r,
            g.rho_min,
            g.k_a,
            force.max(pull)
        )));
    }
    Ok(())
}

/// The two compute pipelines (binned, all-pairs) over one bind group layout.
pub struct FieldPipeline {
    layout: wgpu::BindGroupLayout,
    binned: wgpu::ComputePipeline,
    all_pairs: wgpu::ComputePipeline,
}

/// One set of tile buffers: the shader's three outputs and a staging buffer with three planes.
struct Slot {
    outputs: [wgpu::Buffer; 3],
    staging: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// How the grid is cut into bands of rows.
#[derive(Debug, Clone, Copy)]
struct Tiling {
    rows: u32,
    count: u32,
    /// Bytes of one output plane of a full tile.
    plane_bytes: u64,
}

impl FieldPipeline {
    pub fn new(ctx: &GpuContext) -> FieldPipeline {
        let device = &ctx.device;
        let module = unsafe {
            device.create_shader_module_trusted(
                wgpu::ShaderModuleDescriptor {
                    label: Some("field.wgsl"),
                    source: wgpu::ShaderSource::Wgsl(SHADER.into()),
                },
                wgpu::ShaderRuntimeChecks::unchecked(),
            )
        };
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("field"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        // One Params per tile, all written before the first dispatch.
                        has_dynamic_offset: true,
                        min_binding_size: NonZeroU64::new(size_of::<Params>() as u64),
                    },
                    count: None,
                },
                storage(1, true),
                storage(2, true),
                storage(3, true),
                storage(4, false),
                storage(5, false),
                storage(6, false),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("field"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |kernel: Kernel| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(kernel.entry_point()),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(kernel.entry_point()),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        FieldPipeline {
            binned: pipeline(Kernel::Binned),
            all_pairs: pipeline(Kernel::AllPairs),
            layout,
        }
    }

    /// U_t and F_t at every cell of `spec`, read back into host memory.
    pub fn compute(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
    ) -> Result<FieldGrid, GpuError> {
        let mut grid = FieldGrid::zeroed(spec);
        self.run(ctx, scene, spec, kernel, Some(&mut grid))?;
        Ok(grid)
    }

    /// The same work without the read-back, for timing the GPU alone; returns when it is done.
    pub fn compute_without_readback(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
    ) -> Result<(), GpuError> {
        self.run(ctx, scene, spec, kernel, None)
    }

    fn run(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
        mut out: Option<&mut FieldGrid>,
    ) -> Result<(), GpuError> {
        let device = &ctx.device;
        let limits = device.limits();
        let tiling = plan_tiles(&spec, &limits)?;
        let data = SceneData::new(scene, &spec)?;

        // One Params per tile at the uniform offset alignment, selected by dynamic offset.
        let stride = (size_of::<Params>() as u64)
            .next_multiple_of(limits.min_uniform_buffer_offset_alignment as u64);
        let mut params_bytes = vec![0u8; (stride * tiling.count as u64) as usize];
        for t in 0..tiling.count {
            let row0 = t * tiling.rows;
            let p = Params {
                row0,
                tile_rows: tiling.rows.min(spec.height - row0),
                ..data.params
            };
            let at = (t as u64 * stride) as usize;
            params_bytes[at..at + size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(&p));
        }
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let params = init("params", &params_bytes, wgpu::BufferUsages::UNIFORM);
        // Storage bindings cannot be empty: an unused zero element stands in for no obstacles.
        let obstacles = init(
            "obstacles",
            non_empty(&data.obstacles),
            wgpu::BufferUsages::STORAGE,
        );
        let vertices = init(
            "vertices",
            non_empty(&data.vertices),
            wgpu::BufferUsages::STORAGE,
        );
        let bins = init(
            "bins",
            bytemuck::cast_slice(&data.bins),
            wgpu::BufferUsages::STORAGE,
        );

        let slot_count = if out.is_some() { 2 } else { 1 };
        let slots: Vec<Slot> = (0..slot_count)
            .map(|_| {
                self.slot(
                    device,
                    tiling,
                    out.is_some(),
                    [&params, &obstacles, &vertices, &bins],
                )
            })
            .collect();
        let pipeline = match kernel {
            Kernel::Binned => &self.binned,
            Kernel::AllPairs => &self.all_pairs,
        };

        // Tile t runs in slot t % 2; the host reads tile t − 1 back while the GPU runs tile t.
        let mut pending: Option<(u32, &Slot)> = None;
        for t in 0..tiling.count {
            let slot = &slots[t as usize % slots.len()];
            let rows = tiling.rows.min(spec.height - t * tiling.rows);
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("field tile"),
            });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("field tile"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &slot.bind_group, &[(t as u64 * stride) as u32]);
                pass.dispatch_workgroups(
                    spec.width.div_ceil(WORKGROUP),
                    rows.div_ceil(WORKGROUP),
                    1,
                );
            }
            let bytes = rows as u64 * spec.width as u64 * 4;
            if out.is_some() {
                for (plane, output) in slot.outputs.iter().enumerate() {
                    encoder.copy_buffer_to_buffer(
                        output,
                        0,
                        &slot.staging,
                        plane as u64 * tiling.plane_bytes,
                        bytes,
                    );
                }
            }
            ctx.queue.submit([encoder.finish()]);
            if let Some(grid) = out.as_deref_mut() {
                if let Some((previous, previous_slot)) = pending.take() {
                    read_tile(ctx, previous_slot, tiling, previous, grid)?;
                }
                pending = Some((t, slot));
            }
        }
        match (out, pending) {
            (Some(grid), Some((last, slot))) => read_tile(ctx, slot, tiling, last, grid),
            _ => wait(ctx),
        }
    }

    fn slot(
        &self,
        device: &wgpu::Device,
        tiling: Tiling,
        staged: bool,
        inputs: [&wgpu::Buffer; 4],
    ) -> Slot {
        let output = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: tiling.plane_bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let outputs = [output("potential"), output("force_x"), output("force_y")];
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size: if staged { 3 * tiling.plane_bytes } else { 4 },
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let [params, obstacles, vertices, bins] = inputs;
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("field"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: params,
                        offset: 0,
                        size: NonZeroU64::new(size_of::<Params>() as u64),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: obstacles.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: vertices.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: bins.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: outputs[0].as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: outputs[1].as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: outputs[2].as_entire_binding(),
                },
            ],
        });
        Slot {
            outputs,
            staging,
            bind_group,
        }
    }
}

fn non_empty<T: Pod + Zeroable>(items: &[T]) -> &[u8] {
    const ZERO: [u8; 32] = [0; 32];
    if items.is_empty() {
        &ZERO[..size_of::<T>().max(4)]
    } else {
        bytemuck::cast_slice(items)
    }
}

/// Bands of rows: as many as fit one output binding (and [`MAX_TILE_BYTES`]) and one dispatch.
fn plan_tiles(spec: &GridSpec, limits: &wgpu::Limits) -> Result<Tiling, GpuError> {
    let row_bytes = spec.width as u64 * 4;
    let max_groups = limits.max_compute_workgroups_per_dimension;
    if spec.width.div_ceil(WORKGROUP) > max_groups {
        return Err(GpuError::TooLarge(format!(
            "{} columns need more than {max_groups} workgroups in one dispatch",
            spec.width
        )));
    }
    let binding = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        .min(MAX_TILE_BYTES);
    let rows_by_binding = (binding / row_bytes).min(u32::MAX as u64) as u32;
    if rows_by_binding == 0 {
        return Err(GpuError::TooLarge(format!(
            "one row of {} cells ({row_bytes} bytes) exceeds the largest storage binding ({binding} bytes)",
            spec.width
        )));
    }
    let rows = rows_by_binding
        .min(max_groups.saturating_mul(WORKGROUP))
        .min(spec.height);
    Ok(Tiling {
        rows,
        count: spec.height.div_ceil(rows),
        plane_bytes: rows as u64 * row_bytes,
    })
}

fn wait(ctx: &GpuContext) -> Result<(), GpuError> {
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map(|_| ())
        .map_err(|e| GpuError::Readback(e.to_string()))
}

/// Maps the slot's staging buffer and copies tile `t`'s three planes into the grid.
fn read_tile(
    ctx: &GpuContext,
    slot: &Slot,
    tiling: Tiling,
    t: u32,
    grid: &mut FieldGrid,
) -> Result<(), GpuError> {
    let width = grid.spec.width as usize;
    let row0 = (t * tiling.rows) as usize;
    let rows = (tiling.rows as usize).min(grid.spec.height as usize - row0);
    let cells = row0 * width..(row0 + rows) * width;
    let bytes = (cells.len() * 4) as u64;

    let (sender, receiver) = mpsc::channel();
    slot.staging
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| {
            // The receiver outlives the wait below; a failed send cannot happen.
            let _ = sender.send(result);
        });
    wait(ctx)?;
    receiver
        .recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    {
        let view = slot
            .staging
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let planes = [&mut grid.potential, &mut grid.force_x, &mut grid.force_y];
        for (plane, values) in planes.into_iter().enumerate() {
            let start = plane * tiling.plane_bytes as usize;
            bytemuck::cast_slice_mut::<f32, u8>(&mut values[cells.clone()])
                .copy_from_slice(&view[start..start + bytes as usize]);
        }
    }
    slot.staging.unmap();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::naga;

    fn module() -> naga::Module {
        naga::front::wgsl::parse_str(SHADER)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(SHADER)))
    }

    #[test]
    fn shader_parses_and_validates() {
        let module = module();
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(SHADER)));
        for entry in [Kernel::Binned, Kernel::AllPairs] {
            assert!(module
                .entry_points
                .iter()
                .any(|e| e.name == entry.entry_point()));
        }
    }

    /// Every member's offset and the struct's size, from naga's layout of the shader.
    fn shader_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no struct {name} in field.wgsl"));
        match &ty.inner {
            naga::TypeInner::Struct { members, span } => (
                members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
                *span,
            ),
            other => panic!("{name} is not a struct: {other:?}"),
        }
    }

    macro_rules! rust_layout {
        ($ty:ty, $($field:ident),*) => {
            (vec![$((stringify!($field).to_string(), std::mem::offset_of!($ty, $field) as u32)),*], size_of::<$ty>() as u32)
        };
    }

    #[test]
    fn rust_structs_match_the_shader_layout() {
        let module = module();
        assert_eq!(
            shader_layout(&module, "Params"),
            rust_layout!(
                Params,
                grid_min,
                cell,
                goal,
                bin_min,
                bin_inv_size,
                bin_count,
                width,
                tile_rows,
                row0,
                obstacle_count,
                k_a,
                k_r,
                d_star,
                rho_min,
                law,
                mode,
                direction,
                _pad
            )
        );
        assert_eq!(
            shader_layout(&module, "Obstacle"),
            rust_layout!(
                GpuObstacle,
                center,
                radius,
                rho0,
                shape,
                first_vertex,
                vertex_count,
                _pad
            )
        );
    }

    #[test]
    fn tiles_respect_the_limits() {
        let bounds = crate::scene::Bounds {
            min: DVec2::ZERO,
            max: DVec2::ONE,
        };
        let spec = GridSpec::new(bounds, 16384, 16384).unwrap();
        let limits = wgpu::Limits::default();
        let t = plan_tiles(&spec, &limits).unwrap();
        assert!(t.plane_bytes <= limits.max_storage_buffer_binding_size.min(MAX_TILE_BYTES));
        assert!(t.rows.div_ceil(WORKGROUP) <= limits.max_compute_workgroups_per_dimension);
        assert!(t.rows * t.count >= spec.height && t.rows * (t.count - 1) < spec.height);
    }
}
