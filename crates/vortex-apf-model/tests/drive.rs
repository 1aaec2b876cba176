//! The unicycle (`robot.model = "unicycle"`): with no limits it follows the point robot's path;
//! with limits no sample of its run exceeds them, on random scenes and starts; it stops on the
//! goal; and bad `[robot]` keys are refused naming the key.

use glam::DVec2;
use vortex_apf_model::planner::{plan, plan_from, Outcome, PlanResult};
use vortex_apf_model::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::{FieldMode, RobotModel, Scene};

fn unicycle(scene: &Scene) -> Scene {
    let mut u = scene.clone();
    u.robot.model = RobotModel::Unicycle;
    u
}

/// The farthest any point of one path lies from the other path (both ways).
fn hausdorff(a: &[DVec2], b: &[DVec2]) -> f64 {
    let one_way = |a: &[DVec2], b: &[DVec2]| {
        a.iter()
            .map(|q| {
                b.iter()
                    .map(|r| q.distance(*r))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

/// With every limit at infinity and the control period one step's time, the unicycle faces
/// the force each period and drives one step: its path keeps within a few steps of the point
/// robot's, which it trails by the arc of each turn (3.3 steps at most here, on `tb3-world`). (It cannot match a point robot that steps
/// straight back, since it turns in place first: the scenes here never ask for that.)
#[test]
fn with_no_limits_the_unicycle_follows_the_point_robots_path() {
    for name in ["sarog", "head-on", "narrow-gap", "tb3-world"] {
        for mode in [FieldMode::Vortex, FieldMode::Hybrid] {
            let mut point = Scene::builtin(name).unwrap();
            point.field.mode = mode;
            let (p, u) = (plan(&point), plan(&unicycle(&point)));
            assert_eq!(p.outcome, Outcome::Reached, "{name} {mode}");
            assert_eq!(u.outcome, Outcome::Reached, "{name} {mode}");
            let apart = hausdorff(&p.path, &u.path);
            assert!(
                apart <= 4.0 * point.planner.step,
                "{name} {mode}: the paths part by {apart}"
            );
        }
    }
}

/// Every speed, turn rate and change of either that `run` reports stays within `scene`'s
/// limits, and nothing is NaN.
fn assert_within_limits(scene: &Scene, run: &PlanResult) {
    let d = &scene.robot.drive;
    let drive = run.timing.as_ref().unwrap().drive.as_ref().unwrap();
    assert_eq!(drive.headings.len(), run.path.len());
    let slack = 1e-9;
    for k in 1..drive.speeds.len() {
        let (v, w) = (drive.speeds[k], drive.turn_rates[k]);
        assert!((0.0..=d.v_max + slack).contains(&v), "v {v}");
        assert!(w.abs() <= d.w_max + slack, "w {w}");
        let a = (v - drive.speeds[k - 1]).abs() / d.dt;
        let alpha = (w - drive.turn_rates[k - 1]).abs() / d.dt;
        assert!(a <= d.a_max * (1.0 + slack), "a {a}");
        assert!(alpha <= d.alpha_max * (1.0 + slack), "alpha {alpha}");
        assert!(drive.headings[k].is_finite());
    }
    assert!(drive.max_turn_rate <= d.w_max + slack);
    assert!(drive.max_acceleration <= d.a_max * (1.0 + slack));
    assert!(run.path.iter().all(|q| q.is_finite()));
    assert!(run.turning.is_finite() && run.path_length.is_finite());
}

#[test]
fn no_sample_of_a_limited_run_exceeds_the_limits_on_random_scenes() {
    let mut rng = Rng::new(40);
    for i in 0..24 {
        let spec = RandomSceneSpec::new(3 + i % 6, ShapeKind::ALL.to_vec(), false);
        let mut scene = unicycle(&spec.generate(&mut rng));
        scene.field.mode = [FieldMode::Conventional, FieldMode::Vortex][i % 2];
        let d = &mut scene.robot.drive;
        d.w_max = rng.range(0.2, 3.0);
        d.a_max = rng.range(0.2, 4.0);
        d.alpha_max = rng.range(0.5, 20.0);
        d.dt = rng.range(0.2, 1.0);
        d.heading = Some(rng.range(-3.0, 3.0));
        let side = scene.bounds.max.x;
        let start = DVec2::new(rng.range(0.0, side), rng.range(0.0, side));
        if scene.obstacle_containing(start).is_some() {
            continue;
        }
        let run = plan_from(&scene, start);
        assert_within_limits(&scene, &run);
        if run.outcome == Outcome::Reached {
            assert!(run.distance_to_goal <= scene.planner.goal_tolerance);
        }
    }
}

/// TurtleBot3 Burger's limits on its own world: the robot arrives and stops on the goal,
/// braking onto it rather than passing it.
#[test]
fn a_turtlebot_drives_onto_its_goal_without_passing_it() {
    let mut scene = unicycle(&Scene::builtin("tb3-world").unwrap());
    scene.field.mode = FieldMode::Hybrid;
    let d = &mut scene.robot.drive;
    (d.v_max, d.w_max, d.a_max, d.alpha_max) = (0.22, 2.84, 2.5, 10.0);
    let run = plan(&scene);
    assert_eq!(run.outcome, Outcome::Reached);
    assert_within_limits(&scene, &run);
    // The last stretch closes on the goal and never moves away from it again.
    let to_goal: Vec<f64> = run.path.iter().map(|q| q.distance(scene.goal)).collect();
    let last = &to_goal[to_goal.len() - 20..];
    assert!(last.windows(2).all(|w| w[1] <= w[0] + 1e-12), "{last:?}");
}

fn refused(overrides: &[&str]) -> String {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match Scene::load(Some("sarog"), &overrides) {
        Ok(_) => panic!("{overrides:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_robot_keys_are_refused_naming_the_key() {
    let cases = [
        (
            vec!["robot.v_max=0"],
            "key `robot.v_max`: must be greater than 0",
        ),
        (
            vec!["robot.w_max=-1.0"],
            "key `robot.w_max`: must be greater than 0",
        ),
        (
            vec!["robot.a_max=nan"],
            "key `robot.a_max`: must be greater than 0",
        ),
        (vec!["robot.dt=0"], "key `robot.dt`: must be greater than 0"),
        (
            vec!["robot.heading=inf"],
            "key `robot.heading`: must be a finite",
        ),
        (
            vec!["robot.model=\"unicylce\""],
            "unknown variant `unicylce`",
        ),
        (
            vec!["robot.model=\"unicycle\"", "planner.escape=\"random-walk\""],
            "a unicycle (robot.model) is driven in time",
        ),
        (
            vec!["robot.model=\"unicycle\"", "field.mode=\"harmonic\""],
            "a unicycle (robot.model) is driven in time",
        ),
    ];
    for (overrides, expected) in cases {
        let e = refused(&overrides);
        assert!(e.contains(expected), "{overrides:?}: {e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
}

#[test]
fn a_robot_section_round_trips_and_a_scene_without_one_writes_none() {
    let overrides = [
        "robot.model=\"unicycle\"".to_string(),
        "robot.w_max=2.0".into(),
    ];
    let scene = Scene::load(Some("sarog"), &overrides).unwrap();
    let text = scene.to_toml_string();
    assert!(text.contains("[robot]"), "{text}");
    let back = Scene::from_toml_str(&text, "back", &[]).unwrap();
    assert_eq!(back.robot, scene.robot);
    let plain = Scene::builtin("sarog").unwrap().to_toml_string();
    assert!(!plain.contains("[robot]"), "{plain}");
}
