//! The planner in a world that moves: a small simulation loop. Iteration k lasts
//! dt = step / speed seconds and sees the scene's snapshot at t_k = time + k·dt: the robot reads
//! the force there, takes its step, and the step is checked against every body as it sweeps
//! over [t_k, t_k + dt] (both move linearly over each piece of the interval, so a body that
//! passes over the robot between two iterations is a collision). The clearance to every body is
//! followed over the same sweeps, so it is the least distance at any instant, not only at the
//! iterations.
//!
//! `auto` latches each body's turn when the robot enters its influence, as the still planner
//! does; a moving body's turn is the one that passes behind it ([`behind_sign`]).

use std::collections::HashMap;

use glam::DVec2;

use super::drive::{self, DriveTrace};
use super::{Outcome, PlanResult, Timing, Trap, VANISHED_FORCE};
use crate::field::{self, CCW, CW};
use crate::geometry::{distance_and_normal, signed_distance};
use crate::scene::{Direction, Escape, Scene};

/// How close to parallel the tangent and the relative velocity may be for [`behind_sign`] to
/// fall back to the still side rule (a body coming straight at the robot has no behind).
const HEAD_ON: f64 = 1e-9;

/// The vortex turn that passes behind a body moving at `body_velocity`: of the two ways round,
/// the one whose tangent at `q` runs against the body's velocity, so the robot slips round the
/// side the body is leaving. The body's own velocity decides, not its velocity relative to the
/// robot: on a collision course the relative velocity runs along the line between the two and
/// tells the sides apart no better than chance. A still body, or one coming straight at the
/// robot or going straight away from it, keeps the still side rule toward the goal.
pub fn behind_sign(centre: DVec2, body_velocity: DVec2, q: DVec2, goal: DVec2) -> f64 {
    // The way round that a counter-clockwise vortex sends the robot.
    let tangent = (q - centre).perp();
    let along = tangent.dot(body_velocity);
    if along.abs() <= HEAD_ON * tangent.length() * body_velocity.length() {
        return field::side_sign(centre, goal, q);
    }
    if along > 0.0 {
        CW
    } else {
        CCW
    }
}

/// The repulsion that grows with the robot's approach speed toward a body, after Ge & Cui
/// ("Dynamic motion planning for mobile robots using potential field method", Autonomous
/// Robots 13, 2002), in a simplified form: k_v · s · (1/ρ − 1/ρ0) along `away` (the unit vector
/// from the body to the robot), s the speed at which the robot closes on the body (its velocity
/// relative to the body, against `away`). Zero beyond ρ0 and while the robot moves away.
pub fn velocity_repulsion(
    k_v: f64,
    (distance, away): (f64, DVec2),
    rho0: f64,
    relative_velocity: DVec2,
) -> DVec2 {
    let closing = -relative_velocity.dot(away);
    if k_v == 0.0 || distance >= rho0 || closing <= 0.0 {
        return DVec2::ZERO;
    }
    k_v * closing * (1.0 / distance - 1.0 / rho0) * away
}

/// The attraction toward the goal's velocity, after Ge & Cui's attractive potential in the
/// relative velocity (their quadratic case, its factor 2 folded into the gain):
/// k_av · (v_goal − v_robot). It turns the robot to match a moving goal's velocity, leading the
/// goal rather than trailing it; with a still goal it only damps the robot's own velocity.
pub fn velocity_attraction(k_av: f64, goal_velocity: DVec2, robot_velocity: DVec2) -> DVec2 {
    k_av * (goal_velocity - robot_velocity)
}

/// The least signed distance from a point moving linearly from `a` to `b` to a body that moves
/// linearly by `da` to `db` over the same time, and where on the way (0 to 1) it falls. The
/// signed distance to a convex body is convex along a line, so a golden-section search finds it.
fn least_distance(
    scene: &Scene,
    i: usize,
    (a, b): (DVec2, DVec2),
    (da, db): (DVec2, DVec2),
) -> (f64, f64) {
    let shape = &scene.obstacles[i].shape;
    // In the body's frame the robot moves linearly from a − da to b − db.
    let (from, to) = (a - da, b - db);
    let distance = |s: f64| signed_distance(shape, from.lerp(to, s));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..48 {
        let m1 = hi - ratio * (hi - lo);
        let m2 = lo + ratio * (hi - lo);
        if distance(m1) <= distance(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    [
        (distance(0.0), 0.0),
        (distance(1.0), 1.0),
        (distance(0.5 * (lo + hi)), 0.5 * (lo + hi)),
    ]
    .into_iter()
    .min_by(|x, y| x.0.total_cmp(&y.0))
    .expect("three candidates")
}

/// One run in a moving scene: the path with its times, the latched turns and the clearances.
pub(super) struct Run<'a> {
    scene: &'a Scene,
    dt: f64,
    path: Vec<DVec2>,
    times: Vec<f64>,
    signs: HashMap<usize, f64>,
    /// Per geometric obstacle, the least distance over the run.
    clearance: Vec<f64>,
    /// The least distance to any body and when, once there is a body.
    closest: Option<(f64, f64)>,
    /// The least distance to a blocked map cell, within ρ0.
    map_clearance: Option<f64>,
    collided_with: Option<usize>,
    trap: Option<Trap>,
    /// A unicycle's state along the path; `None` for the point robot.
    drive: Option<DriveTrace>,
    /// The other robots of a crowd as this robot sees them this iteration; empty alone.
    pub(super) others: Vec<Neighbour>,
}

/// Another robot as a moving disc: its body number for the latched turns (after every body of
/// the world), its centre, the radius its centre must keep away from this robot's centre (the
/// two radii's sum), and its velocity over its last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Neighbour {
    pub body: usize,
    pub centre: DVec2,
    pub reach: f64,
    pub velocity: DVec2,
}

