//! How a body or the goal moves: not at all, at a constant velocity, or along a path of timed
//! waypoints with a rule for after its last one. Motion is rigid (a body keeps its shape and
//! orientation), and a scene is a function of time: [`Scene::at`] is its still snapshot at one
//! instant, so every evaluator, kernel and figure keeps working on still scenes.

use std::borrow::Cow;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::{Obstacle, Scene, Shape};

/// What a path does after its last waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Repeat {
    /// Stays at the last waypoint.
    #[default]
    Hold,
    /// Jumps back to the first waypoint and runs the path again.
    Loop,
    /// Runs the path backwards to the first waypoint, then forwards again.
    Bounce,
}

impl Repeat {
    pub const ALL: [Repeat; 3] = [Repeat::Hold, Repeat::Loop, Repeat::Bounce];

    pub fn name(self) -> &'static str {
        match self {
            Repeat::Hold => "hold",
            Repeat::Loop => "loop",
            Repeat::Bounce => "bounce",
        }
    }
}

/// Timed waypoints of a reference point, linear between them: `(t, position)` with the times
/// strictly increasing (validation ensures it), at least two of them. Before the first time the
/// point waits at the first waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    pub points: Vec<(f64, DVec2)>,
    pub repeat: Repeat,
}

impl TimedPath {
    fn first(&self) -> f64 {
        self.points[0].0
    }

    fn span(&self) -> f64 {
        self.points[self.points.len() - 1].0 - self.first()
    }

    /// The time on the path that time `t` maps to, and whether the path runs backwards then.
    fn local(&self, t: f64) -> (f64, bool) {
        let (t0, span) = (self.first(), self.span());
        if t <= t0 {
            return (t0, false);
        }
        let since = t - t0;
        match self.repeat {
            Repeat::Hold => (t.min(t0 + span), false),
            Repeat::Loop => (t0 + since.rem_euclid(span), false),
            Repeat::Bounce => {
                let phase = since.rem_euclid(2.0 * span);
                if phase <= span {
                    (t0 + phase, false)
                } else {
                    (t0 + 2.0 * span - phase, true)
                }
            }
        }
    }

    /// The segment `[i, i + 1]` that holds path time `tau`.
    fn segment(&self, tau: f64) -> usize {
        let last = self.points.len() - 2;
        self.points[1..]
            .iter()
            .position(|&(t, _)| tau <= t)
            .unwrap_or(last)
            .min(last)
    }

    /// Where the reference point is at time `t`.
    pub fn position(&self, t: f64) -> DVec2 {
        let (tau, _) = self.local(t);
        let i = self.segment(tau);
        let ((ta, a), (tb, b)) = (self.points[i], self.points[i + 1]);
        a.lerp(b, ((tau - ta) / (tb - ta)).clamp(0.0, 1.0))
    }

    /// Its velocity at time `t` (the segment's; zero while it waits or holds).
    pub fn velocity(&self, t: f64) -> DVec2 {
        let (t0, span) = (self.first(), self.span());
        if t < t0 || (self.repeat == Repeat::Hold && t >= t0 + span) {
            return DVec2::ZERO;
        }
        let (tau, backwards) = self.local(t);
        let i = self.segment(tau);
        let ((ta, a), (tb, b)) = (self.points[i], self.points[i + 1]);
        let v = (b - a) / (tb - ta);
        if backwards {
            -v
        } else {
            v
        }
    }

