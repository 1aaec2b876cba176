//! Moving scenes on the GPU: the field kernel at several instants against the f64 reference of
//! the same snapshot, and the basin kernel, its robots stepped in lockstep with the bodies,
//! against the CPU's basin map of the same scene and start time.
//!
//! These tests need an adapter; with none they fail, saying how to get one.

mod common;

use common::basin_agreement::check_against_cpu_map;
use common::shared_gpu;
use glam::DVec2;
use vortex_apf::basins::{basins_cpu, BasinMap};
use vortex_apf::evaluator::{Backend, Evaluator};
use vortex_apf::geometry::{signed_distance, Shape};
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::planner::Outcome;
use vortex_apf::scene::{Motion, Scene};

/// Largest relative error of U_t and of each force component, as in tests/gpu_field.rs.
const TOLERANCE: f64 = 1e-4;
/// Cells this close to a body (world units) are left out: the clamped singularities.
const NEAR_BODY: f64 = 2.0;

fn cell_centre(spec: GridSpec, i: usize) -> glam::DVec2 {
    let w = spec.width as usize;
    spec.position((i % w) as u32, (i / w) as u32)
}

/// Whether `q` lies on the line through a body's centre and the goal, where `auto`'s side rule
/// changes sign and f32 and f64 may pick different sides.
fn on_a_side_line(scene: &Scene, q: glam::DVec2) -> bool {
    scene.obstacles.iter().any(|o| {
        let (to_robot, to_goal) = (q - o.centroid(), scene.goal - o.centroid());
        to_robot.perp_dot(to_goal).abs() <= 1e-4 * to_robot.length() * to_goal.length()
    })
}

fn relative(a: f32, b: f32, scale: f64) -> f64 {
    (a as f64 - b as f64).abs() / scale
}

#[test]
fn the_gpu_field_of_a_moving_scene_is_the_cpu_field_of_its_snapshot() {
    let gpu = Evaluator::on(shared_gpu(), Backend::Gpu);
    for name in ["crossing", "head-on", "chase", "sarog-moving"] {
        for time in [0.0, 2.5, 6.0, 11.0] {
            let mut scene = Scene::builtin(name).unwrap();
            scene.time = time;
            let snapshot = scene.at(time);
            let spec = GridSpec::new(scene.bounds, 96, 96).unwrap();
            let on_gpu = gpu.field(&scene, spec).unwrap();
            let on_cpu = FieldGrid::cpu(&snapshot, spec);
            let u_scale = on_cpu
                .potential
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs() as f64));
            let mut compared = 0;
            for i in 0..spec.cells() {
                let q = cell_centre(spec, i);
                let near = snapshot
                    .obstacles
                    .iter()
                    .any(|o| signed_distance(&o.shape, q) < NEAR_BODY);
                if near || on_a_side_line(&snapshot, q) {
                    continue;
                }
                compared += 1;
                let f = (on_cpu.force_x[i] as f64)
                    .hypot(on_cpu.force_y[i] as f64)
                    .max(1e-12);
                let checks = [
                    relative(on_gpu.potential[i], on_cpu.potential[i], u_scale.max(1e-12)),
                    relative(on_gpu.force_x[i], on_cpu.force_x[i], f),
                    relative(on_gpu.force_y[i], on_cpu.force_y[i], f),
                ];
                assert!(
                    checks.iter().all(|&e| e <= TOLERANCE),
                    "{name} at t {time}, cell {i} ({q}): errors {checks:?}"
                );
            }
            assert!(
                compared > spec.cells() / 2,
                "{name}: too few cells compared"
            );
        }
    }
}

/// A moving scene's basin map on the GPU (every robot in lockstep with the bodies) against the
/// CPU's, cell by cell.
fn check_moving_basins(scene: &Scene, size: u32) -> BasinMap {
    let gpu = Evaluator::on(shared_gpu(), Backend::Gpu);
    let spec = GridSpec::new(scene.bounds, size, size).unwrap();
    let map = gpu.basins(scene, spec).unwrap();
    let what = format!(
        "{} at {} s (k_v = {}, k_av = {})",
        scene.name, scene.time, scene.gains.k_v, scene.gains.k_av
    );
    check_against_cpu_map(&what, &map, &basins_cpu(scene, spec));
    map
}

#[test]
fn moving_scenes_basin_maps_on_the_gpu_are_the_cpus_at_several_times() {
    for name in ["crossing", "head-on", "overtake", "chase", "sarog-moving"] {
        for time in [0.0, 3.0] {
            let mut scene = Scene::builtin(name).unwrap();
            scene.time = time;
            check_moving_basins(&scene, 16);
        }
    }
    let mut aware = Scene::builtin("head-on").unwrap();
    aware.gains.k_v = 2.0e5;
    check_moving_basins(&aware, 20);
    let mut leading = Scene::builtin("chase").unwrap();
    leading.gains.k_av = 0.3;
    check_moving_basins(&leading, 20);
}

/// A disc far faster than the robots sweeps across the map within one step: a robot it passes
/// over between two iterations has collided, though the disc is never where the robot is at an
/// iteration's instant.
#[test]
fn a_body_that_sweeps_over_robots_between_steps_collides_with_them_on_the_gpu() {
    let mut scene = Scene::builtin("crossing").unwrap();
    scene.planner.speed = 1.0;
    scene.obstacles[0].motion = Motion::Velocity(DVec2::new(0.0, 1000.0));
    scene.obstacles[0].shape = Shape::Circle {
        center: DVec2::new(210.0, -600.0),
        radius: 5.0,
    };
    let map = check_moving_basins(&scene, 20);
    let collided = map
        .outcomes
        .iter()
        .filter(|&&o| o == Outcome::Collided)
        .count();
    assert!(
        collided >= 20,
        "the disc crosses a column of starts in its first step; {collided} collided"
    );
}
