//! Moving scenes on the GPU: the field kernel at several instants against the f64 reference of
//! the same snapshot, and the basin map of a moving scene (which the evaluator runs on the
//! CPU, the basin kernel having no clock) against the planner run from each start.
//!
//! These tests need an adapter; with none they fail, saying how to get one.

mod common;

use common::shared_gpu;
use vortex_apf::basins::outcome_index;
use vortex_apf::evaluator::{Backend, Evaluator};
use vortex_apf::geometry::signed_distance;
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::planner::plan_from;
use vortex_apf::scene::Scene;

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

#[test]
fn a_moving_scenes_basin_map_is_the_planner_from_every_start() {
    let gpu = Evaluator::on(shared_gpu(), Backend::Gpu);
    let mut scene = Scene::builtin("crossing").unwrap();
    scene.time = 3.0;
    let spec = GridSpec::new(scene.bounds, 12, 12).unwrap();
    let map = gpu.basins(&scene, spec).unwrap();
    for i in 0..spec.cells() {
        let r = plan_from(&scene, cell_centre(spec, i));
        assert_eq!(
            outcome_index(map.outcomes[i]),
            outcome_index(r.outcome),
            "cell {i}"
        );
        assert_eq!(map.iterations[i] as usize, r.iterations, "cell {i}");
    }
}
