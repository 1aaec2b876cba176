//! The basin map on the GPU: `shaders/basins.wgsl` (after `shaders/model.wgsl`) starts a robot
//! at every cell centre and steps it as [`crate::planner::plan_from`] does, in f32.
//!
//! The map is dispatched in bands of rows of at most [`CELLS_PER_SUBMISSION`] cells, and each
//! band in rounds of a bounded number of steps per robot, each round its own submission: no
//! submission runs long enough to trip a desktop driver's watchdog (a robot may take
//! `max_iterations` steps), and no invocation runs more loop iterations than Mesa's llvmpipe
//! allows ([`kernel::MAX_LOOP_ITERATIONS`]). Between rounds a robot's position, step count and
//! outcome wait in the results, its recent positions and latched signs in a second buffer; the
//! results stay on the GPU until the last round of the last band.
//!
//! Under `field.direction = "auto"` a robot keeps the vortex sign of each body it has come within
//! ρ0 of in a short sorted list ([`LATCH_CAPACITY`] entries), so scenes of any number of bodies
//! run here. A robot that would latch more stops with its own code, and the host plans exactly
//! those robots again with the f64 planner ([`crate::planner::run_from`]): every cell of the map
//! is either the kernel's or the reference's own result.

use bytemuck::{Pod, Zeroable};
use glam::{DVec2, Vec2};

use super::kernel::{self, encode_band, row_bands, Band, KernelBindings};
use super::mirror;
use super::model::{self, PipelineCache, SceneData, Variant};
use super::{GpuContext, GpuError};
use crate::basins::BasinMap;
use crate::grid::GridSpec;
use crate::obstacle_index::ObstacleIndex;
use crate::planner::{run_from, Outcome};
use crate::scene::{Direction, Scene};

pub const SHADER: &str = include_str!("../../shaders/basins.wgsl");

/// Largest stall window the shader's ring of positions holds (`RING` − 1 in basins.wgsl).
pub const MAX_STALL_WINDOW: usize = 63;
/// Most bodies (geometric obstacles and map components together) one robot may latch the
/// `auto` vortex sign of on the GPU (`LATCH_CAPACITY` in basins.wgsl); a robot that meets more is
/// planned on the CPU.
pub const LATCH_CAPACITY: usize = 64;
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
    /// Most steps a robot takes in one round.
    pub round_steps: u32,
    /// 1 in a band's first round.
    pub first_round: u32,
    /// u32s each robot saves between rounds: its ring of positions, then its latch list.
    pub saved_stride: u32,
    /// Most bodies a robot latches before it stops for the CPU; at most [`LATCH_CAPACITY`].
    pub latch_capacity: u32,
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

/// The kernel's outputs: the results, and the robots saved between rounds.
const OUTPUTS: u32 = 2;

/// The basin kernel, compiled per scene variant on first use; `None` on an adapter with too few
/// storage buffers per shader stage, which is said when a map is asked for.
pub struct BasinPipeline {
    kernel: Option<(wgpu::BindGroupLayout, PipelineCache)>,
}

/// How a band's robots are cut into rounds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rounds {
    /// Steps per robot and round.
    steps: u32,
    count: u32,
    saved_stride: u32,
    latch_capacity: u32,
}

/// A GPU basin map, and which of its robots (cell indices, ascending) latched more bodies than
/// the kernel holds and were planned on the CPU.
#[derive(Debug, Clone, PartialEq)]
pub struct GpuBasins {
    pub map: BasinMap,
    pub planned_on_cpu: Vec<usize>,
}

/// The basin map of `scene` over `spec` on the GPU (builds the pipeline; keep a
/// [`BasinPipeline`] to compute several maps).
pub fn basins_gpu(ctx: &GpuContext, scene: &Scene, spec: GridSpec) -> Result<BasinMap, GpuError> {
    BasinPipeline::new(ctx).compute(ctx, scene, spec)
}

impl BasinPipeline {
    pub fn new(ctx: &GpuContext) -> BasinPipeline {
        let device = &ctx.device;
        let storage = device.limits().max_storage_buffers_per_shader_stage;
        let kernel = (storage >= model::storage_buffers(OUTPUTS)).then(|| {
            let layout = model::kernel_layout(device, "basins", size_of::<GpuRun>(), OUTPUTS);
            let pipelines = PipelineCache::new(device, "basins.wgsl", SHADER, &layout);
            (layout, pipelines)
        });
        BasinPipeline { kernel }
    }

    /// Outcome, iterations and end point of a robot started at every cell centre of `spec`.
    pub fn compute(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
    ) -> Result<BasinMap, GpuError> {
        Ok(self.compute_latching(ctx, scene, spec, LATCH_CAPACITY)?.map)
    }

