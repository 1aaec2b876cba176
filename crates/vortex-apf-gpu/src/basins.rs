//! The basin map on the GPU: `shaders/basins.wgsl` (after `shaders/model.wgsl`) starts a robot
//! at every cell centre and steps it as [`vortex_apf_model::planner::plan_from`] does, in f32.
//!
//! The map is dispatched in bands of rows of at most `CELLS_PER_SUBMISSION` cells (fewer where
//! the robots' saved state would not fit one binding), and each
//! band in rounds of a bounded number of steps per robot, each round its own submission: no
//! submission runs long enough to trip a desktop driver's watchdog (a robot may take
//! `max_iterations` steps), and no invocation runs more loop iterations than Mesa's llvmpipe
//! allows (`kernel::MAX_LOOP_ITERATIONS`). Between rounds a robot's position, step count and
//! outcome wait in the results, its recent positions and latched signs in a second buffer; the
//! results stay on the GPU until the last round of the last band.
//!
//! Under `field.direction = "auto"` a robot keeps the vortex sign of each body it has come within
//! ρ0 of in a hash table of its own ([`LATCH_SLOTS`] slots, a body within [`LATCH_PROBES`] of its
//! hash), so scenes of any number of bodies run here. A robot whose body finds no free slot stops
//! with its own code, and the host plans exactly those robots again with the f64 planner
//! ([`vortex_apf_model::planner::run_from`]): every cell of the map is either the kernel's or the
//! reference's own result.
//!
//! A scene in time (one whose bodies or goal move, or whose repulsion reads the robot's
//! velocity) is stepped in lockstep with its bodies, one dispatch per step (`basins_lockstep.rs`).

use bytemuck::{Pod, Zeroable};
use glam::{DVec2, Vec2};

use super::kernel::{self, encode_band, row_bands, Band, KernelBindings};
use super::mirror;
use super::model::{self, PipelineCache, SceneData, Variant};
use super::solved_grid::SolvedGrid;
use super::{GpuContext, GpuError};
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::GridSpec;

use vortex_apf_model::planner::{run_from, stall_rule, Outcome, Prepared};
use vortex_apf_model::scene::{Direction, Scene};

pub const SHADER: &str = include_str!("../../../shaders/basins.wgsl");

/// Largest stall window the shader's ring of positions holds (`RING` − 1 in basins.wgsl).
pub const MAX_STALL_WINDOW: usize = 63;
/// Slots of each robot's table of latched `auto` vortex signs (one per body, geometric obstacles
/// and map components together): a robot latches one body every few steps in a dense scene, and a
/// table a few times fuller than that keeps its probe runs short.
pub const LATCH_SLOTS: usize = 2048;
/// Slots a body's latch may sit from its hash (written out in basins.wgsl `latch_slot`).
pub const LATCH_PROBES: usize = 8;

/// Most bodies whose signs the kernel latches in bitsets kept in the invocation (`LATCH_WORDS`
/// · 32 in basins.wgsl) rather than in the table: a lookup there is a bit test, not probes of
/// storage, and the paper's scene maps about 15% faster.
pub const MAX_BITSET_BODIES: usize = 1024;

/// Where a robot keeps its latched signs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LatchStore {
    /// One bit per body: scenes of at most [`MAX_BITSET_BODIES`] bodies.
    Bits,
    /// A hash table of this many slots (a power of two, at most [`LATCH_SLOTS`]).
    Table(usize),
}

impl LatchStore {
    /// Panics unless the store can hold `scene`'s latches: bitsets for at most
    /// [`MAX_BITSET_BODIES`] bodies, a table of a power of two slots up to [`LATCH_SLOTS`].
    fn check(self, scene: &Scene) {
        match self {
            LatchStore::Bits => assert!(scene.body_count() <= MAX_BITSET_BODIES),
            LatchStore::Table(slots) => assert!(
                slots.is_power_of_two() && slots <= LATCH_SLOTS,
                "a latch table has a power of two slots, at most {LATCH_SLOTS}"
            ),
        }
    }

