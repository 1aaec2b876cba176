//! The GPU swarm step (shaders/swarm.wgsl) against the f64 CPU reference (the model's
//! `Swarm::step`): the same robots, the same rule, step for step.
//!
//! These tests need an adapter; with none they fail. Run them with `WGPU_BACKEND=vulkan`
//! (lavapipe) and `WGPU_BACKEND=gl` (llvmpipe).

mod common;

use common::shared_gpu;
use glam::DVec2;
use vortex_apf::gpu::{GpuSwarm, SwarmPipeline};
use vortex_apf::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene};
use vortex_apf::swarm::{GoalRule, Swarm, SwarmRule, SwarmSpec};

/// Largest distance allowed between a robot's GPU and CPU positions after 100 steps of a
/// thousand robots, in world units: a hundredth of the 0.1 step. f32 rounds a position tens of
/// units from the origin by about 4e-6, so a step differs by some 1e-5 (see
/// [`MAX_STEP_ERROR`]), and over 100 steps that adds up to about 1e-4 where nothing amplifies
/// it (1.6e-4 measured on lavapipe). A swarm is a chaotic system, though: where robots jostle,
/// the steep 1/ρ² repulsion and the normalised step F/|F| amplify a difference every step, and
/// in a crowd twice as dense f32 and f64 part by a whole step within 100 steps. So the long run
/// is a swarm whose robots meet (they come within a third of a radius of each other) but do not
/// crowd, and the dense crowds are compared step by step below. The bound stays far below the
/// step and the robots' radius: a robot that took another path would fail it.
const MAX_POSITION_ERROR: f64 = 1e-3;

/// Largest distance allowed between a robot's position after one GPU step and one CPU step from
/// the same state: the input rounded to f32 (about 2e-6 at 50 units from the origin), the output
/// rounded back, and the f32 direction of F/|F| times the step, which is least accurate where
/// the forces on a robot nearly cancel. Measured: at most 2.2e-5 over 100 steps of a dense crowd.
const MAX_STEP_ERROR: f64 = 1e-4;

/// Robots of radius 0.5 that repel within 2 units of surface distance, with a constant pull
/// (conic law), stepping 0.1.
fn rule(mode: FieldMode, direction: Direction) -> SwarmRule {
    let mut gains = Scene::default_scene().gains;
    gains.k_a = 1.0;
    gains.k_r = 1.0;
    gains.rho0 = 2.0;
    gains.attractive = AttractiveLaw::Conic;
    SwarmRule::new(gains, mode, direction, (0.1, 0.2), 0.5).unwrap()
}

fn swarm(count: usize, side: f64, goal: GoalRule, seed: u64) -> Swarm {
    SwarmSpec {
        count,
        start: Bounds {
            min: DVec2::new(-side / 2.0, -side / 2.0),
            max: DVec2::new(side / 2.0, side / 2.0),
        },
        goal,
        seed,
    }
    .generate(0.5)
    .unwrap()
}

/// Steps `start` `steps` times on the GPU and on the CPU; the largest distance between the
/// two positions of a robot, and both swarms.
fn gpu_and_cpu(start: &Swarm, rule: &SwarmRule, steps: usize) -> (f64, Swarm, Swarm) {
    let ctx = shared_gpu();
    let pipeline = SwarmPipeline::new(ctx);
    let mut gpu = GpuSwarm::new(ctx, &pipeline, start, rule).unwrap();
    gpu.step(ctx, steps).unwrap();
    let on_gpu = gpu.read(ctx).unwrap();
    let mut on_cpu = start.clone();
    on_cpu.run(rule, steps);
    let worst = on_gpu
        .positions
        .iter()
        .zip(&on_cpu.positions)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    (worst, on_gpu, on_cpu)
}

fn moved(before: &Swarm, after: &Swarm) -> usize {
    before
        .positions
        .iter()
        .zip(&after.positions)
        .filter(|(a, b)| a.distance(**b) > 1e-6)
        .count()
}

#[test]
fn a_thousand_robots_on_the_gpu_follow_the_cpu_for_a_hundred_steps() {
    let rule = rule(FieldMode::Vortex, Direction::Cw);
    let start = swarm(1000, 200.0, GoalRule::MirrorX, 11);
    let (worst, gpu, cpu) = gpu_and_cpu(&start, &rule, 100);
    eprintln!(
        "largest GPU–CPU distance {worst:.2e}; arrived {} (GPU) {} (CPU)",
        gpu.arrived_count(),
        cpu.arrived_count()
    );
    assert!(gpu.positions.iter().all(|q| q.is_finite()));
    assert!(worst <= MAX_POSITION_ERROR, "{worst}");
    assert_eq!(gpu.arrived, cpu.arrived);
    assert!(
        cpu.arrived_count() > 0,
        "some robots near the middle arrive"
    );
    assert!(moved(&start, &cpu) > 900);
    // The robots met: some came within reach of each other.
    let report = cpu.report(&rule);
    assert!(report.min_separation.is_some_and(|s| s < 1.0), "{report:?}");
}

