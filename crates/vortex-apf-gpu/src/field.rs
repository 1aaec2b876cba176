//! The field compute pipeline: `shaders/field.wgsl` (after `shaders/model.wgsl`) over a
//! [`GridSpec`], in tiles.
//!
//! A tile is a band of full rows, so each tile's output is one contiguous run of the grid.
//! Tiles are sized so that no output binding exceeds the adapter's
//! `max_storage_buffer_binding_size` (or `MAX_TILE_BYTES`, which bounds GPU memory) and no
//! dispatch exceeds `max_compute_workgroups_per_dimension`. While the host copies one tile out,
//! the GPU computes the next (two sets of buffers, used in turn).

use bytemuck::{Pod, Zeroable};

use super::kernel::{self, encode_band, row_bands, Band, KernelBindings, WORKGROUP};
use super::model::{self, PipelineCache, SceneData, Variant};
use super::{GpuContext, GpuError};
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::Scene;

pub const SHADER: &str = include_str!("../../../shaders/field.wgsl");

/// Bytes of one cell's output: (U_t, F_t.x, F_t.y, unused).
const CELL_BYTES: u64 = 16;
/// Largest output binding, whatever the adapter allows: bounds GPU memory to about
/// 2 slots × (output + staging) × this.
const MAX_TILE_BYTES: u64 = 64 << 20;

/// Which obstacles each cell visits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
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

/// Mirrors `Tile` in field.wgsl (checked by a test against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuTile {
    pub grid_min: [f32; 2],
    pub cell: [f32; 2],
    pub width: u32,
    pub rows: u32,
    pub row0: u32,
    pub _pad: u32,
}

/// The field kernels (binned, all-pairs), compiled per scene variant on first use.
pub struct FieldPipeline {
    layout: wgpu::BindGroupLayout,
    pipelines: PipelineCache,
}

/// One set of tile buffers: the shader's output and a staging buffer to read it back.
struct Slot {
    output: wgpu::Buffer,
    staging: Option<wgpu::Buffer>,
    bind_group: wgpu::BindGroup,
}

/// How the grid is cut into bands of rows.
#[derive(Debug, Clone, Copy)]
struct Tiling {
    rows: u32,
    /// Bytes of a full tile's output.
    tile_bytes: u64,
}

impl FieldPipeline {
    pub fn new(ctx: &GpuContext) -> FieldPipeline {
        let device = &ctx.device;
        let layout = model::kernel_layout(device, "field", size_of::<GpuTile>(), 1);
        let pipelines = PipelineCache::new(device, "field.wgsl", SHADER, &layout);
        FieldPipeline { layout, pipelines }
    }

    /// U_t and F_t at every cell of `spec`, read back into host memory.
    pub fn compute(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
    ) -> Result<FieldGrid, GpuError> {
        pollster::block_on(self.compute_async(ctx, scene, spec, kernel))
    }

    /// [`FieldPipeline::compute`] for a browser, which awaits the read-back instead of blocking.
    pub async fn compute_async(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
    ) -> Result<FieldGrid, GpuError> {
        let mut grid = FieldGrid::zeroed(spec);
        self.run(ctx, scene, spec, kernel, Some(&mut grid)).await?;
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
        pollster::block_on(self.run(ctx, scene, spec, kernel, None))
    }

    async fn run(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
        mut out: Option<&mut FieldGrid>,
    ) -> Result<(), GpuError> {
        refuse_solved(scene)?;
        let device = &ctx.device;
        let limits = device.limits();
        let tiling = plan_tiles(&spec, &limits)?;
        let data = SceneData::new(scene, &spec.bounds)?;
        check_loops(&data, kernel)?;
        let pipeline = self
            .pipelines
            .get(device, kernel.entry_point(), Variant::of(scene));

        let tiles: Vec<GpuTile> = row_bands(spec.height, tiling.rows)
            .map(|(row0, rows)| GpuTile {
                grid_min: data.relative(spec.bounds.min),
                cell: spec.cell_size().as_vec2().to_array(),
                width: spec.width,
                rows,
                row0,
                _pad: 0,
            })
            .collect();
        let (tile_uniforms, stride) = model::dynamic_uniforms(device, "tiles", &tiles);
        let scene_buffers = data.upload(device)?;

        let slot_count = if out.is_some() { 2 } else { 1 };
        let slots: Vec<Slot> = (0..slot_count)
            .map(|_| {
                self.slot(
                    device,
                    tiling,
                    out.is_some(),
                    &scene_buffers,
                    &tile_uniforms,
                )
            })
            .collect();

        // Tile t runs in slot t % 2; the host reads tile t − 1 back while the GPU runs tile t.
        let mut pending: Option<(u32, &Slot)> = None;
        for (t, tile) in (0..).zip(&tiles) {
            let slot = &slots[t as usize % slots.len()];
            let mut encoder = encode_band(
                device,
                &Band {
                    label: "field tile",
                    pipeline: &pipeline,
                    bind_group: &slot.bind_group,
                    offset: t as u64 * stride,
                    width: spec.width,
                    rows: tile.rows,
                },
            );
            if let Some(staging) = &slot.staging {
                let bytes = tile.rows as u64 * spec.width as u64 * CELL_BYTES;
                encoder.copy_buffer_to_buffer(&slot.output, 0, staging, 0, bytes);
            }
            ctx.queue.submit([encoder.finish()]);
            if let Some(grid) = out.as_deref_mut() {
                if let Some((previous, previous_slot)) = pending.take() {
                    read_tile(ctx, previous_slot, tiling, previous, grid).await?;
                }
                pending = Some((t, slot));
            }
        }
        match (out, pending) {
            (Some(grid), Some((last, slot))) => read_tile(ctx, slot, tiling, last, grid).await,
            _ => ctx.wait(),
        }
    }

