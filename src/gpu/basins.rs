//! The basin map on the GPU: `shaders/basins.wgsl` (after `shaders/model.wgsl`) starts a robot
//! at every cell centre and steps it as [`crate::planner::plan_from`] does, in f32.
//!
//! The map is dispatched in bands of rows of at most [`CELLS_PER_SUBMISSION`] cells, each its own
//! submission, so no single submission runs long enough to trip a desktop driver's watchdog
//! (a robot may take `max_iterations` steps). The results stay on the GPU until the last band.

use bytemuck::{Pod, Zeroable};
use glam::{DVec2, Vec2};

use super::kernel::{self, encode_band, row_bands, Band, KernelBindings};
use super::mirror;
use super::model::{self, PipelineCache, SceneData, Variant};
use super::{GpuContext, GpuError};
use crate::basins::BasinMap;
use crate::grid::GridSpec;
use crate::planner::Outcome;
use crate::scene::{Direction, Scene};

pub const SHADER: &str = include_str!("../../shaders/basins.wgsl");

/// Largest stall window the shader's ring of positions holds (`RING` − 1 in basins.wgsl).
pub const MAX_STALL_WINDOW: usize = 63;
/// Most obstacles whose `auto` vortex signs the shader can latch (`LATCH_WORDS` · 32).
pub const MAX_LATCHED_OBSTACLES: usize = 1024;
/// Cells per submission: a band of rows holding at most this many.
const CELLS_PER_SUBMISSION: u32 = 1 << 16;

/// Mirrors `Run` in basins.wgsl (checked by a test against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuRun {
    pub grid_min: [f32; 2],
    pub cell: [f32; 2],
    pub width: u32,
    pub rows: u32,
    pub row0: u32,
    pub max_iterations: u32,
    pub stall_window: u32,
    pub step: f32,
    pub goal_tolerance: f32,
    pub _pad: u32,
}

/// Mirrors `CellResult` in basins.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuCellResult {
    pub end: [f32; 2],
    pub outcome: u32,
    pub iterations: u32,
}

/// The basin kernel, compiled per scene variant on first use.
pub struct BasinPipeline {
    layout: wgpu::BindGroupLayout,
    pipelines: PipelineCache,
}

/// The basin map of `scene` over `spec` on the GPU (builds the pipeline; keep a
/// [`BasinPipeline`] to compute several maps).
pub fn basins_gpu(ctx: &GpuContext, scene: &Scene, spec: GridSpec) -> Result<BasinMap, GpuError> {
    BasinPipeline::new(ctx).compute(ctx, scene, spec)
}

impl BasinPipeline {
    pub fn new(ctx: &GpuContext) -> BasinPipeline {
        let device = &ctx.device;
        let layout = model::kernel_layout(device, "basins", size_of::<GpuRun>());
        let pipelines = PipelineCache::new(device, "basins.wgsl", SHADER, &layout);
        BasinPipeline { layout, pipelines }
    }

    /// Outcome, iterations and end point of a robot started at every cell centre of `spec`.
    pub fn compute(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
    ) -> Result<BasinMap, GpuError> {
        check_supported(scene)?;
        let device = &ctx.device;
        let bytes = spec.cells() as u64 * size_of::<GpuCellResult>() as u64;
        check_fits(spec, bytes, &device.limits())?;
        let data = SceneData::new(scene, &spec.bounds)?;
        let pipeline = self.pipelines.get(device, "basins", Variant::of(scene));
        let runs = band_runs(scene, spec, &data);
        let (run_uniforms, stride) = model::dynamic_uniforms(device, "basin runs", &runs);
        let scene_buffers = data.upload(device)?;
        let results = kernel::output_buffer(device, "basin results", bytes);
        let staging = kernel::staging_buffer(device, "basin staging", bytes);
        let bindings = KernelBindings {
            scene: &scene_buffers,
            bands: &run_uniforms,
            band_size: size_of::<GpuRun>(),
            output: &results,
        };
        let bind_group = kernel::bind_group(device, &self.layout, "basins", &bindings);
        for (b, run) in runs.iter().enumerate() {
            let band = Band {
                label: "basin band",
                pipeline: &pipeline,
                bind_group: &bind_group,
                offset: b as u64 * stride,
                width: spec.width,
                rows: run.rows,
            };
            let mut encoder = encode_band(device, &band);
            if b + 1 == runs.len() {
                encoder.copy_buffer_to_buffer(&results, 0, &staging, 0, bytes);
            }
            ctx.queue.submit([encoder.finish()]);
        }
        let cells = ctx.read_mapped(&staging, |bytes| {
            bytemuck::cast_slice::<u8, GpuCellResult>(bytes).to_vec()
        })?;
        Ok(to_basin_map(spec, data.origin, &cells))
    }
}

