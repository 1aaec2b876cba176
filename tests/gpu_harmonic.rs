//! The harmonic solve on the GPU (shaders/harmonic.wgsl, in f32) against the f64 reference, on
//! random geometric scenes, a long corridor and real maps: the same cells reached, the same v
//! within [`V_TOLERANCE`], and the planner's path through either solve the same within the
//! planner's goal tolerance. Also: a grid beyond the adapter's limits is refused before any work.
//!
//! These tests need an adapter; with none they fail, saying how to get one.

mod common;

use std::sync::{Arc, OnceLock};

use common::shared_gpu;
use vortex_apf::gpu::harmonic::{check_limits, HarmonicPipeline};
use vortex_apf::harmonic::{self, HarmonicField, HarmonicGrid};
use vortex_apf::planner::{plan, Outcome, PlanResult};
use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{FieldMode, Scene};

/// Largest difference of v allowed between the two solves, relative to max(1, |v|). Both run the
/// same sweeps from the same start; the GPU holds v as a pair of f32s and rounds each update by
/// about 6e-8 (of the update, not of |v|), and the two may stop a sweep apart where the last
/// change sits at the tolerance, which moves v by about that tolerance (1e-4) times the sweeps'
/// slow decay: far below this.
const V_TOLERANCE: f64 = 2e-3;

fn pipeline() -> &'static HarmonicPipeline {
    static PIPELINE: OnceLock<HarmonicPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| HarmonicPipeline::new(shared_gpu()))
}

fn gpu_solve(grid: &HarmonicGrid, settings: &harmonic::HarmonicSettings) -> harmonic::Solution {
    pipeline()
        .solve(shared_gpu(), grid, settings)
        .unwrap_or_else(|e| panic!("GPU harmonic solve failed: {e}"))
}

/// Both solves of `scene`, CPU first, each through the cache so the planner uses it.
fn both(
    scene: &Scene,
) -> (
    Arc<HarmonicField>,
    PlanResult,
    Arc<HarmonicField>,
    PlanResult,
) {
    harmonic::forget(scene);
    let cpu = harmonic::field_for(scene);
    let cpu_plan = plan(scene);
    harmonic::forget(scene);
    let gpu = harmonic::field_with(scene, gpu_solve);
    let gpu_plan = plan(scene);
    harmonic::forget(scene);
    (cpu, cpu_plan, gpu, gpu_plan)
}

/// The largest relative difference of v over the cells both solves reached; panics where one
/// reached a cell the other did not.
fn compare(name: &str, cpu: &HarmonicField, gpu: &HarmonicField) -> f64 {
    let grid = &cpu.grid;
    let mut worst: f64 = 0.0;
    for j in 0..grid.height {
        for i in 0..grid.width {
            let (a, b) = (cpu.cell_reached(i, j), gpu.cell_reached(i, j));
            assert_eq!(a, b, "{name}: cell ({i}, {j}) reached on one side only");
            let k = grid.index(i, j);
            let (x, y) = (cpu.solution.v[k], gpu.solution.v[k]);
            assert!(y.is_finite(), "{name}: GPU v not finite at ({i}, {j})");
            if a {
                worst = worst.max((x - y).abs() / x.abs().max(1.0));
            }
        }
    }
    assert!(worst <= V_TOLERANCE, "{name}: v differs by {worst:.2e}");
    assert_eq!(cpu.solution.converged, gpu.solution.converged, "{name}");
    let (s, t) = (cpu.solution.sweeps as i64, gpu.solution.sweeps as i64);
    assert!(
        (s - t).abs() <= 2 + s / 50,
        "{name}: {s} sweeps on the CPU, {t} on the GPU"
    );
    worst
}

/// The two plans end alike, and every point of the GPU's path is within the planner's goal
/// tolerance of the CPU's path at the same step (or of its end, if the GPU's run is longer).
fn same_paths(name: &str, scene: &Scene, cpu: &PlanResult, gpu: &PlanResult) {
    assert_eq!(cpu.outcome, gpu.outcome, "{name}");
    let tol = scene.planner.goal_tolerance;
    let apart = gpu
        .path
        .iter()
        .enumerate()
        .map(|(k, p)| p.distance(cpu.path[k.min(cpu.path.len() - 1)]))
        .fold(0.0, f64::max);
    assert!(
        apart <= tol,
        "{name}: paths {apart} apart (tolerance {tol})"
    );
}

