//! Several robots in one scene (`[[robots]]`): each with its own start, goal, body radius,
//! speed and field mode, each the others' moving obstacle.
//!
//! A scene holds either `[[robots]]` or the top-level `start` and `goal`. What a robot does
//! once at its goal is the entry's `on_arrival` (`stay`, the default, or `leave`);
//! `--set robots.on_arrival=leave` sets every entry at once. It is a key of each entry
//! because TOML cannot hold a `robots` table beside the `[[robots]]` array.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::{Direction, FieldMode, Scene};

/// What a robot at its goal becomes for the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OnArrival {
    /// It stays there, an obstacle to every other robot.
    #[default]
    Stay,
    /// It is taken out of the scene.
    Leave,
}

impl OnArrival {
    pub fn name(self) -> &'static str {
        match self {
            OnArrival::Stay => "stay",
            OnArrival::Leave => "leave",
        }
    }
}

/// One robot of a scene with several.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrowdRobot {
    pub start: DVec2,
    pub goal: DVec2,
    /// The body's radius (`robot.radius` unless given).
    pub radius: f64,
    /// Its speed in units per second (`planner.speed` unless given): its step is this speed
    /// times the shared period, so every robot steps at the same instants.
    pub speed: f64,
    pub mode: FieldMode,
    pub direction: Direction,
    pub on_arrival: OnArrival,
}

/// The robots of a scene, in the order of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Crowd {
    pub robots: Vec<CrowdRobot>,
}

impl Crowd {
    /// The same robots with their numbers changed: robot `order[k]` becomes robot k.
    pub fn reordered(&self, order: &[usize]) -> Crowd {
        Crowd {
            robots: order.iter().map(|&i| self.robots[i]).collect(),
        }
    }

    /// The surface distance between robots `i` and `j` standing at `a` and `b`.
    pub fn gap(&self, i: usize, j: usize, a: DVec2, b: DVec2) -> f64 {
        a.distance(b) - self.robots[i].radius - self.robots[j].radius
    }

    /// The least surface distance between robots `i` and `j` while each moves linearly from
    /// `before` to `after` over the same interval, and where in it (0 to 1) it falls: their
    /// offset changes linearly, and its least length is where its derivative vanishes,
    /// clamped to the interval.
    pub fn swept_gap(&self, i: usize, j: usize, before: &[DVec2], after: &[DVec2]) -> (f64, f64) {
        let offset = before[i] - before[j];
        let change = (after[i] - before[i]) - (after[j] - before[j]);
        let span = change.length_squared();
        let s = if span > 0.0 {
            (-offset.dot(change) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (self.gap(i, j, offset + s * change, DVec2::ZERO), s)
    }
}

impl Scene {
    /// Whether the scene plans one robot: neither `[[robots]]` nor `[swarm]`.
    pub fn has_one_robot(&self) -> bool {
        self.crowd.is_none() && self.swarm.is_none()
    }

    /// The scene with every robot in `mode` (and `direction`, if given): the field's own, and
    /// each `[[robots]]` entry's.
    pub fn with_every_robot_in(mut self, mode: FieldMode, direction: Option<Direction>) -> Scene {
        self.field.mode = mode;
        if let Some(direction) = direction {
            self.field.direction = direction;
        }
        if let Some(crowd) = &mut self.crowd {
            for r in &mut crowd.robots {
                r.mode = mode;
                r.direction = direction.unwrap_or(r.direction);
            }
        }
        self
    }

    /// The scene with every robot turning `direction` (the field's own, and each entry's).
    pub fn with_every_robot_turning(mut self, direction: Direction) -> Scene {
        self.field.direction = direction;
        for r in self.crowd.iter_mut().flat_map(|c| c.robots.iter_mut()) {
            r.direction = direction;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_swept_pair_that_passes_through_each_other_touches() {
        let robot = CrowdRobot {
            start: DVec2::ZERO,
            goal: DVec2::X,
            radius: 1.0,
            speed: 1.0,
            mode: FieldMode::Vortex,
            direction: Direction::Cw,
            on_arrival: OnArrival::Stay,
        };
        let crowd = Crowd {
            robots: vec![robot, robot],
        };
        let before = [DVec2::new(-5.0, 0.0), DVec2::new(5.0, 0.0)];
        let after = [DVec2::new(5.0, 0.0), DVec2::new(-5.0, 0.0)];
        // At both ends 8 apart, in the middle of the step on top of each other.
        assert_eq!(crowd.swept_gap(0, 1, &before, &after), (-2.0, 0.5));
        // The offset runs from (-10, 0) to (10, 6): 60 / |(20, 6)| from the origin at the closest.
        let beside = [DVec2::new(5.0, 6.0), DVec2::new(-5.0, 0.0)];
        let (g, _) = crowd.swept_gap(0, 1, &before, &beside);
        assert!((g - (60.0 / 436.0_f64.sqrt() - 2.0)).abs() < 1e-12, "{g}");
    }
}
