//! The basin map of a scene in time on the GPU: every robot starts at the scene's `time` and all
//! of them step in lockstep with the bodies, one dispatch per step, as the planner steps each of
//! them in time (`vortex_apf_model::planner`'s moving loop).
//!
//! Before step k the host uploads the scene's snapshot at t_k = time + k·dt, binned afresh: the
//! bins follow the bodies. (Padding each body's bins by its motion over a window would upload
//! less, but the step's sweep visits every geometric body anyway, and a snapshot of a few moving
//! bodies bins in microseconds.) Binding 7 then holds each body's velocity at t_k and its pieces
//! of linear motion over [t_k, t_k + dt], which the kernel sweeps the step against. Every
//! `CHECK_EVERY` steps the host reads the results back and stops once no robot is undecided.

use wgpu::util::DeviceExt;

use super::kernel::{self, encode_band, Band, KernelBindings};
use super::model::{self, PipelineCache, SceneData, Variant};
use super::{mirror, GpuContext, GpuError};
use super::{GpuBasins, GpuCellResult, GpuRun, LatchStore, Rounds};
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::scene::{Scene, Shape};

/// Steps between two read-backs that look for a robot still on its way.
const CHECK_EVERY: usize = 64;
/// Golden-section iterations of one piece of the sweep (`GOLDEN_ITERATIONS` in basins.wgsl).
const GOLDEN_ITERATIONS: u64 = 32;

/// The kernel and its bind group layout, as [`super::BasinPipeline`] holds them.
pub(super) type Kernel = (wgpu::BindGroupLayout, PipelineCache);

/// The lockstep basin map of `scene` (one that [`Scene::in_time`]) over `spec`.
pub(super) async fn lockstep_async(
    (layout, pipelines): &Kernel,
    ctx: &GpuContext,
    scene: &Scene,
    spec: GridSpec,
    store: LatchStore,
) -> Result<GpuBasins, GpuError> {
    let device = &ctx.device;
    let dt = vortex_apf_model::planner::period(scene);
    let first = Snapshot::new(ctx, scene, spec, (scene.time, dt))?;
    let rounds = Rounds {
        steps: 1,
        count: scene.planner.max_iterations as u32,
        ..super::plan_rounds(scene, &first.data, store, 1)?
    };
    first.check_budget(scene, rounds.latch_words)?;
    let rows = super::band_rows(spec, rounds.saved_stride, &device.limits());
    let bytes = spec.cells() as u64 * size_of::<GpuCellResult>() as u64;
    let saved_bytes = (rows.min(spec.height) * spec.width) as u64 * rounds.saved_stride as u64 * 4;
    super::check_fits(spec, [bytes, saved_bytes, 0], &device.limits())?;
    let runs = super::band_runs(scene, spec, &first.data, rounds, rows, None);
    let origin = first.data.origin;
    let stepper = Stepper {
        ctx,
        layout,
        pipeline: pipelines.get(device, "basins", Variant::of(scene)),
        scene,
        spec,
        dt,
        first,
        results: kernel::output_buffer(device, "basin results", bytes),
        saved: device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("basin robots between steps"),
            size: saved_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        }),
        staging: kernel::staging_buffer(device, "basin staging", bytes),
    };
    for band in runs.chunks(2) {
        stepper.band(band[0]).await?;
    }
    let cells = stepper.read().await?;
    Ok(super::to_basin_map(scene, spec, origin, &cells))
}

/// What every step of every band binds and writes.
struct Stepper<'a> {
    ctx: &'a GpuContext,
    layout: &'a wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    scene: &'a Scene,
    spec: GridSpec,
    dt: f64,
    /// The snapshot at the scene's time: every step's in a scene whose bodies and goal stand
    /// still (a unicycle's, or one with velocity terms), uploaded once; each band's first step's
    /// otherwise.
    first: Snapshot,
    results: wgpu::Buffer,
    saved: wgpu::Buffer,
    staging: wgpu::Buffer,
}

