//! The robot: its body's radius, and how it moves: a point that steps along the force (the
//! default, and what a scene without `[robot]` plans), or a differential drive modelled as a
//! unicycle, which turns and drives within speed, turn-rate and acceleration limits and cannot
//! slide sideways.
//!
//! A radius r is the configuration space: the scene holds every body grown by r (a disc's
//! radius and a polygon's rounding grow by r, a point becomes a disc of radius r, a map's
//! blocked cells spread to every cell whose centre lies within r of one), so that every
//! evaluator, kernel and planner measures from the robot's centre to a body's surface less r.
//! Figures draw the bodies as written, and the file writes them so.

use serde::{Deserialize, Serialize};

/// The robot's motion model (`robot.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RobotModel {
    /// Steps `planner.step` along the force, in any direction, at once.
    #[default]
    Point,
    /// A differential drive: a heading, a forward speed and a turn rate, each limited.
    Unicycle,
}

impl RobotModel {
    pub const ALL: [RobotModel; 2] = [RobotModel::Point, RobotModel::Unicycle];

    pub fn parse(name: &str) -> Option<RobotModel> {
        RobotModel::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            RobotModel::Point => "point",
            RobotModel::Unicycle => "unicycle",
        }
    }
}

impl std::fmt::Display for RobotModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A unicycle's limits and control period. Every limit is positive; infinity means none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimits {
    /// Largest forward speed (units per second); `planner.speed` unless given.
    pub v_max: f64,
    /// Largest turn rate (radians per second).
    pub w_max: f64,
    /// Largest change of forward speed (units per second²).
    pub a_max: f64,
    /// Largest change of turn rate (radians per second²).
    pub alpha_max: f64,
    /// The initial heading (radians from +x); toward the goal unless given.
    pub heading: Option<f64>,
    /// The control period in seconds: one iteration; `planner.step / planner.speed` unless given.
    pub dt: f64,
}

/// The robot as `[robot]` describes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    /// The body's radius (`robot.radius`), ≥ 0; 0 is a point.
    pub radius: f64,
    pub model: RobotModel,
    /// The unicycle's limits (read only when `model` is `unicycle`).
    pub drive: DriveLimits,
}

impl Robot {
    /// The point robot of a scene without `[robot]`, its would-be drive matching its steps.
    pub fn point(speed: f64, step: f64) -> Robot {
        Robot {
            radius: 0.0,
            model: RobotModel::Point,
            drive: DriveLimits::unlimited(speed, step),
        }
    }

    pub fn is_unicycle(&self) -> bool {
        self.model == RobotModel::Unicycle
    }
}

impl DriveLimits {
    /// No limit but the speed: the drive that retraces the point robot's steps most closely.
    pub fn unlimited(speed: f64, step: f64) -> DriveLimits {
        DriveLimits {
            v_max: speed,
            w_max: f64::INFINITY,
            a_max: f64::INFINITY,
            alpha_max: f64::INFINITY,
            heading: None,
            dt: step / speed,
        }
    }
}