    /// Bitsets for a scene that fits them, else a table.
    pub fn for_scene(scene: &Scene) -> LatchStore {
        if scene.body_count() <= MAX_BITSET_BODIES {
            LatchStore::Bits
        } else {
            LatchStore::Table(LATCH_SLOTS)
        }
    }
}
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
    /// u32s each robot saves between rounds: its ring of positions, then its latch table.
    pub saved_stride: u32,
    /// Slots of a robot's latch table, or 0 without one.
    pub latch_slots: u32,
    /// Words of each latch bitset, or 0 without them ([`LatchStore::Bits`]).
    pub latch_words: u32,
    /// A solved field's grid ([`SolvedGrid`]'s placement; zero in other modes).
    pub solved_origin: [f32; 2],
    pub solved_cell: f32,
    pub solved_width: u32,
    pub solved_height: u32,
    /// Parts each step is taken in ([`vortex_apf_model::planner::sub_steps`]).
    pub sub_steps: u32,
    /// In a scene in time, where each dispatch is one lockstep step (`basins_lockstep.rs`): the
    /// geometric obstacles, whose motion over the step binding 7 holds.
    pub moving_bodies: u32,
    /// `gains.k_v`, and the step's duration in seconds.
    pub k_v: f32,
    pub dt: f32,
    pub _pad0: u32,
    /// The goal at the step's end, relative to the local origin, and its velocity at the step's
    /// start; `gains.k_av`.
    pub goal_after: [f32; 2],
    pub goal_velocity: [f32; 2],
    pub k_av: f32,
    /// 1 for a unicycle (`robot.model`), stepped in lockstep with its drive limits below
    /// (negative: no limit), its initial heading (unless `heading_to_goal`) and the step the
    /// stall rule measures in ([`vortex_apf_model::planner::stall_rule`]); 0 for a point robot.
    pub unicycle: u32,
    pub v_max: f32,
    pub w_max: f32,
    pub a_max: f32,
    pub alpha_max: f32,
    pub heading: f32,
    pub heading_to_goal: u32,
    pub stall_step: f32,
    pub _pad1: u32,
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
/// The kernel's own input: a solved field's grid (one unused element in other modes).
const INPUTS: u32 = 1;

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
    latch_slots: u32,
    latch_words: u32,
    /// Parts each step is taken in.
    sub_steps: u32,
}