    fn slot(
        &self,
        device: &wgpu::Device,
        tiling: Tiling,
        staged: bool,
        scene_buffers: &[wgpu::Buffer; 4],
        tile_uniforms: &wgpu::Buffer,
    ) -> Slot {
        let output = kernel::output_buffer(device, "field cells", tiling.tile_bytes);
        let staging =
            staged.then(|| kernel::staging_buffer(device, "field staging", tiling.tile_bytes));
        let bindings = KernelBindings {
            scene: scene_buffers,
            bands: tile_uniforms,
            band_size: size_of::<GpuTile>(),
            outputs: &[&output],
            inputs: &[],
        };
        let bind_group = kernel::bind_group(device, &self.layout, "field", &bindings);
        Slot {
            output,
            staging,
            bind_group,
        }
    }
}

/// Refuses a scene one cell's visit of which would run more loop iterations than an invocation
/// may (a bin of a huge map, or every record of one for the all-pairs kernel).
fn check_loops(data: &SceneData, kernel: Kernel) -> Result<(), GpuError> {
    let (cost, what) = match kernel {
        Kernel::Binned => (data.bin_visit_cost, "the busiest obstacle bin"),
        Kernel::AllPairs => (data.all_visit_cost, "the all-pairs kernel"),
    };
    if cost > kernel::MAX_LOOP_ITERATIONS {
        return Err(GpuError::Unsupported(format!(
            "{what} visits {cost} obstacle records and vertices per cell, more than the {} loop \
             iterations one shader invocation may run on every adapter",
            kernel::MAX_LOOP_ITERATIONS
        )));
    }
    Ok(())
}

/// Bands of rows: as many as fit one output binding (and `MAX_TILE_BYTES`) and one dispatch.
fn plan_tiles(spec: &GridSpec, limits: &wgpu::Limits) -> Result<Tiling, GpuError> {
    let row_bytes = spec.width as u64 * CELL_BYTES;
    kernel::check_columns(spec.width, limits)?;
    let max_groups = limits.max_compute_workgroups_per_dimension;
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
        tile_bytes: rows as u64 * row_bytes,
    })
}

/// Maps the slot's staging buffer and spreads tile `t`'s cells into the grid's three planes.
async fn read_tile(
    ctx: &GpuContext,
    slot: &Slot,
    tiling: Tiling,
    t: u32,
    grid: &mut FieldGrid,
) -> Result<(), GpuError> {
    let Some(staging) = &slot.staging else {
        return ctx.wait();
    };
    let width = grid.spec.width as usize;
    let row0 = (t * tiling.rows) as usize;
    let rows = (tiling.rows as usize).min(grid.spec.height as usize - row0);
    let cells = row0 * width..(row0 + rows) * width;
    ctx.read_mapped_async(staging, |bytes| {
        let values: &[[f32; 4]] = bytemuck::cast_slice(&bytes[..cells.len() * CELL_BYTES as usize]);
        let planes = grid.potential[cells.clone()]
            .iter_mut()
            .zip(&mut grid.force_x[cells.clone()])
            .zip(&mut grid.force_y[cells.clone()]);
        for (((u, fx), fy), v) in planes.zip(values) {
            (*u, *fx, *fy) = (v[0], v[1], v[2]);
        }
    })
    .await
}

/// A solved field has no closed form for the kernel to evaluate per cell.
fn refuse_solved(scene: &Scene) -> Result<(), GpuError> {
    if !scene.field.mode.is_solved() {
        return Ok(());
    }
    Err(GpuError::Unsupported(format!(
        "the `{}` field is a solved grid, not a closed form the field kernel evaluates (the \
         Evaluator samples it on the CPU)",
        scene.field.mode
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::tests::rust_layout;
    use crate::shader_check::{shader_layout, validated_module};
    use glam::DVec2;

    #[test]
    fn shader_parses_validates_and_matches_the_rust_layout() {
        let module = validated_module(SHADER);
        for entry in [Kernel::Binned, Kernel::AllPairs] {
            assert!(module
                .entry_points
                .iter()
                .any(|e| e.name == entry.entry_point()));
        }
        assert_eq!(
            shader_layout(&module, "Tile"),
            rust_layout!(GpuTile, grid_min, cell, width, rows, row0, _pad)
        );
    }

    #[test]
    fn tiles_respect_the_limits() {
        let bounds = vortex_apf_model::scene::Bounds {
            min: DVec2::ZERO,
            max: DVec2::ONE,
        };
        let spec = GridSpec::new(bounds, 16384, 16384).unwrap();
        let limits = wgpu::Limits::default();
        let t = plan_tiles(&spec, &limits).unwrap();
        assert!(t.tile_bytes <= limits.max_storage_buffer_binding_size.min(MAX_TILE_BYTES));
        assert!(t.rows.div_ceil(WORKGROUP) <= limits.max_compute_workgroups_per_dimension);
        let covered: u32 = row_bands(spec.height, t.rows).map(|(_, rows)| rows).sum();
        assert_eq!(covered, spec.height);
    }
}