impl Neighbour {
    /// The surface distance from a robot at `q` and the unit vector away from this disc.
    fn measured(&self, q: DVec2) -> (f64, DVec2) {
        let offset = q - self.centre;
        (offset.length() - self.reach, offset.normalize_or_zero())
    }
}

impl<'a> Run<'a> {
    pub(super) fn new(scene: &'a Scene, start: DVec2) -> Self {
        let t0 = scene.time;
        let now = scene.at(t0);
        let clearance: Vec<f64> = now
            .obstacles
            .iter()
            .map(|o| signed_distance(&o.shape, start))
            .collect();
        let closest = clearance.iter().copied().reduce(f64::min).map(|d| (d, t0));
        let robot = &scene.robot;
        let drive = robot.is_unicycle().then(|| {
            let toward_goal = (now.goal - start).to_angle();
            DriveTrace::starting(start, robot.drive.heading.unwrap_or(toward_goal))
        });
        let mut run = Run {
            scene,
            dt: period(scene),
            path: vec![start],
            times: vec![t0],
            signs: HashMap::new(),
            clearance,
            closest,
            map_clearance: None,
            collided_with: now.obstacle_containing(start),
            trap: None,
            drive,
            others: Vec::new(),
        };
        run.follow_map(start, t0);
        run
    }

    /// The body the robot touched (or started inside), if any.
    pub(super) fn collided_with(&self) -> Option<usize> {
        self.collided_with
    }

    /// The robot's velocity over its last step; zero before the first.
    pub(super) fn last_velocity(&self) -> DVec2 {
        match self.path.len() {
            0 | 1 => DVec2::ZERO,
            n => (self.path[n - 1] - self.path[n - 2]) / self.dt,
        }
    }

    pub(super) fn rho0(&self) -> f64 {
        self.scene.gains.rho0
    }