/// A GPU basin map, and which of its robots (cell indices, ascending) found no free slot in their
/// latch table and were planned on the CPU.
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
        let kernel = (storage >= model::storage_buffers(OUTPUTS + INPUTS)).then(|| {
            let layout = model::kernel_layout_reading(
                device,
                "basins",
                size_of::<GpuRun>(),
                OUTPUTS,
                INPUTS,
            );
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
        pollster::block_on(self.compute_async(ctx, scene, spec))
    }

    /// [`BasinPipeline::compute`] for a browser, which awaits the read-back instead of blocking.
    pub async fn compute_async(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
    ) -> Result<BasinMap, GpuError> {
        let store = LatchStore::for_scene(scene);
        Ok(self.latching_async(ctx, scene, spec, store).await?.map)
    }

    /// [`BasinPipeline::compute`] with the latched signs kept in `store` (a test may pick a table
    /// for a small scene, or one small enough to send robots to the CPU), saying which robots
    /// went there.
    pub fn compute_latching(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        store: LatchStore,
    ) -> Result<GpuBasins, GpuError> {
        pollster::block_on(self.latching_async(ctx, scene, spec, store))
    }

    async fn latching_async(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        store: LatchStore,
    ) -> Result<GpuBasins, GpuError> {
        check_supported(scene)?;
        store.check(scene);
        let device = &ctx.device;
        let Some(kernel) = &self.kernel else {
            return Err(GpuError::Unsupported(format!(
                "the GPU basin map binds {} storage buffers in one shader stage; the adapter \
                 allows {}",
                model::storage_buffers(OUTPUTS + INPUTS),
                device.limits().max_storage_buffers_per_shader_stage
            )));
        };
        if scene.in_time() {
            return lockstep::lockstep_async(kernel, ctx, scene, spec, store).await;
        }
        let bytes = spec.cells() as u64 * size_of::<GpuCellResult>() as u64;
        let data = SceneData::new(scene, &spec.bounds)?;
        let solved = SolvedGrid::of(scene, data.origin);
        let sub_steps = solved.as_ref().map_or(1, |s| s.sub_steps);
        let rounds = plan_rounds(scene, &data, store, sub_steps)?;
        let rows = band_rows(spec, rounds.saved_stride, &device.limits());
        let saved_bytes =
            (rows.min(spec.height) * spec.width) as u64 * rounds.saved_stride as u64 * 4;
        let solved_bytes = solved.as_ref().map_or(0, SolvedGrid::bytes);
        check_fits(spec, [bytes, saved_bytes, solved_bytes], &device.limits())?;
        let (layout, pipelines) = kernel;
        let pipeline = pipelines.get(device, "basins", Variant::of(scene));
        let runs = band_runs(scene, spec, &data, rounds, rows, solved.as_ref());
        let (run_uniforms, stride) = model::dynamic_uniforms(device, "basin runs", &runs);
        let scene_buffers = data.upload(device)?;
        let results = kernel::output_buffer(device, "basin results", bytes);
        // COPY_DST: zeroed before each band, for empty latch tables.
        let saved = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("basin robots between rounds"),
            size: saved_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let staging = kernel::staging_buffer(device, "basin staging", bytes);
        let solved_cells = solved_buffer(device, solved.as_ref());
        let bindings = KernelBindings {
            scene: &scene_buffers,
            bands: &run_uniforms,
            band_size: size_of::<GpuRun>(),
            outputs: &[&results, &saved],
            inputs: &[&solved_cells],
        };
        let bind_group = kernel::bind_group(device, layout, "basins", &bindings);
        let dispatch = Dispatch {
            pipeline: &pipeline,
            bind_group: &bind_group,
            uniform_stride: stride,
            width: spec.width,
            results: &results,
            saved: &saved,
            staging: &staging,
        };
        dispatch.submit(ctx, &runs, rounds.count);
        let cells = ctx
            .read_mapped_async(&staging, |bytes| {
                bytemuck::cast_slice::<u8, GpuCellResult>(bytes).to_vec()
            })
            .await?;
        Ok(to_basin_map(scene, spec, data.origin, &cells))
    }
}

/// What every round's submission binds and writes.
struct Dispatch<'a> {
    pipeline: &'a wgpu::ComputePipeline,
    bind_group: &'a wgpu::BindGroup,
    /// Bytes between the dynamic offsets of two uniforms of `runs`.
    uniform_stride: u64,
    width: u32,
    results: &'a wgpu::Buffer,
    saved: &'a wgpu::Buffer,
    staging: &'a wgpu::Buffer,
}

impl Dispatch<'_> {
    /// Every round of every band, one submission each, then the copy of the results to staging.
    /// A band's robots start with empty latch tables: `saved` is zeroed before its first round.
    fn submit(&self, ctx: &GpuContext, runs: &[GpuRun], rounds: u32) {
        let device = &ctx.device;
        // Two uniforms per band: its first round, then every later one.
        let bands = runs.len() / 2;
        for b in 0..bands {
            let mut clear = device.create_command_encoder(&Default::default());
            clear.clear_buffer(self.saved, 0, None);
            ctx.queue.submit([clear.finish()]);
            for round in 0..rounds {
                let run = 2 * b + (round > 0) as usize;
                let band = Band {
                    label: "basin round",
                    pipeline: self.pipeline,
                    bind_group: self.bind_group,
                    offset: run as u64 * self.uniform_stride,
                    width: self.width,
                    rows: runs[run].rows,
                };
                let mut encoder = encode_band(device, &band);
                if b + 1 == bands && round + 1 == rounds {
                    let bytes = self.results.size();
                    encoder.copy_buffer_to_buffer(self.results, 0, self.staging, 0, bytes);
                }
                ctx.queue.submit([encoder.finish()]);
            }
        }
    }
}

