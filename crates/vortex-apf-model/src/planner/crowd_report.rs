//! A crowd's run as `plan --json` and Python report it: every robot's path with its times,
//! outcome, length and arrival, and the run's figures.

use serde::Serialize;

use super::crowd::{CrowdPlan, Hit, RobotOutcome};
use crate::scene::{Direction, FieldMode, Scene};

/// One robot of a crowd's run.
#[derive(Debug, Clone, Serialize)]
pub struct RobotReport {
    pub robot: usize,
    pub mode: FieldMode,
    pub direction: Direction,
    pub radius: f64,
    pub speed: f64,
    pub outcome: RobotOutcome,
    /// What it collided with: `{"robot": j}` or `{"body": i}`.
    pub hit: Option<Hit>,
    pub iterations: usize,
    pub length: f64,
    /// When it reached its goal, in seconds.
    pub arrival: Option<f64>,
    pub path: Vec<[f64; 2]>,
    pub times: Vec<f64>,
}

/// A crowd's whole run.
#[derive(Debug, Clone, Serialize)]
pub struct CrowdReport {
    /// Which run of the scene this is: `scene` (every robot in its own mode) or the mode every
    /// robot was put in.
    pub variant: String,
    pub robots: Vec<RobotReport>,
    /// The share of robots that reached their goals.
    pub success: f64,
    /// Robots that collided, with a body or another robot.
    pub collisions: usize,
    pub deadlocks: usize,
    /// When the last robot arrived, if every robot did.
    pub makespan: Option<f64>,
    /// The sum of the arrival times of the robots that arrived.
    pub arrival_sum: f64,
    /// The least surface distance between two robots over the run, and when.
    pub least_separation: Option<f64>,
    pub least_separation_time: Option<f64>,
    pub iterations: usize,
    pub step_time: f64,
}

impl CrowdPlan {
    /// The report of this run of `scene`'s robots under `variant`'s name.
    pub fn report(&self, scene: &Scene, variant: &str) -> CrowdReport {
        let crowd = scene
            .crowd
            .as_ref()
            .expect("a crowd's plan comes from a scene with robots");
        let robots = self
            .robots
            .iter()
            .zip(&crowd.robots)
            .enumerate()
            .map(|(i, (r, about))| RobotReport {
                robot: i,
                mode: about.mode,
                direction: about.direction,
                radius: about.radius,
                speed: about.speed,
                outcome: r.outcome,
                hit: r.hit,
                iterations: r.plan.iterations,
                length: r.plan.path_length,
                arrival: r.plan.timing.as_ref().and_then(|t| t.arrival_time),
                path: r.plan.path.iter().map(|p| p.to_array()).collect(),
                times: r
                    .plan
                    .timing
                    .as_ref()
                    .map(|t| t.times.clone())
                    .unwrap_or_default(),
            })
            .collect();
        CrowdReport {
            variant: variant.to_string(),
            robots,
            success: self.success(),
            collisions: self.count(RobotOutcome::Collided),
            deadlocks: self.count(RobotOutcome::Deadlock),
            makespan: self.makespan(),
            arrival_sum: self.arrival_sum(),
            least_separation: self.least_separation.map(|(d, _)| d),
            least_separation_time: self.least_separation.map(|(_, t)| t),
            iterations: self.iterations,
            step_time: self.step_time,
        }
    }
}
