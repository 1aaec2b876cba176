//! Path tracing: q_{k+1} = q_k + step · F_t / |F_t|, from the start until something decides.
//!
//! The planner evaluates the analytic f64 field at continuous positions (never a grid), and
//! reports how the run ended instead of silently stopping:
//! - `reached`: within the goal tolerance;
//! - `trapped`: F_t vanished, or the robot made no net progress over the stall window. A
//!   fixed-step robot at a saddle does not stand still: it hops back and forth across it, so
//!   "no progress over a short window" is what catches it before round-off slides it off;
//! - `collided`: a step ended inside an obstacle's body;
//! - `iteration_limit`: none of these within max_iterations (endless orbits end here).

use glam::DVec2;
use serde::Serialize;

use crate::field::{self, StationaryKind};
use crate::geometry::signed_distance;
use crate::scene::{Direction, FieldMode, Scene};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Reached,
    Trapped,
    Collided,
    IterationLimit,
}

impl Outcome {
    pub const ALL: [Outcome; 4] = [
        Outcome::Reached,
        Outcome::Trapped,
        Outcome::Collided,
        Outcome::IterationLimit,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Trapped => "trapped",
            Outcome::Collided => "collided",
            Outcome::IterationLimit => "iteration_limit",
        }
    }
}

/// Where and how the robot got stuck.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trap {
    pub position: DVec2,
    pub kind: StationaryKind,
    /// The flow turns around the point (complex Jacobian eigenvalues).
    pub spirals: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanResult {
    pub outcome: Outcome,
    pub mode: FieldMode,
    pub direction: Direction,
    /// Steps taken.
    pub iterations: usize,
    pub path_length: f64,
    pub distance_to_goal: f64,
    /// Smallest distance from the path to each obstacle's boundary (a point's centre), in scene
    /// order; infinite entries never occur since the start itself is a path point.
    pub min_clearance: Vec<f64>,
    /// Σ |Δθ| over successive steps, in radians.
    pub turning: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trap: Option<Trap>,
    /// Index of the obstacle hit, when the outcome is `collided`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collided_with: Option<usize>,
    pub path: Vec<DVec2>,
}

/// A stall: net displacement over the window below this many steps (mirrored in basins.wgsl).
pub const STALL_DISPLACEMENT_IN_STEPS: f64 = 2.0;
/// |F_t| this small relative to |F_a| counts as a vanished force (mirrored in basins.wgsl).
pub const VANISHED_FORCE: f64 = 1e-9;

/// Traces the path for the scene's mode and direction.
pub fn plan(scene: &Scene) -> PlanResult {
    plan_from(scene, scene.start)
}

/// Traces the path from `start` instead of the scene's start (the basin map starts a robot in
/// every cell). A start inside a body is a collision before the first step.
pub fn plan_from(scene: &Scene, start: DVec2) -> PlanResult {
    let cfg = &scene.planner;
    let mut tracer = Tracer::new(scene, start);
    let mut q = start;
    let mut outcome = None;
    if let Some(i) = scene.obstacle_containing(start) {
        tracer.collided_with = Some(i);
        return tracer.finish(Outcome::Collided);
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
        if let Some(i) = scene.obstacle_containing(q) {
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
    let outcome = outcome.unwrap_or(if q.distance(scene.goal) <= cfg.goal_tolerance {
        Outcome::Reached
    } else {
        Outcome::IterationLimit
    });
    tracer.finish(outcome)
}

/// The state of one run: the path so far, its metrics, and the latched vortex signs.
struct Tracer<'a> {
    scene: &'a Scene,
    path: Vec<DVec2>,
    path_length: f64,
    turning: f64,
    min_clearance: Vec<f64>,
    /// Per obstacle, the vortex sign fixed when the robot first came within its ρ0.
    signs: Vec<Option<f64>>,
    trap: Option<Trap>,
    collided_with: Option<usize>,
}

impl<'a> Tracer<'a> {
    fn new(scene: &'a Scene, start: DVec2) -> Self {
        let mut tracer = Tracer {
            scene,
            path: vec![start],
            path_length: 0.0,
            turning: 0.0,
            min_clearance: vec![f64::INFINITY; scene.obstacles.len()],
            signs: vec![None; scene.obstacles.len()],
            trap: None,
            collided_with: None,
        };
        tracer.update_clearance(start);
        tracer
    }

    /// `auto` decides each obstacle's turn once, on entering its influence, so the robot cannot
    /// flip between sides as it moves across the obstacle–goal line.
    fn latch_signs(&mut self, q: DVec2) {
        let scene = self.scene;
        for (sign, o) in self.signs.iter_mut().zip(&scene.obstacles) {
            if sign.is_none() && signed_distance(&o.shape, q) <= o.rho0 {
                *sign = Some(field::direction_sign(
                    scene.field.direction,
                    o,
                    scene.goal,
                    q,
                ));
            }
        }
    }

    fn sample(&self, q: DVec2) -> field::Sample {
        let scene = self.scene;
        field::evaluate_with_signs(scene, q, |i, o| {
            self.signs[i]
                .unwrap_or_else(|| field::direction_sign(scene.field.direction, o, scene.goal, q))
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
        for (c, o) in self.min_clearance.iter_mut().zip(&self.scene.obstacles) {
            *c = c.min(signed_distance(&o.shape, q));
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

    fn finish(self, outcome: Outcome) -> PlanResult {
        let end = *self.path.last().expect("the path holds the start");
        PlanResult {
            outcome,
            mode: self.scene.field.mode,
            direction: self.scene.field.direction,
            iterations: self.path.len() - 1,
            path_length: self.path_length,
            distance_to_goal: end.distance(self.scene.goal),
            min_clearance: self.min_clearance,
            turning: self.turning,
            trap: self.trap,
            collided_with: self.collided_with,
            path: self.path,
        }
    }
}