    /// The times strictly between `from` and `to` at which the velocity changes: waypoints, and
    /// the turns of a loop or a bounce. Between two of them the motion is linear.
    fn breaks(&self, from: f64, to: f64) -> Vec<f64> {
        let (t0, span) = (self.first(), self.span());
        let offsets: Vec<f64> = self.points.iter().map(|&(t, _)| t - t0).collect();
        let (period, local): (f64, Vec<f64>) = match self.repeat {
            Repeat::Hold => {
                let inside = offsets.iter().map(|o| t0 + o);
                return inside.filter(|&t| from < t && t < to).collect();
            }
            Repeat::Loop => (span, offsets),
            Repeat::Bounce => {
                let back = offsets.iter().map(|o| 2.0 * span - o);
                (2.0 * span, offsets.iter().copied().chain(back).collect())
            }
        };
        let first_period = ((from.max(t0) - t0) / period).floor() as i64;
        let mut times = Vec::new();
        let mut k = first_period;
        while t0 + k as f64 * period < to {
            let base = t0 + k as f64 * period;
            times.extend(
                local
                    .iter()
                    .map(|o| base + o)
                    .filter(|&t| from < t && t < to),
            );
            k += 1;
        }
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }
}

/// How a body or the goal moves.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Motion {
    /// It stays where the scene puts it.
    #[default]
    Still,
    /// World units a second; the position written in the scene is where it is at time 0.
    Velocity(DVec2),
    /// Its reference point (a disc's or point's centre, a polygon's vertex mean; the goal
    /// itself) follows these waypoints.
    Path(TimedPath),
}

impl Motion {
    pub fn is_still(&self) -> bool {
        match self {
            Motion::Still => true,
            Motion::Velocity(v) => *v == DVec2::ZERO,
            Motion::Path(_) => false,
        }
    }

    /// The same motion for a thing moved by `shift`: a path's waypoints move with it; a velocity
    /// carries the moved thing as it did the thing.
    pub fn translated(&self, shift: DVec2) -> Motion {
        match self {
            Motion::Path(path) => Motion::Path(TimedPath {
                points: path.points.iter().map(|&(t, p)| (t, p + shift)).collect(),
                repeat: path.repeat,
            }),
            still_or_velocity => still_or_velocity.clone(),
        }
    }

    /// How far a thing whose reference point is written at `reference` has moved at time `t`.
    pub fn displacement(&self, reference: DVec2, t: f64) -> DVec2 {
        match self {
            Motion::Still => DVec2::ZERO,
            Motion::Velocity(v) => *v * t,
            Motion::Path(path) => path.position(t) - reference,
        }
    }

    /// Its velocity at time `t`.
    pub fn velocity(&self, t: f64) -> DVec2 {
        match self {
            Motion::Still => DVec2::ZERO,
            Motion::Velocity(v) => *v,
            Motion::Path(path) => path.velocity(t),
        }
    }

    /// `from`, every time in between at which the velocity changes, and `to`: the pieces over
    /// which the motion is linear.
    pub fn pieces(&self, from: f64, to: f64) -> Vec<f64> {
        let mut times = vec![from];
        if let Motion::Path(path) = self {
            times.extend(path.breaks(from, to));
        }
        times.push(to);
        times
    }
}

impl Shape {
    /// The same body moved by `d`.
    pub fn translated(&self, d: DVec2) -> Shape {
        match self {
            Shape::Point { center } => Shape::Point {
                center: *center + d,
            },
            Shape::Circle { center, radius } => Shape::Circle {
                center: *center + d,
                radius: *radius,
            },
            Shape::Polygon { vertices, rounding } => Shape::Polygon {
                vertices: vertices.iter().map(|v| *v + d).collect(),
                rounding: *rounding,
            },
        }
    }
}

impl Obstacle {
    /// How far the body has moved from where the scene writes it, at time `t`.
    pub fn displacement(&self, t: f64) -> DVec2 {
        self.motion.displacement(self.centroid(), t)
    }

    /// The same body and motion moved by `shift` at every instant.
    pub fn translated(&self, shift: DVec2) -> Obstacle {
        Obstacle {
            shape: self.shape.translated(shift),
            motion: self.motion.translated(shift),
            ..self.clone()
        }
    }

    /// The body where it is at time `t`, still.
    pub fn at(&self, t: f64) -> Obstacle {
        Obstacle {
            shape: self.shape.translated(self.displacement(t)),
            motion: Motion::Still,
            ..self.clone()
        }
    }
}