    /// [`BasinPipeline::compute`] with each robot latching at most `latch_capacity` bodies on the
    /// GPU (at most [`LATCH_CAPACITY`]; fewer lets a test send robots to the CPU), saying how
    /// many robots went there.
    pub fn compute_latching(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        latch_capacity: usize,
    ) -> Result<GpuBasins, GpuError> {
        check_supported(scene)?;
        assert!(
            latch_capacity <= LATCH_CAPACITY,
            "the kernel latches at most {LATCH_CAPACITY} bodies per robot"
        );
        let device = &ctx.device;
        let Some((layout, pipelines)) = &self.kernel else {
            return Err(GpuError::Unsupported(format!(
                "the GPU basin map binds {} storage buffers in one shader stage; the adapter \
                 allows {}",
                model::storage_buffers(OUTPUTS),
                device.limits().max_storage_buffers_per_shader_stage
            )));
        };
        let bytes = spec.cells() as u64 * size_of::<GpuCellResult>() as u64;
        let data = SceneData::new(scene, &spec.bounds)?;
        let rounds = plan_rounds(scene, &data, latch_capacity as u32)?;
        let saved_bytes = band_cells(spec) as u64 * rounds.saved_stride as u64 * 4;
        check_fits(spec, bytes, saved_bytes, &device.limits())?;
        let pipeline = pipelines.get(device, "basins", Variant::of(scene));
        let runs = band_runs(scene, spec, &data, rounds);
        let (run_uniforms, stride) = model::dynamic_uniforms(device, "basin runs", &runs);
        let scene_buffers = data.upload(device)?;
        let results = kernel::output_buffer(device, "basin results", bytes);
        let saved = kernel::output_buffer(device, "basin robots between rounds", saved_bytes);
        let staging = kernel::staging_buffer(device, "basin staging", bytes);
        let bindings = KernelBindings {
            scene: &scene_buffers,
            bands: &run_uniforms,
            band_size: size_of::<GpuRun>(),
            outputs: &[&results, &saved],
        };
        let bind_group = kernel::bind_group(device, layout, "basins", &bindings);
        // Two uniforms per band: its first round, then every later one.
        let bands = runs.len() / 2;
        for b in 0..bands {
            for round in 0..rounds.count {
                let run = 2 * b + (round > 0) as usize;
                let band = Band {
                    label: "basin round",
                    pipeline: &pipeline,
                    bind_group: &bind_group,
                    offset: run as u64 * stride,
                    width: spec.width,
                    rows: runs[run].rows,
                };
                let mut encoder = encode_band(device, &band);
                if b + 1 == bands && round + 1 == rounds.count {
                    encoder.copy_buffer_to_buffer(&results, 0, &staging, 0, bytes);
                }
                ctx.queue.submit([encoder.finish()]);
            }
        }
        let cells = ctx.read_mapped(&staging, |bytes| {
            bytemuck::cast_slice::<u8, GpuCellResult>(bytes).to_vec()
        })?;
        Ok(to_basin_map(scene, spec, data.origin, &cells))
    }
}

/// Loop iterations a round spends on the latch list, apart from the steps: emptying it, restoring
/// and saving it, and shifting its entries on every insertion (a round inserts at most
/// [`LATCH_CAPACITY`] bodies, each shifting at most as many entries). The lookups are not loops.
const LATCH_LOOPS_PER_ROUND: u64 =
    3 * LATCH_CAPACITY as u64 + (LATCH_CAPACITY * LATCH_CAPACITY) as u64;

/// Rounds small enough that no invocation runs more than [`kernel::MAX_LOOP_ITERATIONS`] loop
/// iterations: a step runs the step loop once and visits its position's bin twice (the force,
/// then the collision test); a round may also test the start, restore the robot, keep its latch
/// list and save it.
fn plan_rounds(scene: &Scene, data: &SceneData, latch_capacity: u32) -> Result<Rounds, GpuError> {
    let window = scene.planner.stall_window as u32;
    let latches = scene.field.mode.has_vortex() && scene.field.direction == Direction::Auto;
    let latch_list = if latches { 1 + latch_capacity } else { 0 };
    let visit = data.bin_visit_cost;
    let per_round = visit + 2 * (window as u64 + 1) + LATCH_LOOPS_PER_ROUND + 16;
    let per_step = 2 * visit + 1;
    let steps = kernel::MAX_LOOP_ITERATIONS.saturating_sub(per_round) / per_step;
    if steps == 0 {
        return Err(GpuError::Unsupported(format!(
            "the busiest obstacle bin lists {visit} obstacle records and vertices, too many \
             for one robot's step within the {} loop iterations a shader invocation may run",
            kernel::MAX_LOOP_ITERATIONS
        )));
    }
    let steps = steps.min(u32::MAX as u64) as u32;
    Ok(Rounds {
        steps,
        count: (scene.planner.max_iterations as u32).div_ceil(steps).max(1),
        saved_stride: 2 * (window + 1) + latch_list,
        latch_capacity,
    })
}

/// Rows per band: a band holds at most [`CELLS_PER_SUBMISSION`] cells, or one row.
fn band_rows(spec: GridSpec) -> u32 {
    (CELLS_PER_SUBMISSION / spec.width).max(1)
}

/// Cells of the largest band.
fn band_cells(spec: GridSpec) -> u32 {
    band_rows(spec).min(spec.height) * spec.width
}