#[test]
fn each_gpu_step_of_a_dense_crowd_is_the_cpu_step_from_the_same_state() {
    let ctx = shared_gpu();
    let pipeline = SwarmPipeline::new(ctx);
    let modes = [
        (FieldMode::Conventional, Direction::Cw),
        (FieldMode::Vortex, Direction::Ccw),
        (FieldMode::Hybrid, Direction::Cw),
    ];
    for (mode, direction) in modes {
        let rule = rule(mode, direction);
        // A thousand robots swapping places through the middle, twice as dense as above.
        let mut cpu = swarm(1000, 100.0, GoalRule::Opposite, 3);
        let mut worst = 0.0f64;
        for step in 0..100 {
            let mut gpu = GpuSwarm::new(ctx, &pipeline, &cpu, &rule).unwrap();
            gpu.step(ctx, 1).unwrap();
            let gpu = gpu.read(ctx).unwrap();
            cpu.step(&rule);
            assert!(gpu.positions.iter().all(|q| q.is_finite()));
            let error = gpu
                .positions
                .iter()
                .zip(&cpu.positions)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            assert!(
                error <= MAX_STEP_ERROR,
                "{mode} {direction} step {step}: {error}"
            );
            assert_eq!(gpu.arrived, cpu.arrived, "{mode} {direction} step {step}");
            worst = worst.max(error);
        }
        eprintln!("{mode} {direction}: largest one-step GPU–CPU distance {worst:.2e}");
        let report = cpu.report(&rule);
        assert!(report.min_separation.is_some_and(|s| s < 0.6), "{report:?}");
    }
}

#[test]
fn gpu_steps_repeat_bit_for_bit_and_split_steps_equal_one_batch() {
    let ctx = shared_gpu();
    let pipeline = SwarmPipeline::new(ctx);
    let rule = rule(FieldMode::Hybrid, Direction::Ccw);
    let start = swarm(2000, 80.0, GoalRule::Opposite, 5);
    let run = |batches: &[usize]| {
        let mut gpu = GpuSwarm::new(ctx, &pipeline, &start, &rule).unwrap();
        for &n in batches {
            gpu.step(ctx, n).unwrap();
        }
        assert_eq!(gpu.steps_taken(), batches.iter().sum::<usize>());
        gpu.read(ctx).unwrap()
    };
    let once = run(&[40]);
    assert_eq!(once, run(&[40]));
    assert_eq!(once, run(&[1, 13, 26]));
    assert!(moved(&start, &once) > 1000);
}

#[test]
fn robots_pushed_off_the_cell_grid_still_keep_apart() {
    // Every robot is bound for one corner of the start box: the crowd that gathers there pushes
    // its outer robots past the grid, which covers the starts and goals and one cell more. The
    // edge cells then hold them, and they must still repel their neighbours.
    let rule = rule(FieldMode::Conventional, Direction::Cw);
    let mut start = swarm(150, 20.0, GoalRule::Opposite, 2);
    start.goals = vec![DVec2::new(10.0, 10.0); start.len()];
    let ctx = shared_gpu();
    let pipeline = SwarmPipeline::new(ctx);
    let mut gpu = GpuSwarm::new(ctx, &pipeline, &start, &rule).unwrap();
    gpu.step(ctx, 400).unwrap();
    let gpu = gpu.read(ctx).unwrap();
    assert!(gpu.positions.iter().all(|q| q.is_finite()));
    // Cells are a little over 3 units wide here: beyond 14 is off the grid.
    let outside = gpu
        .positions
        .iter()
        .filter(|q| q.max_element() > 14.0)
        .count();
    assert!(outside > 10, "{outside} robots off the grid");
    let separation = gpu.report(&rule).min_separation.unwrap();
    assert!(
        separation > 0.1,
        "robots off the grid overlapped: {separation}"
    );
}

#[test]
fn cells_too_crowded_to_sort_still_step_as_the_cpu_does() {
    // With ρ0 = 50 a cell is 51 units wide and holds hundreds of robots, past the most a cell's
    // list is sorted for: the sums are then added in the order the robots were binned in.
    let mut gains = rule(FieldMode::Vortex, Direction::Cw).gains().to_owned();
    gains.rho0 = 50.0;
    gains.k_r = 1e-3;
    let rule = SwarmRule::new(gains, FieldMode::Vortex, Direction::Cw, (0.1, 0.2), 0.5).unwrap();
    let start = swarm(1000, 60.0, GoalRule::Opposite, 8);
    let ctx = shared_gpu();
    let pipeline = SwarmPipeline::new(ctx);
    let mut gpu = GpuSwarm::new(ctx, &pipeline, &start, &rule).unwrap();
    gpu.step(ctx, 1).unwrap();
    let gpu = gpu.read(ctx).unwrap();
    let mut cpu = start.clone();
    cpu.step(&rule);
    let error = gpu
        .positions
        .iter()
        .zip(&cpu.positions)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(error <= MAX_STEP_ERROR, "{error}");
    assert!(moved(&start, &gpu) > 900);
}