#[test]
fn random_scenes_solve_the_same_on_the_gpu() {
    for seed in 0..4 {
        let spec = RandomSceneSpec::new(15, ShapeKind::ALL.to_vec(), seed % 2 == 1);
        let mut scene = spec.generate(&mut Rng::new(100 + seed));
        scene.name = format!("gpu-harmonic-random-{seed}");
        scene.field.mode = FieldMode::Harmonic;
        scene.field.harmonic.cells = 160;
        let (cpu, cpu_plan, gpu, gpu_plan) = both(&scene);
        let worst = compare(&scene.name, &cpu, &gpu);
        eprintln!(
            "{}: v within {worst:.1e}, {} sweeps",
            scene.name, cpu.solution.sweeps
        );
        same_paths(&scene.name, &scene, &cpu_plan, &gpu_plan);
    }
}

fn map_scene(path: &str, overrides: &[&str]) -> Scene {
    let mut all: Vec<String> = vec!["field.mode=harmonic".into()];
    all.extend(overrides.iter().map(|s| s.to_string()));
    Scene::load(Some(path), &all).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn real_maps_solve_the_same_on_the_gpu() {
    let root = env!("CARGO_MANIFEST_DIR");
    let maps = [
        (
            format!("{root}/tests/data/maps/movingai_arena/arena.map"),
            ["start=[3.5,40.5]", "goal=[44.5,5.5]"],
        ),
        (
            format!("{root}/tests/data/maps/movingai_den312d/den312d.map"),
            ["start=[10.5,69.5]", "goal=[40.5,20.5]"],
        ),
    ];
    for (path, overrides) in &maps {
        let scene = map_scene(path, overrides);
        let (cpu, cpu_plan, gpu, gpu_plan) = both(&scene);
        let worst = compare(path, &cpu, &gpu);
        eprintln!(
            "{path}: v within {worst:.1e}, {} sweeps",
            cpu.solution.sweeps
        );
        same_paths(path, &scene, &cpu_plan, &gpu_plan);
    }
    let mut tb3 = Scene::builtin("tb3-world").unwrap();
    tb3.field.mode = FieldMode::Harmonic;
    let (cpu, cpu_plan, gpu, gpu_plan) = both(&tb3);
    compare("tb3-world", &cpu, &gpu);
    same_paths("tb3-world", &tb3, &cpu_plan, &gpu_plan);
    assert_eq!(gpu_plan.outcome, Outcome::Reached);
}

#[test]
fn a_grid_beyond_the_adapters_binding_limit_is_refused_naming_it() {
    let mut scene = Scene::default_scene();
    scene.field.mode = FieldMode::Harmonic;
    scene.field.harmonic.cells = 1024;
    let grid = HarmonicGrid::of_scene(&scene, &scene.field.harmonic);
    let mut limits = shared_gpu().device.limits();
    assert!(check_limits(&grid, &limits).is_ok());
    limits.max_storage_buffer_binding_size = 1 << 20;
    let e = check_limits(&grid, &limits).unwrap_err().to_string();
    assert!(
        e.contains("max_storage_buffer_binding_size") && e.contains("1024x1024"),
        "{e}"
    );
    // The pipeline checks before it allocates anything: a 32768² grid (8 GiB of v) is refused
    // even though its cells were never filled in.
    let huge = HarmonicGrid {
        width: 1 << 15,
        height: 1 << 15,
        ..grid
    };
    let refused = pipeline().solve(shared_gpu(), &huge, &scene.field.harmonic);
    assert!(refused.is_err(), "a 32768² grid does not fit one binding");
}

/// The bench's 128² maze: far from the goal v falls to about −360, where one f32 rounds by
/// 2–4·10⁻⁵, about the tolerance once over-relaxation amplifies it. A single-f32 v flickered
/// there and never stopped (lavapipe: 100,000 sweeps) under the update before rises were
/// guarded; with the guard a single f32 stops at 128² and 256², and only the bench's 512² (two
/// minutes on lavapipe, so not here) still ran out its budget. Held as a pair hi + lo, v stops
/// with the CPU, after the CPU's sweeps (compare checks them), with the same values.
#[test]
fn a_maze_whose_far_values_round_past_the_tolerance_converges_on_the_gpu() {
    let grid = vortex_apf::bench::harmonic::maze(128);
    let settings = harmonic::HarmonicSettings::default();
    let cpu = harmonic::solve(&grid, &settings);
    let reached = cpu
        .v
        .iter()
        .copied()
        .filter(|&v| v > harmonic::UNREACHED_LOG);
    let lowest = reached.fold(0.0, f64::min);
    assert!(
        lowest < -256.0,
        "{lowest}: the maze is too shallow for the case"
    );
    let gpu = gpu_solve(&grid, &settings);
    assert!(
        gpu.converged,
        "GPU solve stopped on its budget, change {}",
        gpu.last_change
    );
    // The goal only steers the sampled force near it; compare() reads the solves.
    let cpu_field = HarmonicField::new(grid.clone(), cpu, glam::DVec2::ZERO);
    let gpu_field = HarmonicField::new(grid, gpu, glam::DVec2::ZERO);
    compare("maze 128²", &cpu_field, &gpu_field);
}
