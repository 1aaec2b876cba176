//! Scenes in time: snapshots, the planner's clock and its swept collisions, and the turn that
//! passes behind a moving body.

use glam::DVec2;
use vortex_apf_model::field;
use vortex_apf_model::planner::{plan, velocity_attraction, Outcome};
use vortex_apf_model::scene::{FieldMode, Motion, Scene};

fn scene(text: &str) -> Scene {
    Scene::from_toml_str(text, "test", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// A plain scene of two discs and a point, every body and the goal moving at `v`.
fn translating(v: [f64; 2]) -> Scene {
    scene(&format!(
        r#"
        bounds = [0.0, 0.0, 400.0, 400.0]
        start = [50.0, 200.0]
        goal = [350.0, 220.0]
        goal_velocity = {v:?}
        [gains]
        k_a = 1.0
        k_r = 1.0e6
        rho0 = 50.0
        [field]
        mode = "hybrid"
        direction = "auto"
        [[obstacles]]
        center = [150.0, 210.0]
        radius = 20.0
        velocity = {v:?}
        [[obstacles]]
        center = [250.0, 180.0]
        velocity = {v:?}
        [[obstacles]]
        vertices = [[200.0, 260.0], [240.0, 260.0], [220.0, 300.0]]
        velocity = {v:?}
        "#
    ))
}

#[test]
fn a_uniformly_translating_scene_is_the_still_scene_shifted() {
    let v = DVec2::new(3.0, -2.0);
    let moving = translating(v.to_array());
    let still = translating([0.0, 0.0]);
    assert!(moving.moves() && !still.moves());
    for t in [0.0, 1.5, 7.25] {
        let at = moving.at(t);
        let shift = v * t;
        let shifted = still.transformed(0.0, shift);
        for q in [DVec2::new(120.0, 200.0), DVec2::new(230.0, 240.0)] {
            let a = field::evaluate(&at, q + shift);
            let b = field::evaluate(&shifted, q + shift);
            assert_eq!(a.u_t, b.u_t, "t {t}, q {q}");
            assert_eq!(a.f_t, b.f_t, "t {t}, q {q}");
        }
        assert_eq!(at.goal, still.goal + shift);
        assert!(!at.moves());
    }
}

#[test]
fn a_scene_whose_velocities_are_zero_plans_exactly_as_a_still_one() {
    let zero = translating([0.0, 0.0]);
    let mut still = zero.clone();
    still.goal_motion = Motion::Still;
    for o in &mut still.obstacles {
        o.motion = Motion::Still;
    }
    let (a, b) = (plan(&zero), plan(&still));
    assert_eq!(a, b);
    assert!(a.timing.is_none());
}

/// A slow robot on the x axis and a small fast disc that jumps across its line within one
/// iteration: at no iteration is the robot inside it, only in between.
fn fast_crossing() -> Scene {
    scene(
        r#"
        bounds = [0.0, -400.0, 100.0, 400.0]
        start = [10.0, 0.0]
        goal = [90.0, 0.0]
        [gains]
        k_a = 1.0
        k_r = 0.0
        rho0 = 1.0
        [field]
        mode = "conventional"
        [planner]
        step = 1.0
        speed = 1.0
        [[obstacles]]
        center = [12.5, -250.0]
        radius = 1.0
        velocity = [0.0, 100.0]
        "#,
    )
}

#[test]
fn a_body_that_passes_over_the_robot_between_iterations_is_a_collision() {
    let scene = fast_crossing();
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Collided);
    assert_eq!(r.collided_with, Some(0));
    let timing = r.timing.as_ref().expect("a moving scene's plan is timed");
    // No sample of the path lies inside the body: only the sweep between them finds it.
    for (q, &t) in r.path.iter().zip(&timing.times) {
        let body = &scene.at(t).obstacles[0];
        let d = vortex_apf_model::geometry::signed_distance(&body.shape, *q);
        assert!(d > 0.0, "at t {t} the robot {q} is {d} from the body");
    }
    assert!(timing.clearance.unwrap() < 0.0);
    assert!(timing.arrival_time.is_none());
}

#[test]
fn timing_follows_the_iterations_and_the_arrival() {
    let mut scene = fast_crossing();
    scene.obstacles[0].motion = Motion::Velocity(DVec2::new(0.0, 1.0));
    scene.planner.speed = 4.0;
    scene.time = 2.0;
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Reached);
    let timing = r.timing.unwrap();
    assert_eq!(timing.step_time, 0.25);
    assert_eq!(timing.times.len(), r.path.len());
    assert_eq!(timing.times[0], 2.0);
    assert_eq!(timing.arrival_time, Some(2.0 + 0.25 * r.iterations as f64));
    // The disc is far from the line then: the closest approach is its distance at the start.
    assert!(timing.clearance.unwrap() > 100.0);
}

