//! Several robots: the built-in crowds' outcomes, and what a crowd's run must not depend on.

use glam::DVec2;
use vortex_apf_model::planner::{self, CrowdPlan, RobotOutcome};
use vortex_apf_model::scene::{Direction, FieldMode, Scene};

fn crowd(name: &str, mode: FieldMode, direction: Option<Direction>) -> CrowdPlan {
    let scene = Scene::builtin(name)
        .unwrap()
        .with_every_robot_in(mode, direction);
    planner::plan_crowd(&scene)
}

fn outcomes(plan: &CrowdPlan) -> Vec<RobotOutcome> {
    plan.robots.iter().map(|r| r.outcome).collect()
}

/// Where robot `i` is at time `t`, from its path and times alone (linear between iterations;
/// where it stopped, after it stopped).
fn position(plan: &CrowdPlan, i: usize, t: f64) -> DVec2 {
    let p = &plan.robots[i].plan;
    let times = &p.timing.as_ref().expect("a crowd runs in time").times;
    match times.iter().position(|&tk| tk > t) {
        None => *p.path.last().unwrap(),
        Some(0) => p.path[0],
        Some(k) => {
            let s = (t - times[k - 1]) / (times[k] - times[k - 1]);
            p.path[k - 1].lerp(p.path[k], s)
        }
    }
}

/// The least distance between the two robots' centres over the run, sampled ten times a step.
fn least_centre_distance(plan: &CrowdPlan) -> f64 {
    let samples = plan.iterations * 10;
    (0..=samples)
        .map(|k| k as f64 * plan.step_time / 10.0)
        .map(|t| position(plan, 0, t).distance(position(plan, 1, t)))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn swap_deadlocks_with_plain_repulsion() {
    let plan = crowd("swap", FieldMode::Conventional, None);
    assert_eq!(outcomes(&plan), [RobotOutcome::Deadlock; 2]);
    assert_eq!(plan.makespan(), None);
}

#[test]
fn swap_passes_with_a_clockwise_vortex_without_touching() {
    let plan = crowd("swap", FieldMode::Vortex, Some(Direction::Cw));
    assert_eq!(outcomes(&plan), [RobotOutcome::Reached; 2]);
    let radii: f64 = Scene::builtin("swap")
        .unwrap()
        .crowd
        .unwrap()
        .robots
        .iter()
        .map(|r| r.radius)
        .sum();
    let least = least_centre_distance(&plan);
    assert!(least > radii, "centres {least} apart, radii {radii}");
    // The run's own swept separation agrees with the sampled one.
    let (gap, _) = plan.least_separation.unwrap();
    assert!(
        (gap - (least - radii)).abs() < 0.05,
        "swept {gap}, sampled {}",
        least - radii
    );
}

#[test]
fn circle_8_makes_a_roundabout_with_a_clockwise_vortex() {
    let plan = crowd("circle-8", FieldMode::Vortex, Some(Direction::Cw));
    assert_eq!(outcomes(&plan), [RobotOutcome::Reached; 8]);
    assert!(plan.least_separation.unwrap().0 > 0.0);
    let conventional = crowd("circle-8", FieldMode::Conventional, None);
    assert_eq!(conventional.count(RobotOutcome::Reached), 0);
}

#[test]
fn a_run_does_not_depend_on_the_order_of_the_robots() {
    let scene = Scene::builtin("circle-8").unwrap();
    let plan = planner::plan_crowd(&scene);
    let order = [5, 2, 7, 0, 3, 6, 1, 4];
    let mut renumbered = scene.clone();
    renumbered.crowd = Some(scene.crowd.as_ref().unwrap().reordered(&order));
    let other = planner::plan_crowd(&renumbered);
    for (k, &i) in order.iter().enumerate() {
        assert_eq!(other.robots[k].outcome, plan.robots[i].outcome);
        assert_eq!(
            other.robots[k].plan.path, plan.robots[i].plan.path,
            "robot {i}"
        );
    }
    assert_eq!(other.least_separation, plan.least_separation);
}

/// The scene file `name` with its top-level start and goal moved into one `[[robots]]` entry.
fn as_one_of_robots(name: &str) -> (Scene, Scene) {
    let text = vortex_apf_model::scene::builtin_text(name).unwrap();
    let single = Scene::from_toml_str(text, name, &[]).unwrap();
    let [sx, sy] = single.start.to_array();
    let [gx, gy] = single.goal.to_array();
    let entry = format!("\n[[robots]]\nstart = [{sx:?}, {sy:?}]\ngoal = [{gx:?}, {gy:?}]\n");
    let without: String = text
        .lines()
        .filter(|l| !l.starts_with("start =") && !l.starts_with("goal ="))
        .map(|l| format!("{l}\n"))
        .collect();
    let robots = Scene::from_toml_str(&(without + &entry), name, &["robot.radius=2.0".into()]);
    let single = Scene::from_toml_str(text, name, &["robot.radius=2.0".into()]).unwrap();
    (single, robots.unwrap())
}

#[test]
fn one_robot_of_robots_plans_as_the_scene_of_one_robot() {
    for name in ["sarog", "head-on", "narrow-gap"] {
        let (single, robots) = as_one_of_robots(name);
        let alone = planner::plan(&single);
        let together = planner::plan_crowd(&robots);
        let r = &together.robots[0].plan;
        assert_eq!(r.outcome, alone.outcome, "{name}");
        assert_eq!(r.iterations, alone.iterations, "{name}");
        for (a, b) in r.path.iter().zip(&alone.path) {
            assert!(a.distance(*b) < 1e-9, "{name}: {a} against {b}");
        }
        assert_eq!(r.min_clearance.len(), alone.min_clearance.len());
    }
}
