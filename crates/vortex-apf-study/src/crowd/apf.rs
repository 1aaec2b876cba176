//! A crowd scene planned by the potential field: every robot in one variant, through the
//! model's crowd planner, which decides every outcome (reached, collided on a swept check,
//! trapped, deadlock, iteration limit).

use vortex_apf_model::planner::plan_crowd;
use vortex_apf_model::scene::{Scene, Variant};

use super::{Measured, RobotEnd};

/// `scene` with every robot in `variant`, `gains.k_v` set to `k_v` (0: no velocity-aware
/// repulsion).
pub fn run(scene: &Scene, variant: Variant, k_v: f64) -> Measured {
    let mut scene = scene
        .clone()
        .with_every_robot_in(variant.mode, Some(variant.direction));
    scene.planner.escape = variant.escape;
    scene.gains.k_v = k_v;
    let plan = plan_crowd(&scene);
    let ends: Vec<RobotEnd> = plan
        .robots
        .iter()
        .map(|r| {
            let timing = r.plan.timing.as_ref();
            RobotEnd {
                outcome: r.outcome,
                arrival: timing.and_then(|t| Some(t.arrival_time? - t.start_time)),
                path_length: r.plan.path_length,
                distance_to_goal: r.plan.distance_to_goal,
            }
        })
        .collect();
    let least = plan.least_separation.map(|(gap, _)| gap);
    Measured::of(&scene, &ends, plan.iterations, least)
}
