//! The paper's results on its SAROG scene, asserted from outcomes and geometry only, so they
//! must survive any rigid motion of the scene.

use glam::DVec2;
use vortex_apf::field::StationaryKind;
use vortex_apf::planner::{plan, Outcome, PlanResult, Prepared};
use vortex_apf::scene::{Direction, FieldMode, Scene};

const OBSTACLE_1: usize = 0;
const OBSTACLE_2: usize = 1;
const OBSTACLE_3: usize = 2;

fn run(scene: &Scene, mode: FieldMode, direction: Direction) -> PlanResult {
    let mut scene = scene.clone();
    scene.field.mode = mode;
    scene.field.direction = direction;
    plan(&scene)
}

/// Which side of the start–goal line `p` is on (+1 left, −1 right, looking from start to goal).
fn side(scene: &Scene, p: DVec2) -> f64 {
    (scene.goal - scene.start)
        .perp_dot(p - scene.start)
        .signum()
}

/// The side of the start–goal line the path strays furthest to.
fn detour_side(scene: &Scene, path: &[DVec2]) -> f64 {
    let axis = (scene.goal - scene.start).normalize();
    let furthest = path
        .iter()
        .copied()
        .max_by(|a, b| {
            let da = axis.perp_dot(*a - scene.start).abs();
            let db = axis.perp_dot(*b - scene.start).abs();
            da.total_cmp(&db)
        })
        .unwrap();
    side(scene, furthest)
}

fn check_paper_results(scene: &Scene) {
    let o = |i: usize| scene.obstacles[i].centroid();

    let conventional = run(scene, FieldMode::Conventional, Direction::Cw);
    assert_eq!(
        conventional.outcome,
        Outcome::Trapped,
        "conventional must be trapped"
    );
    let trap = conventional.trap.expect("a trapped run reports its trap");
    let rho0 = scene.obstacles[OBSTACLE_2].rho0;
    assert!(
        trap.position.distance(o(OBSTACLE_2)) < rho0,
        "trap within ρ0 of obstacle 2"
    );
    assert!(
        (trap.position - o(OBSTACLE_2)).dot(scene.start - o(OBSTACLE_2)) > 0.0,
        "trap on the start side of obstacle 2"
    );
    assert_eq!(
        trap.kind,
        StationaryKind::Saddle,
        "with point obstacles the stall is a saddle"
    );
    // Caught within a short window of reaching it, not after sliding off by round-off.
    let approach = scene.start.distance(trap.position) / scene.planner.step;
    assert!((conventional.iterations as f64) < approach + 3.0 * scene.planner.stall_window as f64);

    let cw = run(scene, FieldMode::Vortex, Direction::Cw);
    assert_eq!(
        cw.outcome,
        Outcome::Reached,
        "vortex cw must reach the goal"
    );
    assert_eq!(
        detour_side(scene, &cw.path),
        side(scene, o(OBSTACLE_3)),
        "cw passes on obstacle 3's side"
    );
    assert!(cw.min_clearance[OBSTACLE_3] < cw.min_clearance[OBSTACLE_1]);

    let ccw = run(scene, FieldMode::Vortex, Direction::Ccw);
    assert_eq!(
        ccw.outcome,
        Outcome::Reached,
        "vortex ccw must reach the goal"
    );
    assert_eq!(
        detour_side(scene, &ccw.path),
        side(scene, o(OBSTACLE_1)),
        "ccw passes on obstacle 1's side"
    );
    assert!(ccw.min_clearance[OBSTACLE_1] < ccw.min_clearance[OBSTACLE_3]);

    for (mode, direction) in [
        (FieldMode::Vortex, Direction::Auto),
        (FieldMode::Hybrid, Direction::Auto),
    ] {
        let r = run(scene, mode, direction);
        assert_eq!(
            r.outcome,
            Outcome::Reached,
            "{mode} {direction} must reach the goal"
        );
        assert!(r.distance_to_goal <= scene.planner.goal_tolerance);
    }
}

#[test]
fn paper_results_on_the_default_scene() {
    check_paper_results(&Scene::default_scene());
}

#[test]
fn paper_results_survive_rotation_and_translation() {
    let scene = Scene::default_scene();
    for (angle, shift) in [
        (0.3, DVec2::new(1000.0, -500.0)),
        (1.7, DVec2::new(-3.25, 77.5)),
        (std::f64::consts::PI, DVec2::new(12345.0, 6789.0)),
        (-2.2, DVec2::ZERO),
    ] {
        check_paper_results(&scene.transformed(angle, shift));
    }
}

#[test]
fn metrics_are_consistent_with_the_path() {
    let r = run(&Scene::default_scene(), FieldMode::Vortex, Direction::Cw);
    let length: f64 = r.path.windows(2).map(|w| w[0].distance(w[1])).sum();
    assert!((length - r.path_length).abs() < 1e-9);
    assert_eq!(r.path.len(), r.iterations + 1);
    assert!(r.turning > 0.5, "going round obstacle 2 turns the robot");
    assert!(r.min_clearance.iter().all(|c| c.is_finite() && *c > 0.0));
}

/// The spatial index is only a faster way to the same numbers: on every built-in scene, in every
/// mode and direction, the indexed plan is the exhaustive one (same outcome, same steps, paths
/// equal to round-off — in fact exactly).
#[test]
fn every_builtin_scene_plans_the_same_with_and_without_the_index() {
    use vortex_apf::obstacle_index::ObstacleIndex;
    use vortex_apf::planner::plan_with;
    for (name, _) in vortex_apf::scene::BUILTIN_SCENES {
        for mode in FieldMode::ALL {
            for direction in [Direction::Cw, Direction::Ccw, Direction::Auto] {
                let mut scene = Scene::builtin(name).unwrap();
                scene.field.mode = mode;
                scene.field.direction = direction;
                let fast = plan(&scene);
                let slow = plan_with(
                    &Prepared {
                        index: ObstacleIndex::exhaustive(&scene),
                        guide: None,
                    },
                    scene.start,
                );
                let what = format!("{name}, {mode} {direction}");
                assert_eq!(fast.outcome, slow.outcome, "{what}");
                assert_eq!(fast.iterations, slow.iterations, "{what}");
                assert_eq!(fast.path.len(), slow.path.len(), "{what}");
                for (a, b) in fast.path.iter().zip(&slow.path) {
                    assert!(a.distance(*b) <= 1e-6, "{what}: {a} vs {b}");
                }
                assert_eq!(fast, slow, "{what}");
            }
        }
    }
}
