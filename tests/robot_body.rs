//! A robot with a radius (`robot.radius`): the scene's bodies grown by it, so a gap narrower
//! than the robot is closed, reached paths keep the radius from every body, and bad radii and
//! starts within the radius of a body are refused in one line.

use glam::DVec2;
use vortex_apf::basins::basins_cpu;
use vortex_apf::geometry::signed_distance;
use vortex_apf::grid::GridSpec;
use vortex_apf::planner::{plan, plan_from, Outcome, PlanResult};
use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf::rng::Rng;
use vortex_apf::scene::Scene;

fn narrow_gap(radius: f64) -> Scene {
    Scene::load(Some("narrow-gap"), &[format!("robot.radius={radius}")]).unwrap()
}

/// Whether the path crosses the line between the two discs of `narrow-gap`, through the gap.
fn through_the_gap(run: &PlanResult) -> bool {
    run.path
        .windows(2)
        .any(|w| (w[0].x - 200.0) * (w[1].x - 200.0) <= 0.0 && (135.0..165.0).contains(&w[0].y))
}

#[test]
fn a_gap_narrower_than_the_robot_is_closed() {
    // The discs leave a gap 30 wide: a robot of radius 10 passes, one of radius 16 cannot.
    let slim = plan(&narrow_gap(10.0));
    assert_eq!(slim.outcome, Outcome::Reached);
    assert!(through_the_gap(&slim));
    let wide = plan(&narrow_gap(16.0));
    assert!(!through_the_gap(&wide), "{:?}", wide.outcome);
    // The basin map: the starts in line with the gap reach the goal through it, until the robot
    // is too wide for it.
    for (radius, reached_in_line) in [(0.0, true), (16.0, false)] {
        let scene = narrow_gap(radius);
        let spec = GridSpec::new(scene.bounds, 40, 30).unwrap();
        let map = basins_cpu(&scene, spec);
        let row = 15; // y = 155, in line with the gap
        let left: Vec<Outcome> = (0..10).map(|i| map.outcomes[row * 40 + i]).collect();
        let all_reached = left.iter().all(|&o| o == Outcome::Reached);
        assert_eq!(all_reached, reached_in_line, "radius {radius}: {left:?}");
    }
}

/// The least distance from the segment a→b to a body, sampled every tenth of a step.
fn least_along(shape: &vortex_apf::geometry::Shape, a: DVec2, b: DVec2) -> f64 {
    (0..=10)
        .map(|k| signed_distance(shape, a.lerp(b, k as f64 / 10.0)))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn reached_paths_keep_the_radius_from_every_body() {
    let mut rng = Rng::new(8);
    let mut reached = 0;
    for i in 0..20 {
        let spec = RandomSceneSpec::new(4 + i % 5, ShapeKind::ALL.to_vec(), false);
        let base = spec.generate(&mut rng);
        let radius = rng.range(1.0, 6.0);
        let text = base
            .to_toml_string()
            .replace("[gains]", "[robot]\nradius = 0.0\n\n[gains]");
        let text = text.replace("radius = 0.0\n", &format!("radius = {radius}\n"));
        let Ok(scene) = Scene::from_toml_str(&text, "random", &[]) else {
            continue; // the start or goal lies within the radius of a body
        };
        let written = Scene::from_toml_str(&base.to_toml_string(), "written", &[]).unwrap();
        let run = plan_from(&scene, scene.start);
        if run.outcome != Outcome::Reached {
            continue;
        }
        reached += 1;
        // A step's chord may cut a grown body's curve (radius at least `radius`) by step²/8r.
        let slack = scene.planner.step.powi(2) / (8.0 * radius);
        for o in &written.obstacles {
            let least = run
                .path
                .windows(2)
                .map(|w| least_along(&o.shape, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                least >= radius - slack,
                "scene {i}: {least} from a body, radius {radius}"
            );
        }
    }
    assert!(reached >= 8, "only {reached} runs reached");
}

fn refused(scene: &str, overrides: &[&str]) -> (i32, String) {
    let mut args = vec!["--scene", scene];
    for o in overrides {
        args.extend(["--set", o]);
    }
    args.push("plan");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vortex-apf"))
        .args(&args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    (out.status.code().unwrap_or(-1), stderr)
}

#[test]
fn bad_radii_and_starts_within_the_radius_are_refused_in_one_line() {
    let cases = [
        (
            vec!["robot.radius=-1"],
            "key `robot.radius`: must not be negative, got -1",
        ),
        (
            vec!["robot.radius=nan"],
            "key `robot.radius`: must be a finite number",
        ),
        (
            vec!["robot.radius=150"],
            "key `start`: [30.0, 150.0] lies within robot.radius (150) of the body of obstacles[0]",
        ),
    ];
    for (overrides, expected) in cases {
        let (code, stderr) = refused("narrow-gap", &overrides);
        assert_eq!(code, 2, "{overrides:?}: {stderr}");
        let line = stderr
            .lines()
            .find(|l| l.starts_with("error: "))
            .unwrap_or("");
        assert!(line.contains(expected), "{overrides:?}: {stderr}");
    }
    let (code, stderr) = refused("tb3-world", &["robot.radius=0.5"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("within robot.radius (0.5) of a blocked cell"),
        "{stderr}"
    );
}

#[test]
fn a_scene_with_a_radius_writes_its_bodies_as_written() {
    let scene = narrow_gap(16.0);
    let text = scene.to_toml_string();
    assert!(text.contains("radius = 40.0"), "{text}");
    assert!(text.contains("radius = 16.0"), "{text}");
    let back = Scene::from_toml_str(&text, "back", &[]).unwrap();
    assert_eq!(back.obstacles, scene.obstacles, "grown once, not twice");
}