#[test]
fn the_vortex_auto_turn_passes_behind_the_crossing_body() {
    let scene = Scene::builtin("crossing").unwrap();
    assert_eq!(scene.field.mode, FieldMode::Vortex);
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Reached, "{:?}", r.outcome);
    let timing = r.timing.as_ref().unwrap();
    // Where the robot crosses the body's line x = 200, the body (moving up) is above it.
    let k = r.path.iter().position(|q| q.x >= 200.0).unwrap();
    let body = scene.at(timing.times[k]).obstacles[0].centroid();
    assert!(r.path[k].y < body.y, "robot {} body {body}", r.path[k]);
}

#[test]
fn a_moving_goal_is_chased_to_where_it_is_then() {
    let scene = Scene::builtin("chase").unwrap();
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Reached);
    let t = r.timing.unwrap().arrival_time.unwrap();
    let end = *r.path.last().unwrap();
    assert!(end.distance(scene.goal_at(t)) <= scene.planner.goal_tolerance);
    assert!(
        end.distance(scene.goal) > 10.0,
        "the goal moved away from where it started"
    );
}

#[test]
fn motion_round_trips_through_the_file_format() {
    for name in ["crossing", "chase", "sarog-moving"] {
        let scene = Scene::builtin(name).unwrap();
        let again = Scene::from_toml_str(&scene.to_toml_string(), name, &[]).unwrap();
        assert_eq!(scene, again, "{name}");
    }
    let still = Scene::default_scene();
    let text = still.to_toml_string();
    for key in ["velocity", "path", "time", "speed"] {
        assert!(
            !text.contains(key),
            "a still scene writes no `{key}`:\n{text}"
        );
    }
}