/// Rounds small enough that no invocation runs more than [`kernel::MAX_LOOP_ITERATIONS`] loop
/// iterations: a step runs the step loop once and, in each of its `sub_steps` parts, visits its
/// position's bin twice (the force, then the collision test); a round may also test the start,
/// restore the robot and save it with its latch bits. A latch table costs no loop: its lookups
/// are written out, and the host empties it.
fn plan_rounds(
    scene: &Scene,
    data: &SceneData,
    store: LatchStore,
    sub_steps: u32,
) -> Result<Rounds, GpuError> {
    let window = stall_rule(scene).0 as u32;
    let latches = scene.field.mode.has_vortex() && scene.field.direction == Direction::Auto;
    let (latch_words, latch_slots) = match store {
        _ if !latches => (0, 0),
        LatchStore::Bits => (scene.body_count().div_ceil(32).max(1) as u32, 0),
        LatchStore::Table(slots) => (0, slots as u32),
    };
    let visit = data.bin_visit_cost;
    let per_round = round_overhead(scene, data, latch_words);
    let per_step = (2 * visit + 1) * sub_steps as u64;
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
        saved_stride: 2 * (window + 1) + drive_words(scene) + 2 * latch_words + latch_slots,
        latch_slots,
        latch_words,
        sub_steps,
    })
}

/// The u32s a robot saves of its drive between rounds: a unicycle's heading, speed, turn rate,
/// last position and count of driven periods (`Drive` in basins.wgsl); none for a point robot.
fn drive_words(scene: &Scene) -> u32 {
    if scene.robot.is_unicycle() {
        DRIVE_WORDS
    } else {
        0
    }
}

/// `DRIVE_WORDS` in basins.wgsl.
const DRIVE_WORDS: u32 = 6;

/// The loop iterations a round costs one robot besides its steps: testing its start (a visit of
/// its bin), restoring and saving its ring of positions and its latch bits.
fn round_overhead(scene: &Scene, data: &SceneData, latch_words: u32) -> u64 {
    let window = stall_rule(scene).0 as u64;
    data.bin_visit_cost + 2 * (window + 1) + 2 * latch_words as u64 + 16
}

/// Rows per band: a band holds at most `CELLS_PER_SUBMISSION` cells, and no more robots than
/// one binding saves `saved_stride` u32s each for; at least one row ([`check_fits`] refuses a row
/// too wide).
fn band_rows(spec: GridSpec, saved_stride: u32, limits: &wgpu::Limits) -> u32 {
    let robots = largest_binding(limits) / (4 * saved_stride as u64);
    let cells = robots.min(CELLS_PER_SUBMISSION as u64) as u32;
    (cells / spec.width).max(1)
}

fn largest_binding(limits: &wgpu::Limits) -> u64 {
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
}

/// Binding 7: the solved grid, or one unused element (a storage binding cannot be empty).
fn solved_buffer(device: &wgpu::Device, solved: Option<&SolvedGrid>) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    let none = [[0.0f32; 2]];
    let cells = solved.map_or(&none[..], |s| &s.cells);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("basin solved grid"),
        contents: bytemuck::cast_slice(cells),
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// Refuses a map whose results, a band's robots saved between rounds or the solved grid it
/// descends (`needs`, in that order) exceed one binding, or whose rows one dispatch cannot cover.
fn check_fits(spec: GridSpec, needs: [u64; 3], limits: &wgpu::Limits) -> Result<(), GpuError> {
    let largest = largest_binding(limits);
    let smaller_map = "use a smaller --size";
    let what = [
        ("results", smaller_map),
        ("robots saved between rounds", smaller_map),
        ("solved field grid", "use a smaller field.harmonic_cells"),
    ];
    for ((what, fix), need) in what.into_iter().zip(needs) {
        if need > largest {
            return Err(GpuError::TooLarge(format!(
                "a basin map of {}x{} cells needs {need} bytes of {what}, more than one \
                 binding holds ({largest}); {fix}",
                spec.width, spec.height
            )));
        }
    }
    kernel::check_columns(spec.width, limits)
}