    pub(super) fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Notes a position's least distance to the map's blocked cells (within ρ0, as the still
    /// planner follows them): the cells never move, so the step's end is what counts.
    fn follow_map(&mut self, q: DVec2, t: f64) {
        let Some(map) = &self.scene.map else {
            return;
        };
        let mut least = None::<f64>;
        map.bodies.near(q, self.scene.gains.rho0, |_, d, _| {
            least = Some(least.map_or(d, |l| l.min(d)));
        });
        if let Some(d) = least {
            self.note_clearance(d, t);
            self.map_clearance = Some(self.map_clearance.map_or(d, |m| m.min(d)));
        }
    }

    fn note_clearance(&mut self, d: f64, t: f64) {
        if self.closest.is_none_or(|(least, _)| d < least) {
            self.closest = Some((d, t));
        }
    }

    pub(super) fn q(&self) -> DVec2 {
        *self.path.last().expect("the path holds the start")
    }

    pub(super) fn t(&self) -> f64 {
        *self.times.last().expect("the times hold the start's")
    }

    /// Fixes the turn of every body the robot has just come within ρ0 of (`auto` only).
    fn latch_signs(&mut self, now: &Scene) {
        if now.field.direction != Direction::Auto {
            return;
        }
        let (q, t) = (self.q(), self.t());
        for (i, o) in now.obstacles.iter().enumerate() {
            if signed_distance(&o.shape, q) <= o.rho0 {
                let body_velocity = self.scene.obstacles[i].motion.velocity(t);
                self.signs
                    .entry(i)
                    .or_insert_with(|| behind_sign(o.centroid(), body_velocity, q, now.goal));
            }
        }
        for n in &self.others {
            if n.measured(q).0 <= now.gains.rho0 {
                self.signs
                    .entry(n.body)
                    .or_insert_with(|| behind_sign(n.centre, n.velocity, q, now.goal));
            }
        }
        super::latch_map_signs(now, q, &mut self.signs);
    }

    fn force(&self, now: &Scene, q: DVec2) -> field::Sample {
        let sign = |i: usize, centre: DVec2| {
            self.signs
                .get(&i)
                .copied()
                .unwrap_or_else(|| field::direction_sign(now.field.direction, centre, now.goal, q))
        };
        let mut sample = field::evaluate_with_signs(now, q, sign);
        if !self.others.is_empty() {
            let measured: Vec<field::Measured> = self
                .others
                .iter()
                .map(|n| {
                    let (distance, away) = n.measured(q);
                    let (body, centre, rho0) = (n.body, n.centre, now.gains.rho0);
                    field::Measured {
                        body,
                        centre,
                        distance,
                        away,
                        rho0,
                    }
                })
                .collect();
            sample = field::with_more_bodies(now, sample, q, &measured, sign);
        }
        sample.f_t += self.velocity_term(now, q);
        sample
    }

    /// The velocity terms at `q`: every geometric body's velocity-aware repulsion
    /// ([`velocity_repulsion`]) and the goal's velocity attraction ([`velocity_attraction`]),
    /// with the robot's velocity over its last step (none before the first).
    fn velocity_term(&self, now: &Scene, q: DVec2) -> DVec2 {
        let g = &now.gains;
        let n = self.path.len();
        if (g.k_v == 0.0 && g.k_av == 0.0) || n < 2 {
            return DVec2::ZERO;
        }
        let robot = (self.path[n - 1] - self.path[n - 2]) / self.dt;
        let t = self.t();
        let repulsion: DVec2 = now
            .obstacles
            .iter()
            .zip(&self.scene.obstacles)
            .map(|(o, moving)| {
                let (distance, away) = distance_and_normal(&o.shape, q);
                let distance = distance.max(g.rho_min);
                let relative = robot - moving.motion.velocity(t);
                velocity_repulsion(g.k_v, (distance, away), o.rho0, relative)
            })
            .sum::<DVec2>()
            + self
                .others
                .iter()
                .map(|n| {
                    let (distance, away) = n.measured(q);
                    let distance = distance.max(g.rho_min);
                    velocity_repulsion(g.k_v, (distance, away), g.rho0, robot - n.velocity)
                })
                .sum::<DVec2>();
        let goal_velocity = self.scene.goal_motion.velocity(t);
        repulsion + velocity_attraction(g.k_av, goal_velocity, robot)
    }

    /// Takes the step to `next` over [t, t + dt], following every body over the sweep: a body
    /// the robot touched on the way (the first in scene order), if any.
    fn advance(&mut self, next: DVec2) -> Option<usize> {
        let (q, t) = (self.q(), self.t());
        let t1 = t + self.dt;
        let mut hit = None;
        for (i, o) in self.scene.obstacles.iter().enumerate() {
            let margin = self.scene.body_margin(o);
            let pieces = o.motion.pieces(t, t1);
            for w in pieces.windows(2) {
                let at = |s: f64| q.lerp(next, (s - t) / (t1 - t));
                let moved = (o.displacement(w[0]), o.displacement(w[1]));
                let (d, s) = least_distance(self.scene, i, (at(w[0]), at(w[1])), moved);
                if d < self.clearance[i] {
                    self.clearance[i] = d;
                }
                self.note_clearance(d, w[0] + s * (w[1] - w[0]));
                if d < margin && hit.is_none() {
                    hit = Some(i);
                }
            }
        }
        self.path.push(next);
        self.times.push(t1);
        self.follow_map(next, t1);
        // Map cells stay still: the step's end is checked against them as in a still scene.
        hit.or_else(|| {
            let map = self.scene.map.as_ref()?;
            Some(self.scene.obstacles.len() + map.bodies.component_at(next)?)
        })
    }

    /// Where the robot is at the end of this period: a step along `force` for the point robot;
    /// for a unicycle, the arc its next commands drive ([`drive::command`]).
    fn next_position(&mut self, now: &Scene, force: DVec2) -> DVec2 {
        let q = self.q();
        let Some(trace) = &mut self.drive else {
            return q + self.scene.planner.step * force.normalize();
        };
        let limits = &self.scene.robot.drive;
        let command = drive::command(limits, trace.last(), force, q.distance(now.goal));
        let (next, heading) = drive::integrate(q, command.heading, (command.v, command.w), self.dt);
        trace.push(command, heading, self.dt);
        if command.v > 0.0 {
            trace.driven.push(next);
        }
        next
    }

    /// The centre of the last window of positions when their net displacement is too small
    /// ([`stall_rule`]; a unicycle's positions are those it drove to).
    fn stalled(&self) -> Option<DVec2> {
        let (window, step) = stall_rule(self.scene);
        let positions = self
            .drive
            .as_ref()
            .map_or(&self.path, |trace| &trace.driven);
        super::stall_centre(positions, 0, window, step)
    }

    fn trap_at(&mut self, now: &Scene, position: DVec2) {
        let trap = super::trap_of(
            |p| self.force(now, p).f_t,
            position,
            self.scene.planner.step,
        );
        self.trap = Some(trap);
    }

    /// One iteration: what ended the run, or `None` while it goes on.
    pub(super) fn step(&mut self) -> Option<Outcome> {
        let now = self.scene.at(self.t());
        let q = self.q();
        if q.distance(now.goal) <= self.scene.planner.goal_tolerance {
            return Some(Outcome::Reached);
        }
        self.latch_signs(&now);
        let sample = self.force(&now, q);
        if sample.f_t.length() <= VANISHED_FORCE * sample.f_a.length() {
            self.trap_at(&now, q);
            return Some(Outcome::Trapped);
        }
        let next = self.next_position(&now, sample.f_t);
        if let Some(i) = self.advance(next) {
            self.collided_with = Some(i);
            return Some(Outcome::Collided);
        }
        if let Some(centre) = self.stalled() {
            self.trap_at(&self.scene.at(self.t()), centre);
            return Some(Outcome::Trapped);
        }
        None
    }

    /// Whether the run may take another iteration.
    pub(super) fn has_iterations_left(&self) -> bool {
        self.path.len() - 1 < self.scene.planner.max_iterations
    }

    /// How a run that used every iteration ended: at its goal or not.
    pub(super) fn out_of_iterations(&self) -> Outcome {
        let goal = self.scene.goal_at(self.t());
        if self.q().distance(goal) <= self.scene.planner.goal_tolerance {
            Outcome::Reached
        } else {
            Outcome::IterationLimit
        }
    }

    /// The step loop: what ended the run.
    fn run(&mut self) -> Outcome {
        if self.collided_with.is_some() {
            return Outcome::Collided;
        }
        while self.has_iterations_left() {
            if let Some(outcome) = self.step() {
                return outcome;
            }
        }
        self.out_of_iterations()
    }

    pub(super) fn finish(self, outcome: Outcome) -> PlanResult {
        let end = self.q();
        let t = self.t();
        // A unicycle turning in place has steps of length 0, which turn nowhere.
        let steps: Vec<DVec2> = self
            .path
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|s| *s != DVec2::ZERO)
            .collect();
        let turning = steps.windows(2).map(|w| w[0].angle_to(w[1]).abs()).sum();
        PlanResult {
            outcome,
            mode: self.scene.field.mode,
            direction: self.scene.field.direction,
            escape: Escape::None,
            escapes: 0,
            iterations: self.path.len() - 1,
            path_length: self.path.windows(2).map(|w| w[0].distance(w[1])).sum(),
            distance_to_goal: end.distance(self.scene.goal_at(t)),
            min_clearance: self.clearance,
            map_clearance: self.map_clearance,
            turning,
            trap: self.trap,
            collided_with: self.collided_with,
            timing: Some(Timing {
                start_time: self.times[0],
                step_time: self.dt,
                arrival_time: (outcome == Outcome::Reached).then_some(t),
                clearance: self.closest.map(|(d, _)| d),
                min_clearance_time: self.closest.map(|(_, t)| t),
                times: self.times,
                drive: self.drive,
            }),
            path: self.path,
        }
    }
}

/// How long one iteration of a run in time lasts: a unicycle's control period, else
/// `planner.step / planner.speed`.
pub fn period(scene: &Scene) -> f64 {
    if scene.robot.is_unicycle() {
        scene.robot.drive.dt
    } else {
        scene.planner.step / scene.planner.speed
    }
}

/// The stall window of a run in time, in positions, and the step its net displacement is
/// measured in: the planner's for the point robot. A unicycle's window counts the periods it
/// drove, not those it turned in place (a robot that only turns runs to the iteration limit),
/// and is longer by the periods a start from rest takes; its step is its full speed's period.
pub fn stall_rule(scene: &Scene) -> (usize, f64) {
    let cfg = &scene.planner;
    if !scene.robot.is_unicycle() {
        return (cfg.stall_window, cfg.step);
    }
    let d = &scene.robot.drive;
    let starting = (d.v_max / (d.a_max * d.dt)).ceil() as usize;
    (cfg.stall_window + starting, d.v_max * d.dt)
}

/// Plans from `start` in a scene where something moves.
pub(super) fn plan_moving(scene: &Scene, start: DVec2) -> PlanResult {
    let mut run = Run::new(scene, start);
    let outcome = run.run();
    run.finish(outcome)
}