impl Stepper<'_> {
    /// Steps one band of rows (`first` its first round's uniform) until every robot of it has
    /// an outcome or the iterations run out.
    async fn band(&self, first: GpuRun) -> Result<(), GpuError> {
        let mut clear = self.ctx.device.create_command_encoder(&Default::default());
        clear.clear_buffer(&self.saved, 0, None);
        self.ctx.queue.submit([clear.finish()]);
        let cells =
            (first.row0 * first.width) as usize..((first.row0 + first.rows) * first.width) as usize;
        for k in 0..self.scene.planner.max_iterations {
            self.step(first, k)?;
            if (k + 1) % CHECK_EVERY == 0 && !self.undecided(cells.clone()).await? {
                break;
            }
        }
        Ok(())
    }

    /// Step `k` of the band: the snapshot at its start, the bodies' motion over it, one dispatch.
    fn step(&self, first: GpuRun, k: usize) -> Result<(), GpuError> {
        let device = &self.ctx.device;
        let t = self.scene.time + k as f64 * self.dt;
        let moving;
        let snapshot = if k == 0 || !self.scene.moves() {
            &self.first
        } else {
            moving = Snapshot::new(self.ctx, self.scene, self.spec, (t, self.dt))?;
            moving.check_budget(self.scene, first.latch_words)?;
            &moving
        };
        let data = &snapshot.data;
        let run = GpuRun {
            first_round: (k == 0) as u32,
            moving_bodies: self.scene.obstacles.len() as u32,
            k_v: self.scene.gains.k_v as f32,
            dt: self.dt as f32,
            goal_after: data.relative(self.scene.goal_at(t + self.dt)),
            goal_velocity: self.scene.goal_motion.velocity(t).as_vec2().to_array(),
            k_av: self.scene.gains.k_av as f32,
            ..first
        };
        let (uniform, _) = model::dynamic_uniforms(device, "basin step", &[run]);
        let bindings = KernelBindings {
            scene: &snapshot.buffers,
            bands: &uniform,
            band_size: size_of::<GpuRun>(),
            outputs: &[&self.results, &self.saved],
            inputs: &[&snapshot.motion],
        };
        let bind_group = kernel::bind_group(device, self.layout, "basin step", &bindings);
        let band = Band {
            label: "basin step",
            pipeline: &self.pipeline,
            bind_group: &bind_group,
            offset: 0,
            width: run.width,
            rows: run.rows,
        };
        self.ctx.queue.submit([encode_band(device, &band).finish()]);
        Ok(())
    }

    /// Every cell's result so far.
    async fn read(&self) -> Result<Vec<GpuCellResult>, GpuError> {
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        let bytes = self.results.size();
        encoder.copy_buffer_to_buffer(&self.results, 0, &self.staging, 0, bytes);
        self.ctx.queue.submit([encoder.finish()]);
        self.ctx
            .read_mapped_async(&self.staging, |bytes| {
                bytemuck::cast_slice::<u8, GpuCellResult>(bytes).to_vec()
            })
            .await
    }

    /// Whether a robot of `cells` is still on its way.
    async fn undecided(&self, cells: std::ops::Range<usize>) -> Result<bool, GpuError> {
        let results = self.read().await?;
        Ok(results[cells]
            .iter()
            .any(|c| c.outcome == mirror::UNDECIDED))
    }
}

/// The scene as one step starts, uploaded: its model, and how its bodies move over the step.
struct Snapshot {
    data: SceneData,
    buffers: [wgpu::Buffer; 4],
    /// Binding 7 ([`step_motion`]).
    motion: wgpu::Buffer,
    /// The loop iterations the step's sweep costs one robot.
    sweep_cost: u64,
}

impl Snapshot {
    /// The snapshot of the step from `t` to `t + dt`, uploaded.
    fn new(
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
        (t, dt): (f64, f64),
    ) -> Result<Snapshot, GpuError> {
        let data = SceneData::new(&scene.at(t), &spec.bounds)?;
        let motion = step_motion(scene, t, dt);
        let sweep_cost = motion.loop_cost;
        let buffers = data.upload(&ctx.device)?;
        let motion = ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("basin step motion"),
                contents: bytemuck::cast_slice(&motion.aux),
                usage: wgpu::BufferUsages::STORAGE,
            });
        Ok(Snapshot {
            data,
            buffers,
            motion,
            sweep_cost,
        })
    }

    /// Refuses a step whose sweep would pass an invocation's loop budget, with `latch_words` of
    /// latch bits to save and restore ([`check_budget`]).
    fn check_budget(&self, scene: &Scene, latch_words: u32) -> Result<(), GpuError> {
        check_budget(scene, &self.data, latch_words, self.sweep_cost)
    }
}