/// Refuses a map whose results exceed one binding, or whose rows one dispatch cannot cover.
fn check_fits(spec: GridSpec, bytes: u64, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let largest = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes > largest {
        return Err(GpuError::TooLarge(format!(
            "a basin map of {}x{} cells needs {bytes} bytes of results, more than one \
             binding holds ({largest}); use a smaller --size",
            spec.width, spec.height
        )));
    }
    kernel::check_columns(spec.width, limits)
}

/// One uniform per band of rows, each band at most [`CELLS_PER_SUBMISSION`] cells.
fn band_runs(scene: &Scene, spec: GridSpec, data: &SceneData) -> Vec<GpuRun> {
    let planner = &scene.planner;
    let band = (CELLS_PER_SUBMISSION / spec.width).max(1);
    row_bands(spec.height, band)
        .map(|(row0, rows)| GpuRun {
            grid_min: data.relative(spec.bounds.min),
            cell: spec.cell_size().as_vec2().to_array(),
            width: spec.width,
            rows,
            row0,
            max_iterations: planner.max_iterations as u32,
            stall_window: planner.stall_window as u32,
            step: planner.step as f32,
            goal_tolerance: planner.goal_tolerance as f32,
            _pad: 0,
        })
        .collect()
}

/// What the shader cannot do, said before any work: a window longer than its ring, or more
/// obstacles than its latch bits when `auto` has to latch signs.
fn check_supported(scene: &Scene) -> Result<(), GpuError> {
    let planner = &scene.planner;
    if planner.stall_window > MAX_STALL_WINDOW {
        return Err(GpuError::Unsupported(format!(
            "the GPU basin map handles planner.stall_window up to {MAX_STALL_WINDOW}, got {}",
            planner.stall_window
        )));
    }
    if planner.max_iterations > u32::MAX as usize {
        return Err(GpuError::Unsupported(format!(
            "the GPU basin map counts iterations in 32 bits; planner.max_iterations = {} is more",
            planner.max_iterations
        )));
    }
    let latches = scene.field.mode.has_vortex() && scene.field.direction == Direction::Auto;
    if latches && scene.obstacles.len() > MAX_LATCHED_OBSTACLES {
        return Err(GpuError::Unsupported(format!(
            "with field.direction = \"auto\" the GPU basin map latches at most \
             {MAX_LATCHED_OBSTACLES} obstacles' vortex signs; this scene has {} \
             (a fixed direction, cw or ccw, has no such limit)",
            scene.obstacles.len()
        )));
    }
    Ok(())
}

fn to_basin_map(spec: GridSpec, origin: DVec2, cells: &[GpuCellResult]) -> BasinMap {
    let cells = &cells[..spec.cells()];
    BasinMap {
        spec,
        // Anything but a finished outcome's code would be a shader bug, and iteration_limit is
        // the honest word for "did not finish".
        outcomes: cells
            .iter()
            .map(|c| mirror::outcome_of(c.outcome).unwrap_or(Outcome::IterationLimit))
            .collect(),
        iterations: cells.iter().map(|c| c.iterations).collect(),
        ends: cells
            .iter()
            .map(|c| origin + Vec2::from(c.end).as_dvec2())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::model::tests::{rust_layout, shader_layout, validated_module, wgsl_constant};

    #[test]
    fn shader_parses_validates_and_matches_the_rust_layout() {
        let module = validated_module(SHADER);
        assert!(module.entry_points.iter().any(|e| e.name == "basins"));
        assert_eq!(
            shader_layout(&module, "Run"),
            rust_layout!(
                GpuRun,
                grid_min,
                cell,
                width,
                rows,
                row0,
                max_iterations,
                stall_window,
                step,
                goal_tolerance,
                _pad
            )
        );
        assert_eq!(
            shader_layout(&module, "CellResult"),
            rust_layout!(GpuCellResult, end, outcome, iterations)
        );
        let constant = |name: &str| wgsl_constant(&module, name) as usize;
        assert_eq!(constant("RING"), MAX_STALL_WINDOW + 1);
        assert_eq!(constant("LATCH_WORDS") * 32, MAX_LATCHED_OBSTACLES);
    }

    #[test]
    fn unsupported_scenes_are_refused_with_a_reason() {
        let mut scene = Scene::default_scene();
        assert!(check_supported(&scene).is_ok());
        scene.planner.stall_window = MAX_STALL_WINDOW + 1;
        let e = check_supported(&scene).unwrap_err().to_string();
        assert!(e.contains("stall_window"), "{e}");
    }
}