impl Scene {
    /// Whether anything in the scene moves (a body or the goal).
    pub fn moves(&self) -> bool {
        !self.goal_motion.is_still() || self.obstacles.iter().any(|o| !o.motion.is_still())
    }

    /// Whether the scene is planned in time: something moves, the force depends on the robot's
    /// velocity (`gains.k_v`, `gains.k_av`), which only a run in time has, or the robot is a
    /// unicycle, whose state carries from one control period to the next, or there are several
    /// robots, each the others' moving body.
    pub fn in_time(&self) -> bool {
        self.moves()
            || self.gains.k_v > 0.0
            || self.gains.k_av > 0.0
            || self.robot.is_unicycle()
            || self.crowd.is_some()
    }

    /// Where the goal is at time `t`.
    pub fn goal_at(&self, t: f64) -> DVec2 {
        self.goal + self.goal_motion.displacement(self.goal, t)
    }

    /// The still scene at time `t`: every body and the goal where they are then, nothing
    /// moving, and `t` as its time. Map cells never move.
    pub fn at(&self, t: f64) -> Scene {
        Scene {
            time: t,
            goal: self.goal_at(t),
            goal_motion: Motion::Still,
            obstacles: self.obstacles.iter().map(|o| o.at(t)).collect(),
            ..self.clone()
        }
    }

    /// The scene as it stands at its own time: itself when nothing moves, else [`Scene::at`]
    /// its `time`. What a field figure, an export or a critical-point search of one instant
    /// evaluates.
    pub fn snapshot(&self) -> Cow<'_, Scene> {
        if self.moves() {
            Cow::Owned(self.at(self.time))
        } else {
            Cow::Borrowed(self)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(repeat: Repeat) -> TimedPath {
        TimedPath {
            points: vec![
                (1.0, DVec2::new(0.0, 0.0)),
                (3.0, DVec2::new(4.0, 0.0)),
                (4.0, DVec2::new(4.0, 2.0)),
            ],
            repeat,
        }
    }

    #[test]
    fn a_path_is_linear_between_waypoints_and_waits_before_the_first() {
        let p = path(Repeat::Hold);
        assert_eq!(p.position(0.0), DVec2::ZERO);
        assert_eq!(p.position(2.0), DVec2::new(2.0, 0.0));
        assert_eq!(p.position(3.5), DVec2::new(4.0, 1.0));
        assert_eq!(p.position(9.0), DVec2::new(4.0, 2.0));
        assert_eq!(p.velocity(2.0), DVec2::new(2.0, 0.0));
        assert_eq!(p.velocity(0.5), DVec2::ZERO);
        assert_eq!(p.velocity(5.0), DVec2::ZERO);
    }

    #[test]
    fn loop_and_bounce_repeat_the_path() {
        let looped = path(Repeat::Loop);
        assert_eq!(looped.position(5.0), DVec2::new(2.0, 0.0));
        let bounced = path(Repeat::Bounce);
        // 1 s past the end, running back: half-way down the last segment.
        assert_eq!(bounced.position(4.5), DVec2::new(4.0, 1.0));
        assert_eq!(bounced.velocity(4.5), DVec2::new(0.0, -2.0));
        assert_eq!(bounced.position(7.0), DVec2::ZERO);
        assert_eq!(bounced.position(8.0), DVec2::new(2.0, 0.0));
    }

    #[test]
    fn pieces_split_at_every_change_of_velocity() {
        let p = Motion::Path(path(Repeat::Bounce));
        assert_eq!(p.pieces(2.0, 5.5), vec![2.0, 3.0, 4.0, 5.0, 5.5]);
        assert_eq!(Motion::Velocity(DVec2::X).pieces(0.0, 1.0), vec![0.0, 1.0]);
        let looped = Motion::Path(path(Repeat::Loop));
        assert_eq!(looped.pieces(3.5, 6.5), vec![3.5, 4.0, 6.0, 6.5]);
    }
}