/// Binding 7 for one step (its layout is described in basins.wgsl's moving section), and the
/// loop iterations its sweep costs one robot.
struct StepMotion {
    aux: Vec<[f32; 2]>,
    loop_cost: u64,
}

/// How every geometric body moves over the step from `t` to `t + dt`.
fn step_motion(scene: &Scene, t: f64, dt: f64) -> StepMotion {
    let heads = 2 * scene.obstacles.len();
    let mut aux = vec![[0.0; 2]; heads];
    let mut loop_cost = 0;
    for (i, o) in scene.obstacles.iter().enumerate() {
        let pieces = o.motion.pieces(t, t + dt);
        let count = pieces.len() - 1;
        aux[2 * i] = o.motion.velocity(t).as_vec2().to_array();
        aux[2 * i + 1] = [aux.len() as f32, count as f32];
        let start = o.displacement(t);
        for s in pieces {
            aux.push([((s - t) / dt) as f32, 0.0]);
            aux.push((o.displacement(s) - start).as_vec2().to_array());
        }
        // The golden section's loop, and a polygon's edge loop at each of its distances.
        let vertices = match &o.shape {
            Shape::Polygon { vertices, .. } => vertices.len() as u64,
            _ => 0,
        };
        let per_piece = 1 + GOLDEN_ITERATIONS + (2 * GOLDEN_ITERATIONS + 3) * vertices;
        loop_cost += 1 + count as u64 * per_piece;
    }
    // A storage binding cannot be empty: a scene of map cells alone (a unicycle's) binds one
    // unused element.
    if aux.is_empty() {
        aux.push([0.0; 2]);
    }
    StepMotion { aux, loop_cost }
}

/// Refuses a step whose sweep, on top of a round's and a step's usual loops (the force, the
/// velocity term: two visits of a bin), would run one invocation past
/// [`kernel::MAX_LOOP_ITERATIONS`].
fn check_budget(
    scene: &Scene,
    data: &SceneData,
    latch_words: u32,
    sweep: u64,
) -> Result<(), GpuError> {
    let round = super::round_overhead(scene, data, latch_words);
    let cost = round + 2 * data.bin_visit_cost + 1 + sweep;
    if cost > kernel::MAX_LOOP_ITERATIONS {
        return Err(GpuError::Unsupported(format!(
            "a step of this moving scene sweeps {} bodies in about {cost} loop iterations, more \
             than the {} a shader invocation may run",
            scene.obstacles.len(),
            kernel::MAX_LOOP_ITERATIONS
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn a_step_lists_every_piece_of_a_bodys_motion() {
        let mut scene = Scene::builtin("sarog-moving").unwrap();
        // Obstacle 1 turns at t = 2 s: a step over it has two pieces.
        let dt = 0.1;
        let motion = step_motion(&scene, 1.95, dt);
        let heads = 2 * scene.obstacles.len();
        // Obstacle 0 stands still: one piece, two boundaries of two entries each.
        assert_eq!(motion.aux[3], [(heads + 4) as f32, 2.0]);
        let boundaries = &motion.aux[heads + 4..heads + 10];
        assert_eq!(boundaries[0][0], 0.0);
        assert!((boundaries[2][0] - 0.5).abs() < 1e-6, "{boundaries:?}");
        assert_eq!(boundaries[4][0], 1.0);
        let turn = scene.obstacles[1].displacement(2.0) - scene.obstacles[1].displacement(1.95);
        let at_turn = DVec2::from(boundaries[3].map(f64::from));
        assert!(at_turn.distance(turn) < 1e-5);
        // The still body's one piece goes nowhere.
        assert_eq!(motion.aux[1], [heads as f32, 1.0]);
        assert_eq!(motion.aux[heads + 3], [0.0, 0.0]);
        scene.obstacles.truncate(1);
        assert!(step_motion(&scene, 0.0, dt).loop_cost < 100);
    }
}