/// Refuses a map whose results, or a band's robots saved between rounds, exceed one binding, or
/// whose rows one dispatch cannot cover.
fn check_fits(
    spec: GridSpec,
    bytes: u64,
    saved_bytes: u64,
    limits: &wgpu::Limits,
) -> Result<(), GpuError> {
    let largest = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    for (what, need) in [
        ("results", bytes),
        ("robots saved between rounds", saved_bytes),
    ] {
        if need > largest {
            return Err(GpuError::TooLarge(format!(
                "a basin map of {}x{} cells needs {need} bytes of {what}, more than one \
                 binding holds ({largest}); use a smaller --size",
                spec.width, spec.height
            )));
        }
    }
    kernel::check_columns(spec.width, limits)
}

/// Two uniforms per band of rows (each band at most [`CELLS_PER_SUBMISSION`] cells): its first
/// round's and every later round's.
fn band_runs(scene: &Scene, spec: GridSpec, data: &SceneData, rounds: Rounds) -> Vec<GpuRun> {
    let planner = &scene.planner;
    row_bands(spec.height, band_rows(spec))
        .flat_map(|(row0, rows)| {
            let run = GpuRun {
                grid_min: data.relative(spec.bounds.min),
                cell: spec.cell_size().as_vec2().to_array(),
                width: spec.width,
                rows,
                row0,
                max_iterations: planner.max_iterations as u32,
                stall_window: planner.stall_window as u32,
                step: planner.step as f32,
                goal_tolerance: planner.goal_tolerance as f32,
                round_steps: rounds.steps,
                first_round: 1,
                saved_stride: rounds.saved_stride,
                latch_capacity: rounds.latch_capacity,
                _pad: 0,
            };
            [
                run,
                GpuRun {
                    first_round: 0,
                    ..run
                },
            ]
        })
        .collect()
}

/// What the shader cannot do, said before any work: a window longer than its ring, or a step
/// count beyond 32 bits.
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
    Ok(())
}

/// The map of the kernel's results, with every robot that overflowed its latch list planned
/// again on the CPU.
fn to_basin_map(
    scene: &Scene,
    spec: GridSpec,
    origin: DVec2,
    cells: &[GpuCellResult],
) -> GpuBasins {
    let cells = &cells[..spec.cells()];
    let mut map = BasinMap {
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
    };
    let overflowed: Vec<usize> = (0..cells.len())
        .filter(|&k| cells[k].outcome == mirror::LATCH_OVERFLOW)
        .collect();
    plan_on_cpu(scene, &mut map, &overflowed);
    GpuBasins {
        map,
        planned_on_cpu: overflowed,
    }
}

/// Plans the robots of `cells` with the f64 planner, as [`crate::basins::basins_cpu`] does, into
/// `map`; the obstacles are indexed only when there is a robot to plan.
fn plan_on_cpu(scene: &Scene, map: &mut BasinMap, cells: &[usize]) {
    if cells.is_empty() {
        return;
    }
    let obstacles = ObstacleIndex::new(scene);
    let spec = map.spec;
    let runs = crate::par::map_slice(cells, |&index| {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        run_from(&obstacles, spec.position(i, j))
    });
    for (&index, run) in cells.iter().zip(runs) {
        map.outcomes[index] = run.outcome;
        map.iterations[index] = run.iterations as u32;
        map.ends[index] = run.end;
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
                round_steps,
                first_round,
                saved_stride,
                latch_capacity,
                _pad
            )
        );
        assert_eq!(
            shader_layout(&module, "CellResult"),
            rust_layout!(GpuCellResult, end, outcome, iterations)
        );
        let constant = |name: &str| wgsl_constant(&module, name) as usize;
        assert_eq!(constant("RING"), MAX_STALL_WINDOW + 1);
        assert_eq!(constant("LATCH_CAPACITY"), LATCH_CAPACITY);
        // latch_slot() searches in halves from LATCH_CAPACITY / 2 down to 1.
        assert_eq!(LATCH_CAPACITY, 64);
    }

    #[test]
    fn rounds_keep_every_invocation_within_the_loop_budget() {
        let mut scene = Scene::default_scene();
        scene.field.mode = crate::scene::FieldMode::Vortex;
        scene.field.direction = Direction::Auto;
        scene.planner.max_iterations = 1_000_000;
        let data = SceneData::new(&scene, &scene.bounds).unwrap();
        let rounds = plan_rounds(&scene, &data, LATCH_CAPACITY as u32).unwrap();
        let window = scene.planner.stall_window as u64;
        // Emptying, restoring and saving 64 entries, and 64 insertions shifting up to 64 each.
        let latch_list = 3 * 64 + 64 * 64;
        let per_round = data.bin_visit_cost + 2 * (window + 1) + latch_list;
        let per_step = 2 * data.bin_visit_cost + 1;
        assert!(per_round + rounds.steps as u64 * per_step <= kernel::MAX_LOOP_ITERATIONS);
        assert!(rounds.count > 1, "{rounds:?}");
        assert!(rounds.count as u64 * rounds.steps as u64 >= 1_000_000);
        assert_eq!(rounds.latch_capacity, 64);
        assert_eq!(rounds.saved_stride as u64, 2 * (window + 1) + 1 + 64);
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
