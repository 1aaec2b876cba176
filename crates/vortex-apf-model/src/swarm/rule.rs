//! What one swarm step needs from a scene, checked once: the gains, which share of the
//! repulsion the mode uses, the vortex turn, the step length, the goal tolerance and the
//! robots' radius.

use crate::field::{CCW, CW};
use crate::scene::{swarm_field_problem, Direction, FieldMode, Gains, Scene};

/// The rule a swarm is stepped by. Built by [`SwarmRule::new`] or [`SwarmRule::from_scene`],
/// which refuse what a swarm cannot do, so a step never meets an unsupported mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwarmRule {
    gains: Gains,
    mode: FieldMode,
    direction: Direction,
    step: f64,
    goal_tolerance: f64,
    radius: f64,
}

impl SwarmRule {
    /// The rule of a scene's gains, field and planner for robots of `radius`.
    pub fn from_scene(scene: &Scene, radius: f64) -> Result<SwarmRule, String> {
        SwarmRule::new(
            scene.gains,
            scene.field.mode,
            scene.field.direction,
            (scene.planner.step, scene.planner.goal_tolerance),
            radius,
        )
    }

    /// A rule from its parts; `(step, goal_tolerance)` as the planner's settings of those names.
    ///
    /// Only the modes whose field is a sum of per-robot terms are stepped: `conventional`,
    /// `vortex` and `hybrid`. The vortex turn must be fixed (`cw` or `ccw`): `auto` picks a side
    /// of each body's line to the goal, and for a swarm the bodies are other robots moving
    /// every step, so it is refused rather than quietly replaced.
    pub fn new(
        gains: Gains,
        mode: FieldMode,
        direction: Direction,
        (step, goal_tolerance): (f64, f64),
        radius: f64,
    ) -> Result<SwarmRule, String> {
        if let Some(problem) = swarm_field_problem(mode, direction) {
            return Err(problem);
        }
        let positive = |key: &str, v: f64| {
            (v.is_finite() && v > 0.0)
                .then_some(())
                .ok_or_else(|| format!("{key} must be a finite number above 0, got {v}"))
        };
        positive("planner.step", step)?;
        positive("gains.rho0", gains.rho0)?;
        if !(goal_tolerance.is_finite() && goal_tolerance >= 0.0) {
            return Err(format!(
                "planner.goal_tolerance must be a finite number of at least 0, got {goal_tolerance}"
            ));
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(format!(
                "the robots' radius must be a finite number of at least 0, got {radius}"
            ));
        }
        Ok(SwarmRule {
            gains,
            mode,
            direction,
            step,
            goal_tolerance,
            radius,
        })
    }

    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    pub fn mode(&self) -> FieldMode {
        self.mode
    }

    /// The turn of the vortex share: `cw` or `ccw` (`cw` for a mode without vortex).
    pub fn direction(&self) -> Direction {
        match self.direction {
            Direction::Ccw => Direction::Ccw,
            Direction::Cw | Direction::Auto => Direction::Cw,
        }
    }

    /// The vortex turn's sign: +1 counter-clockwise, −1 clockwise.
    pub fn sign(&self) -> f64 {
        match self.direction() {
            Direction::Ccw => CCW,
            _ => CW,
        }
    }

    pub fn step(&self) -> f64 {
        self.step
    }

    pub fn goal_tolerance(&self) -> f64 {
        self.goal_tolerance
    }

    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The centre distance below which one robot repels another: ρ0 between their surfaces,
    /// plus both radii.
    pub fn reach(&self) -> f64 {
        self.gains.rho0 + 2.0 * self.radius
    }
}