/// Two uniforms per band of rows (each band at most `CELLS_PER_SUBMISSION` cells): its first
/// round's and every later round's.
fn band_runs(
    scene: &Scene,
    spec: GridSpec,
    data: &SceneData,
    rounds: Rounds,
    rows: u32,
    solved: Option<&SolvedGrid>,
) -> Vec<GpuRun> {
    let planner = &scene.planner;
    row_bands(spec.height, rows)
        .flat_map(|(row0, rows)| {
            let run = GpuRun {
                grid_min: data.relative(spec.bounds.min),
                cell: spec.cell_size().as_vec2().to_array(),
                width: spec.width,
                rows,
                row0,
                max_iterations: planner.max_iterations as u32,
                stall_window: stall_rule(scene).0 as u32,
                step: planner.step as f32,
                goal_tolerance: planner.goal_tolerance as f32,
                round_steps: rounds.steps,
                first_round: 1,
                saved_stride: rounds.saved_stride,
                latch_slots: rounds.latch_slots,
                latch_words: rounds.latch_words,
                solved_origin: solved.map_or([0.0; 2], |s| s.origin),
                solved_cell: solved.map_or(1.0, |s| s.cell),
                solved_width: solved.map_or(0, |s| s.width),
                solved_height: solved.map_or(0, |s| s.height),
                sub_steps: rounds.sub_steps,
                ..drive_run(scene)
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

/// A run that holds only the robot's drive: its stall rule's step, and for a unicycle its limits
/// (a missing limit negative) and initial heading.
fn drive_run(scene: &Scene) -> GpuRun {
    let stall_step = stall_rule(scene).1 as f32;
    let robot = &scene.robot;
    if !robot.is_unicycle() {
        return GpuRun {
            stall_step,
            ..GpuRun::zeroed()
        };
    }
    let d = &robot.drive;
    let limit = |x: f64| if x.is_finite() { x as f32 } else { -1.0 };
    GpuRun {
        unicycle: 1,
        v_max: d.v_max as f32,
        w_max: limit(d.w_max),
        a_max: limit(d.a_max),
        alpha_max: limit(d.alpha_max),
        heading: d.heading.unwrap_or(0.0) as f32,
        heading_to_goal: d.heading.is_none() as u32,
        stall_step,
        ..GpuRun::zeroed()
    }
}

/// What the shader cannot do, said before any work: a stall window longer than its ring (a
/// unicycle's counts its periods from rest too), or a step count beyond 32 bits.
fn check_supported(scene: &Scene) -> Result<(), GpuError> {
    let planner = &scene.planner;
    let window = stall_rule(scene).0;
    if window > MAX_STALL_WINDOW {
        let starting = window - planner.stall_window;
        let from_rest = if starting > 0 {
            format!(
                " ({} and the unicycle's {starting} periods from rest)",
                planner.stall_window
            )
        } else {
            String::new()
        };
        return Err(GpuError::Unsupported(format!(
            "the GPU basin map handles planner.stall_window up to {MAX_STALL_WINDOW}, got \
             {window}{from_rest}"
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

/// The map of the kernel's results, with every robot that overflowed its latch table planned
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
        blocked: vortex_apf_model::basins::blocked_starts(scene, spec),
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

/// Plans the robots of `cells` with the f64 planner, as [`vortex_apf_model::basins::basins_cpu`] does, into
/// `map`; the obstacles are indexed only when there is a robot to plan.
fn plan_on_cpu(scene: &Scene, map: &mut BasinMap, cells: &[usize]) {
    if cells.is_empty() {
        return;
    }
    let prepared = Prepared::new(scene);
    let spec = map.spec;
    let runs = vortex_apf_model::par::map_slice(cells, |&index| {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        run_from(&prepared, spec.position(i, j))
    });
    for (&index, run) in cells.iter().zip(runs) {
        map.outcomes[index] = run.outcome;
        map.iterations[index] = run.iterations as u32;
        map.ends[index] = run.end;
    }
}

#[path = "basins_lockstep.rs"]
mod lockstep;

#[cfg(test)]
#[path = "basins_tests.rs"]
mod tests;
