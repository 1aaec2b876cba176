//! One run of the robot: the step loop, and the state it carries from step to step (the path,
//! its metrics, the latched vortex signs) with the checks that end it.

use std::collections::HashMap;

use glam::DVec2;

use super::{Outcome, PlanResult, Trap, STALL_DISPLACEMENT_IN_STEPS, VANISHED_FORCE};
use crate::field;
use crate::geometry::signed_distance;
use crate::obstacle_index::{closest_approaches, ObstacleIndex};
use crate::scene::{Direction, Scene};

/// Runs the robot from `start` to its outcome; `clearance` says whether to follow the map
/// clearance on the way (the per-obstacle clearances come from the path in `finish`).
pub(super) fn trace<'a>(index: &'a ObstacleIndex<'a>, start: DVec2, clearance: bool) -> Tracer<'a> {
    let scene = index.scene();
    let cfg = &scene.planner;
    let mut tracer = Tracer::new(index, start, clearance);
    let mut q = start;
    let mut outcome = None;
    if let Some(i) = index.obstacle_containing(start) {
        tracer.collided_with = Some(i);
        tracer.outcome = Some(Outcome::Collided);
        return tracer;
    }
    if index
        .harmonic()
        .is_some_and(|solved| !solved.reaches(start))
    {
        tracer.outcome = Some(Outcome::Unreachable);
        return tracer;
    }
    for _ in 0..cfg.max_iterations {
        if q.distance(scene.goal) <= cfg.goal_tolerance {
            outcome = Some(Outcome::Reached);
            break;
        }
        tracer.latch_signs(q);
        let sample = tracer.sample(q);
        if sample.f_t.length() <= VANISHED_FORCE * sample.f_a.length() {
            tracer.trap_at(q);
            outcome = Some(Outcome::Trapped);
            break;
        }
        q += cfg.step * sample.f_t.normalize();
        tracer.advance(q);
        if let Some(i) = index.obstacle_containing(q) {
            tracer.collided_with = Some(i);
            outcome = Some(Outcome::Collided);
            break;
        }
        if let Some(centre) = tracer.stalled() {
            tracer.trap_at(centre);
            outcome = Some(Outcome::Trapped);
            break;
        }
    }
    tracer.outcome = Some(
        outcome.unwrap_or(if q.distance(scene.goal) <= cfg.goal_tolerance {
            Outcome::Reached
        } else {
            Outcome::IterationLimit
        }),
    );
    tracer
}

/// The state of one run: the path so far, its metrics, and the latched vortex signs.
pub(super) struct Tracer<'a> {
    index: &'a ObstacleIndex<'a>,
    scene: &'a Scene,
    pub(super) path: Vec<DVec2>,
    path_length: f64,
    turning: f64,
    /// Whether to follow the map clearance (a basin map does not need it).
    clearance: bool,
    /// Per body, the vortex sign fixed when the robot first came within its ρ0 (`auto` only:
    /// a fixed direction's sign needs no latch). Only bodies met are held, so a run's memory
    /// follows where it went, not the obstacle count.
    signs: HashMap<usize, f64>,
    /// The least distance to a blocked map cell seen so far, within ρ0.
    map_clearance: Option<f64>,
    trap: Option<Trap>,
    collided_with: Option<usize>,
    pub(super) outcome: Option<Outcome>,
}

impl<'a> Tracer<'a> {
    fn new(index: &'a ObstacleIndex<'a>, start: DVec2, clearance: bool) -> Self {
        let mut tracer = Tracer {
            index,
            scene: index.scene(),
            path: vec![start],
            path_length: 0.0,
            turning: 0.0,
            clearance,
            signs: HashMap::new(),
            map_clearance: None,
            trap: None,
            collided_with: None,
            outcome: None,
        };
        tracer.update_clearance(start);
        tracer
    }

    /// `auto` decides each obstacle's turn once, on entering its influence, so the robot cannot
    /// flip between sides as it moves across the obstacle–goal line.
    /// Fixes the vortex sign of every body the robot has just come within ρ0 of.
    fn latch_signs(&mut self, q: DVec2) {
        let scene = self.scene;
        if scene.field.direction != Direction::Auto {
            return;
        }
        let signs = &mut self.signs;
        let mut latch = |body: usize, centre: DVec2| {
            signs
                .entry(body)
                .or_insert_with(|| field::side_sign(centre, scene.goal, q));
        };
        for i in self.index.near(q) {
            let o = &scene.obstacles[i];
            if signed_distance(&o.shape, q) <= o.rho0 {
                latch(i, o.centroid());
            }
        }
        if let Some(map) = &scene.map {
            let first = scene.obstacles.len();
            map.bodies.near(q, scene.gains.rho0, |c, _, _| {
                latch(first + c, map.bodies.components[c].centroid);
            });
        }
    }

    fn sample(&self, q: DVec2) -> field::Sample {
        let scene = self.scene;
        self.index.evaluate_with_signs(q, |i, centre| {
            self.signs.get(&i).copied().unwrap_or_else(|| {
                field::direction_sign(scene.field.direction, centre, scene.goal, q)
            })
        })
    }

    fn advance(&mut self, q: DVec2) {
        let n = self.path.len();
        let previous = self.path[n - 1];
        self.path_length += q.distance(previous);
        if n >= 2 {
            let before = previous - self.path[n - 2];
            let now = q - previous;
            self.turning += before.angle_to(now).abs();
        }
        self.path.push(q);
        self.update_clearance(q);
    }

    fn update_clearance(&mut self, q: DVec2) {
        if !self.clearance {
            return;
        }
        if let Some(map) = &self.scene.map {
            let seen = &mut self.map_clearance;
            map.bodies.near(q, self.scene.gains.rho0, |_, d, _| {
                *seen = Some(seen.map_or(d, |s: f64| s.min(d)));
            });
        }
    }

    /// The centre of the last window of positions when their net displacement is too small.
    fn stalled(&self) -> Option<DVec2> {
        let window = self.scene.planner.stall_window;
        let n = self.path.len();
        if n <= window {
            return None;
        }
        let recent = &self.path[n - 1 - window..];
        let displacement = recent[window].distance(recent[0]);
        (displacement < STALL_DISPLACEMENT_IN_STEPS * self.scene.planner.step)
            .then(|| recent.iter().copied().sum::<DVec2>() / recent.len() as f64)
    }

    /// Records where the robot stopped and what kind of stationary point holds it there.
    fn trap_at(&mut self, position: DVec2) {
        let h = 1e-4 * self.scene.planner.step;
        let j = field::jacobian(|p| self.sample(p).f_t, position, h);
        let stationary = field::classify(j);
        self.trap = Some(Trap {
            position,
            kind: stationary.kind,
            spirals: stationary.spirals,
        });
    }

    pub(super) fn finish(self) -> PlanResult {
        let end = *self.path.last().expect("the path holds the start");
        PlanResult {
            outcome: self.outcome.expect("a finished trace has an outcome"),
            mode: self.scene.field.mode,
            direction: self.scene.field.direction,
            iterations: self.path.len() - 1,
            path_length: self.path_length,
            distance_to_goal: end.distance(self.scene.goal),
            min_clearance: closest_approaches(&self.scene.obstacles, &self.path),
            map_clearance: self.map_clearance,
            turning: self.turning,
            trap: self.trap,
            collided_with: self.collided_with,
            path: self.path,
        }
    }
}
