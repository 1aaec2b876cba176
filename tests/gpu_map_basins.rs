//! The GPU basin kernel on map scenes against the f64 planner, on the real maps in
//! tests/data/maps and on seeded random maps (tests/common/maps.rs): a bounded share of basin
//! outcomes may differ, where f32 and f64 trajectories part, as in tests/gpu_basins.rs.
//!
//! These tests need an adapter; with none they fail, saying how to get one.

mod common;

use std::sync::OnceLock;

use common::maps::{random_map_scene, real_maps, scene_on_map};
use common::{setup_variants as variants, shared_gpu};
use glam::DVec2;
use vortex_apf::gpu::model::SceneData;
use vortex_apf::gpu::BasinPipeline;
use vortex_apf::grid::GridSpec;
use vortex_apf::map::{Occupancy, OccupancyGrid};
use vortex_apf::planner::{plan_from, Outcome};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{Direction, FieldMode, Scene};

/// Largest share of sampled basin cells whose outcome may differ: tests/gpu_basins.rs's.
const MAX_DISAGREEMENT: f64 = 0.02;
/// Share of agreeing cells whose iteration counts must be close: tests/gpu_basins.rs's.
const MIN_CLOSE_ITERATIONS: f64 = 0.9;

fn basin_pipeline() -> &'static BasinPipeline {
    static PIPELINE: OnceLock<BasinPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| BasinPipeline::new(shared_gpu()))
}

#[derive(Debug, Default)]
struct Agreement {
    sampled: usize,
    disagreeing: usize,
    /// Disagreeing cells where the f64 planner keeps its outcome when the start is nudged.
    robust_disagreeing: usize,
    /// Agreeing cells whose iteration counts are close (tests/gpu_basins.rs's rule), or whose
    /// planner's count is not robust either.
    agreeing_close: usize,
    collided_at_start: usize,
}

fn iterations_close(gpu: u32, cpu: u32) -> bool {
    gpu.abs_diff(cpu) as f64 <= 2.0 + 0.02 * cpu as f64
}

/// Whether the f64 planner's run from `start` survives nudges of the start by `nudge` along
/// each axis, with the same outcome and (when `iterations` is asked) a close iteration count:
/// where it does not, the flow splits right there and f32 may take either branch.
fn robust(scene: &Scene, start: DVec2, nudge: f64, iterations: bool) -> bool {
    let run = |q: DVec2| {
        let r = plan_from(scene, q);
        (r.outcome, r.iterations as u32)
    };
    let (outcome, steps) = run(start);
    [DVec2::X, -DVec2::X, DVec2::Y, -DVec2::Y].iter().all(|&d| {
        let (o, n) = run(start + nudge * d);
        o == outcome && (!iterations || iterations_close(n, steps))
    })
}

/// The GPU basin map against the f64 planner from every `stride`-th cell. A map's walls split
/// the flow in many places (in vortex mode a robot slides along a wall with no repulsion at
/// all, and whether it slips past a corner hangs on the last digits), so a disagreement counts
/// only where the planner's own outcome is robust to nudging the start by 1e-5 of the grid's
/// size, far more than f32's rounding of it, and likewise a count that is not close; the
/// share of all disagreements is reported.
fn check_basins(scene: &Scene, spec: GridSpec, stride: usize) -> Agreement {
    let map = basin_pipeline()
        .compute(shared_gpu(), scene, spec)
        .unwrap_or_else(|e| panic!("{}: GPU basin map failed: {e}", scene.name));
    assert!(map.ends.iter().all(|e| e.is_finite()), "{}", scene.name);
    let what = format!(
        "{} ({}, {})",
        scene.name, scene.field.mode, scene.field.direction
    );
    let nudge = 1e-5 * spec.bounds.size().max_element();
    let mut a = Agreement::default();
    for index in (0..spec.cells()).step_by(stride) {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        let start = spec.position(i, j);
        let cpu = plan_from(scene, start);
        a.sampled += 1;
        if cpu.outcome != map.outcomes[index] {
            a.disagreeing += 1;
            a.robust_disagreeing += robust(scene, start, nudge, false) as usize;
        } else if iterations_close(map.iterations[index], cpu.iterations as u32)
            || !robust(scene, start, nudge, true)
        {
            a.agreeing_close += 1;
        }
        if cpu.outcome == Outcome::Collided && cpu.iterations == 0 {
            a.collided_at_start += 1;
            assert_eq!(
                (map.outcomes[index], map.iterations[index]),
                (Outcome::Collided, 0),
                "{what}: a start on a blocked cell is a collision at once"
            );
        }
    }
    let share = |n: usize| n as f64 / a.sampled as f64;
    let agreeing = a.sampled - a.disagreeing;
    eprintln!(
        "{what}: {} of {} sampled cells disagree ({:.2}%), {} where the planner is robust \
         ({:.2}%); {} of {agreeing} agreeing have close iteration counts (or unsettled ones \
         on the planner too); shares {:?}",
        a.disagreeing,
        a.sampled,
        100.0 * share(a.disagreeing),
        a.robust_disagreeing,
        100.0 * share(a.robust_disagreeing),
        a.agreeing_close,
        map.shares()
    );
    assert!(
        a.agreeing_close as f64 >= MIN_CLOSE_ITERATIONS * agreeing as f64,
        "{what}: only {} of {agreeing} agreeing cells have close iteration counts",
        a.agreeing_close
    );
    assert!(
        share(a.robust_disagreeing) <= MAX_DISAGREEMENT,
        "{what}: {:.2}% of outcomes disagree where the planner's is robust (limit {:.0}%)",
        100.0 * share(a.robust_disagreeing),
        100.0 * MAX_DISAGREEMENT
    );
    a
}

