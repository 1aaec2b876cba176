//! The unicycle: a differential drive that follows the force's direction. Each control period
//! of `dt` seconds it holds one forward speed v and one turn rate ω, chosen from the heading
//! error e = wrap(θ_F − θ) between the force's direction θ_F and its own heading θ:
//!
//! - ω = e / dt (face the force by the period's end), clipped to ±`w_max`, then to within
//!   `alpha_max`·dt of the last period's;
//! - v = `v_max`·max(0, cos e), so the robot turns in place while the force points behind it,
//!   capped at the speed from which it can still stop within d, its distance to the goal
//!   (so it never passes the goal), then clipped to within `a_max`·dt of the last period's and
//!   to [0, `v_max`].
//!
//! Over the period the robot moves exactly along the arc these give (a straight line when
//! ω = 0). It never slides sideways and never reverses.

use std::f64::consts::{PI, TAU};

use glam::DVec2;
use serde::Serialize;

use crate::scene::DriveLimits;

/// A unicycle's state: where it heads, and the speed and turn rate it last held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveState {
    pub heading: f64,
    pub v: f64,
    pub w: f64,
}

/// An angle in (−π, π].
pub fn wrap(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(TAU) - PI;
    if a == -PI {
        PI
    } else {
        a
    }
}

/// The commands of the next period (see the module's rule), from `last` toward `force`, the
/// goal `to_goal` away.
pub fn command(limits: &DriveLimits, last: DriveState, force: DVec2, to_goal: f64) -> DriveState {
    let dt = limits.dt;
    let error = wrap(force.to_angle() - last.heading);
    let w_step = limits.alpha_max * dt;
    let w = (error / dt)
        .clamp(-limits.w_max, limits.w_max)
        .clamp(last.w - w_step, last.w + w_step);
    let wanted = (limits.v_max * error.cos().max(0.0)).min(stopping_speed(limits, to_goal));
    let v_step = limits.a_max * dt;
    let v = wanted
        .clamp(last.v - v_step, last.v + v_step)
        .clamp(0.0, limits.v_max);
    DriveState {
        heading: last.heading,
        v,
        w,
    }
}

/// The fastest speed from which the robot can still stop within `d`, braking at `a_max` a
/// period at a time: the v with v²/(2·a_max) + v·dt = d. A speed under it stays under it period
/// after period while the robot brakes (the sum drops by at least the distance covered), and a
/// period at it never covers more than d; with no acceleration limit it is d / dt.
fn stopping_speed(limits: &DriveLimits, d: f64) -> f64 {
    let (a, dt) = (limits.a_max, limits.dt);
    if a.is_infinite() {
        return d / dt;
    }
    (a * a * dt * dt + 2.0 * a * d).sqrt() - a * dt
}

/// Where speed `v` and turn rate `w` held for `dt` take a robot at `q` heading `heading`, and
/// its heading then: the exact arc (radius v / w), or the straight line when the turn is too
/// small to tell from one.
pub fn integrate(q: DVec2, heading: f64, (v, w): (f64, f64), dt: f64) -> (DVec2, f64) {
    let turn = w * dt;
    let end = heading + turn;
    if turn.abs() < 1e-9 {
        return (q + v * dt * DVec2::from_angle(heading), wrap(end));
    }
    let r = v / w;
    let moved = DVec2::new(end.sin() - heading.sin(), heading.cos() - end.cos());
    (q + r * moved, wrap(end))
}

/// A unicycle run's state at every path point: the heading there, and the speed and turn rate
/// of the period that ended there (0 at the start, where the robot stands still).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DriveTrace {
    pub headings: Vec<f64>,
    pub speeds: Vec<f64>,
    pub turn_rates: Vec<f64>,
    /// The largest |ω|, |dv/dt| and |dω/dt| over the run.
    pub max_turn_rate: f64,
    pub max_acceleration: f64,
    pub max_angular_acceleration: f64,
    /// The start and every position reached by a period that drove (not turned in place).
    #[serde(skip)]
    pub driven: Vec<DVec2>,
}

impl DriveTrace {
    pub fn starting(start: DVec2, heading: f64) -> DriveTrace {
        DriveTrace {
            driven: vec![start],
            headings: vec![heading],
            speeds: vec![0.0],
            turn_rates: vec![0.0],
            ..Default::default()
        }
    }

    pub fn last(&self) -> DriveState {
        let n = self.headings.len() - 1;
        DriveState {
            heading: self.headings[n],
            v: self.speeds[n],
            w: self.turn_rates[n],
        }
    }

    /// Notes the period that held `command` and ended heading `heading`, `dt` long.
    pub fn push(&mut self, command: DriveState, heading: f64, dt: f64) {
        let last = self.last();
        self.max_turn_rate = self.max_turn_rate.max(command.w.abs());
        self.max_acceleration = self.max_acceleration.max((command.v - last.v).abs() / dt);
        let turn_change = (command.w - last.w).abs() / dt;
        self.max_angular_acceleration = self.max_angular_acceleration.max(turn_change);
        self.headings.push(heading);
        self.speeds.push(command.v);
        self.turn_rates.push(command.w);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> DriveLimits {
        DriveLimits {
            v_max: 0.22,
            w_max: 2.84,
            a_max: 1.0,
            alpha_max: 10.0,
            heading: None,
            dt: 0.1,
        }
    }

    #[test]
    fn angles_wrap_into_a_half_open_turn() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-PI) - PI).abs() < 1e-12);
        assert!((wrap(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap(-0.5 - TAU) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn an_arc_ends_where_its_circle_says() {
        // A quarter turn at 1 rad/s and speed 1: radius 1, from (0, 0) heading +x.
        let (q, heading) = integrate(DVec2::ZERO, 0.0, (1.0, 1.0), PI / 2.0);
        assert!(q.distance(DVec2::new(1.0, 1.0)) < 1e-12, "{q}");
        assert!((heading - PI / 2.0).abs() < 1e-12);
        let (q, _) = integrate(DVec2::ZERO, PI / 2.0, (2.0, 0.0), 0.5);
        assert!(q.distance(DVec2::new(0.0, 1.0)) < 1e-12);
    }

    #[test]
    fn a_force_behind_the_robot_turns_it_in_place_within_its_limits() {
        let still = DriveState {
            heading: 0.0,
            v: 0.0,
            w: 0.0,
        };
        let c = command(&limits(), still, DVec2::NEG_X, 10.0);
        assert_eq!(c.v, 0.0);
        // α_max·dt = 1 rad/s is as far as the turn rate may change in one period.
        assert!((c.w.abs() - 1.0).abs() < 1e-12, "{c:?}");
        let ahead = command(&limits(), still, DVec2::X, 10.0);
        assert!(
            (ahead.v - 0.1).abs() < 1e-12,
            "a_max·dt from rest: {ahead:?}"
        );
    }

    #[test]
    fn a_robot_driving_at_the_goal_brakes_onto_it_without_passing_it() {
        let limits = limits();
        let goal = 1.0;
        let (mut x, mut last) = (
            0.0,
            DriveState {
                heading: 0.0,
                v: 0.0,
                w: 0.0,
            },
        );
        for _ in 0..200 {
            let c = command(&limits, last, DVec2::X, goal - x);
            assert!(
                (c.v - last.v).abs() <= limits.a_max * limits.dt + 1e-12,
                "{c:?}"
            );
            x += c.v * limits.dt;
            assert!(x <= goal + 1e-12, "passed the goal: {x}");
            last = c;
        }
        assert!(goal - x < 1e-6, "stopped {} short", goal - x);
    }
}