fn refused(name: &str, overrides: &[&str]) -> String {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match Scene::load(Some(name), &overrides) {
        Ok(_) => panic!("{overrides:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_motion_is_refused_naming_the_key() {
    let cases = [
        (
            vec!["obstacles.0.path=[[0.0, 1.0, 1.0], [0.0, 2.0, 2.0]]"],
            "key `obstacles[0].path`: times must strictly increase",
        ),
        (
            vec!["obstacles.0.path=[[0.0, 1.0, 1.0]]"],
            "key `obstacles[0].path`: needs at least two points [t, x, y], got 1",
        ),
        (
            vec!["obstacles.0.velocity=[nan, 1.0]"],
            "key `obstacles[0].velocity`: must be a finite number",
        ),
        (
            vec!["obstacles.0.velocity=[inf, 1.0]"],
            "key `obstacles[0].velocity`: must be a finite number",
        ),
        (
            vec!["planner.speed=0.0"],
            "key `planner.speed`: must be greater than 0",
        ),
        (
            vec!["planner.speed=-2.0"],
            "key `planner.speed`: must be greater than 0",
        ),
        (vec!["time=-1.0"], "key `time`: must be 0 or more"),
        (
            vec!["gains.k_v=-1.0"],
            "key `gains.k_v`: must not be negative, got -1",
        ),
        (
            vec!["gains.k_av=-0.5"],
            "key `gains.k_av`: must not be negative, got -0.5",
        ),
        (vec!["time=nan"], "key `time`: must be a finite number"),
        (
            vec![
                "obstacles.0.velocity=[1.0, 0.0]",
                "obstacles.0.path=[[0.0, 1.0, 1.0], [1.0, 2.0, 2.0]]",
            ],
            "give either `obstacles[0].velocity` or `obstacles[0].path`, not both",
        ),
        (
            vec!["obstacles.0.repeat=\"loop\""],
            "key `obstacles[0].repeat`: needs a `obstacles[0].path` to repeat",
        ),
        (
            vec!["field.mode=\"harmonic\""],
            "key `field.mode`: mode `harmonic` solves a still scene",
        ),
    ];
    for (overrides, expected) in cases {
        // `chase`'s disc stands still; its goal moves.
        let message = refused("chase", &overrides);
        assert!(message.contains(expected), "{overrides:?}: {message}");
        assert!(!message.contains('\n'), "{message}");
    }
}

#[test]
fn a_start_inside_a_body_at_the_start_time_is_refused() {
    // The crossing disc reaches the robot's line at t = 7.5 s.
    let message = refused("crossing", &["time=7.5", "start=[200.0, 200.0]"]);
    assert!(
        message.contains("lies inside the body of obstacles[0] at time 7.5"),
        "{message}"
    );
    assert!(Scene::load(Some("crossing"), &["start=[200.0, 200.0]".into()]).is_ok());
}

#[test]
fn the_velocity_term_pushes_only_while_the_robot_closes_in() {
    use vortex_apf_model::planner::velocity_repulsion;
    let away = DVec2::X;
    let closing = DVec2::new(-3.0, 0.0);
    let push = velocity_repulsion(2.0, (10.0, away), 50.0, closing);
    assert!(push.x > 0.0 && push.y == 0.0);
    // Twice the closing speed, twice the push; none moving away, along, or beyond ρ0.
    let faster = velocity_repulsion(2.0, (10.0, away), 50.0, 2.0 * closing);
    assert!((faster.x - 2.0 * push.x).abs() < 1e-12);
    assert_eq!(
        velocity_repulsion(2.0, (10.0, away), 50.0, -closing),
        DVec2::ZERO
    );
    assert_eq!(
        velocity_repulsion(2.0, (10.0, away), 50.0, DVec2::Y),
        DVec2::ZERO
    );
    assert_eq!(
        velocity_repulsion(2.0, (60.0, away), 50.0, closing),
        DVec2::ZERO
    );
    assert_eq!(
        velocity_repulsion(0.0, (10.0, away), 50.0, closing),
        DVec2::ZERO
    );
}

#[test]
fn velocity_aware_repulsion_keeps_farther_from_the_head_on_disc() {
    let mut plain = Scene::builtin("head-on").unwrap();
    plain.field.mode = FieldMode::Conventional;
    let mut aware = plain.clone();
    aware.gains.k_v = 1000.0;
    assert!(aware.in_time());
    let closest = |s: &Scene| plan(s).timing.unwrap().clearance.unwrap();
    let (p, a) = (closest(&plain), closest(&aware));
    assert!(a > p + 10.0, "velocity-aware {a}, plain {p}");
    // A still scene with the term is planned in time too: the term needs the robot's velocity.
    let mut still = Scene::default_scene();
    still.gains.k_v = 1000.0;
    assert!(plan(&still).timing.is_some());
    assert!(plan(&Scene::default_scene()).timing.is_none());
}

#[test]
fn the_goal_velocity_attraction_leads_a_moving_goal() {
    let f = velocity_attraction(2.0, DVec2::new(0.0, 8.0), DVec2::new(20.0, 0.0));
    assert_eq!(f, DVec2::new(-40.0, 16.0));
    let plain = Scene::builtin("chase").unwrap();
    let mut leading = plain.clone();
    leading.gains.k_av = 0.05;
    let arrival = |s: &Scene| plan(s).timing.unwrap().arrival_time.unwrap();
    assert!(
        arrival(&leading) < arrival(&plain),
        "leading the goal arrives sooner: {} against {}",
        arrival(&leading),
        arrival(&plain)
    );
    // Too strong, it turns the robot round the goal before it gets there.
    leading.gains.k_av = 0.3;
    assert!(arrival(&leading) > arrival(&plain) + 5.0);
    let mut still = Scene::default_scene();
    still.gains.k_av = 0.05;
    assert!(still.in_time(), "the term needs the robot's velocity");
}