/// Conventional, and vortex and hybrid both latching (`auto`) and fixed (`ccw`).
fn basin_variants(base: &Scene) -> Vec<Scene> {
    variants(base, &[base.gains.attractive])
        .into_iter()
        .filter(|s| s.field.direction != Direction::Cw)
        .collect()
}

#[test]
fn gpu_basins_match_the_planner_on_the_real_maps() {
    for (mut base, window) in real_maps() {
        base.planner.max_iterations = 500;
        let spec = GridSpec::new(window, 41, 37).unwrap();
        for scene in basin_variants(&base) {
            let a = check_basins(&scene, spec, 2);
            assert!(
                a.collided_at_start > 0,
                "{}: no start on a blocked cell",
                scene.name
            );
        }
    }
}

#[test]
fn gpu_basins_match_the_planner_on_random_maps() {
    for seed in [3, 4, 5] {
        let base = random_map_scene(seed);
        let spec = GridSpec::new(base.bounds, 45, 39).unwrap();
        for scene in basin_variants(&base) {
            check_basins(&scene, spec, 2);
        }
    }
}

/// The harmonic field's robots on the real maps and random maps descend the solve the planner
/// does (the model's cache) on the GPU. The depot is left out: its 604 × 307-cell solve takes
/// half a minute on the f64 reference here, and the other maps already hold its kinds of cell.
#[test]
fn gpu_harmonic_basins_match_the_planner_on_maps() {
    let mut maps = real_maps();
    let depot = maps.remove(1);
    assert_eq!(depot.0.planner.max_iterations, 3644, "the depot is second");
    for seed in [3, 4, 5] {
        let scene = random_map_scene(seed);
        let bounds = scene.bounds;
        maps.push((scene, bounds));
    }
    for (mut scene, window) in maps {
        scene.field.mode = FieldMode::Harmonic;
        scene.planner.max_iterations = 500;
        let a = check_basins(&scene, GridSpec::new(window, 41, 37).unwrap(), 2);
        assert!(
            a.collided_at_start > 0,
            "{}: no start on a blocked cell",
            scene.name
        );
    }
}

/// The depot's own planner settings: 3644 iterations, which the kernel runs in many rounds (its
/// busiest bin lists over a hundred cells, and no invocation may loop more than 65535 times).
#[test]
fn long_runs_go_on_across_rounds() {
    let (depot, _) = real_maps().swap_remove(1);
    assert_eq!(depot.planner.max_iterations, 3644);
    let spec = GridSpec::new(depot.bounds, 23, 13).unwrap();
    for scene in basin_variants(&depot) {
        let a = check_basins(&scene, spec, 1);
        assert!(a.agreeing_close > 0, "{}", scene.name);
    }
}

/// A map of more isolated cells (map components) than the basin kernel's old 1,024-body latch
/// held: with `auto` each robot latches the components it meets in its own table, on the GPU,
/// and the map agrees with the planner as with a fixed direction.
#[test]
fn basin_latches_count_map_components() {
    let (width, height) = (80, 80);
    let cells = (0..width * height)
        .map(|k| {
            let (i, j) = (k % width, k / width);
            if i % 2 == 1 && j % 2 == 1 && j < 70 {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            }
        })
        .collect();
    let grid = OccupancyGrid {
        width,
        height,
        resolution: 1.0,
        origin: DVec2::ZERO,
        cells,
    };
    let mut scene = scene_on_map("specks", grid, &mut Rng::new(1));
    assert!(scene.body_count() > 1024, "{}", scene.body_count());
    scene.field.mode = FieldMode::Vortex;
    for direction in [Direction::Auto, Direction::Ccw] {
        scene.field.direction = direction;
        check_basins(&scene, GridSpec::new(scene.bounds, 24, 24).unwrap(), 1);
    }
}

/// A map whose labels do not fit one storage binding is refused before anything is uploaded,
/// naming what does not fit.
#[test]
fn a_map_beyond_a_storage_binding_is_refused_with_a_reason() {
    let (depot, _) = real_maps().swap_remove(1);
    let data = SceneData::new(&depot, &depot.bounds).unwrap();
    assert!(data.check_fits(&shared_gpu().device.limits()).is_ok());
    // The depot's 604 × 307 labels alone need 725 KiB.
    let small = wgpu::Limits {
        max_storage_buffer_binding_size: 512 << 10,
        ..wgpu::Limits::default()
    };
    let message = data.check_fits(&small).unwrap_err().to_string();
    assert!(
        message.contains("map cell labels") && message.contains("--backend cpu"),
        "{message}"
    );
}
