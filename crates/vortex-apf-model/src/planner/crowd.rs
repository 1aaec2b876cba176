//! Several robots planned together: each robot runs the planner in time ([`super::moving`])
//! in its own view of the scene (its goal, radius, speed and mode), with every other robot as a
//! moving disc. Steps are synchronous: at iteration k every robot reads the others where they
//! stand at k and how they moved into it, then all step; so a run depends neither on the order
//! of the robots nor on the thread count. After the step, every pair is checked over the
//! swept step (both move linearly over it), which also gives the least separation of the run.
//!
//! A robot that stops (at its goal, trapped, in a deadlock, after a collision) stays where it
//! stopped, a still disc to the others, except one that arrives with `on_arrival = "leave"`,
//! which is taken out.

use glam::DVec2;
use serde::Serialize;

use super::moving::{period, Neighbour, Run};
use super::{Outcome, PlanResult};
use crate::scene::{Crowd, OnArrival, Scene};

/// How one robot of a crowd ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotOutcome {
    Reached,
    /// Touched a body or another robot ([`RobotPlan::hit`] says which).
    Collided,
    /// Stalled, or its force vanished, with no other robot within its influence distance.
    Trapped,
    /// Stalled, or its force vanished, while another robot was within its influence distance
    /// ρ0 (surface to surface): stopped by the others rather than by the world.
    Deadlock,
    IterationLimit,
}

impl RobotOutcome {
    pub const ALL: [RobotOutcome; 5] = [
        RobotOutcome::Reached,
        RobotOutcome::Collided,
        RobotOutcome::Trapped,
        RobotOutcome::Deadlock,
        RobotOutcome::IterationLimit,
    ];

    pub fn name(self) -> &'static str {
        match self {
            RobotOutcome::Reached => "reached",
            RobotOutcome::Collided => "collided",
            RobotOutcome::Trapped => "trapped",
            RobotOutcome::Deadlock => "deadlock",
            RobotOutcome::IterationLimit => "iteration_limit",
        }
    }
}

/// What a robot of a crowd collided with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Hit {
    /// Another robot, by its number.
    Robot(usize),
    /// A body of the world, numbered as in [`PlanResult::collided_with`].
    Body(usize),
}

/// One robot's run in a crowd: the plan as the single-robot planner reports it (path, times,
/// clearances to the world's bodies), and the crowd's outcome.
#[derive(Debug, Clone)]
pub struct RobotPlan {
    pub plan: PlanResult,
    pub outcome: RobotOutcome,
    pub hit: Option<Hit>,
}

/// A crowd's run: every robot's plan and the figures of the whole run.
#[derive(Debug, Clone)]
pub struct CrowdPlan {
    pub robots: Vec<RobotPlan>,
    /// The duration of one iteration, shared by every robot.
    pub step_time: f64,
    /// Iterations the run took (until the last robot stopped).
    pub iterations: usize,
    /// The least surface distance between any two robots over the run, and when (swept: the
    /// least at any instant); `None` with one robot.
    pub least_separation: Option<(f64, f64)>,
}

impl CrowdPlan {
    pub fn count(&self, outcome: RobotOutcome) -> usize {
        self.robots.iter().filter(|r| r.outcome == outcome).count()
    }

    /// The share of robots that reached their goals.
    pub fn success(&self) -> f64 {
        self.count(RobotOutcome::Reached) as f64 / self.robots.len() as f64
    }

    /// When the last robot arrived, if every robot did.
    pub fn makespan(&self) -> Option<f64> {
        self.robots
            .iter()
            .map(|r| r.plan.timing.as_ref().and_then(|t| t.arrival_time))
            .try_fold(f64::NEG_INFINITY, |m, t| Some(m.max(t?)))
    }

    /// The sum of the arrival times of the robots that arrived.
    pub fn arrival_sum(&self) -> f64 {
        self.robots
            .iter()
            .filter_map(|r| r.plan.timing.as_ref().and_then(|t| t.arrival_time))
            .fold(0.0, |sum, t| sum + t)
    }

    /// Where every robot is at iteration k (where it stopped, after it stopped), robot by robot.
    pub fn positions_at(&self, k: usize) -> Vec<DVec2> {
        self.robots
            .iter()
            .map(|r| r.plan.path[k.min(r.plan.path.len() - 1)])
            .collect()
    }
}

/// Each robot's own view of a crowd scene: the world with its bodies grown by this robot's
/// radius, its start, goal, speed and mode, and no crowd.
pub fn robot_scenes(scene: &Scene) -> Vec<Scene> {
    let crowd = scene.crowd.as_ref().expect("a scene with robots");
    let dt = period(scene);
    crowd
        .robots
        .iter()
        .map(|r| {
            let mut own = Scene {
                start: r.start,
                goal: r.goal,
                crowd: None,
                ..scene.clone()
            };
            own.field.mode = r.mode;
            own.field.direction = r.direction;
            own.planner.speed = r.speed;
            own.planner.step = r.speed * dt;
            own.robot.drive.v_max = r.speed;
            if r.radius != scene.robot.radius {
                for o in &mut own.obstacles {
                    o.shape = o.shape.as_written(scene.robot.radius).grown(r.radius);
                }
                own.robot.radius = r.radius;
            }
            own
        })
        .collect()
}

/// The field robot `n` sees at the scene's start: its own view of the scene ([`robot_scenes`])
/// with every other robot a still disc where it starts (a body grown by robot `n`'s radius, as
/// every body of that view is).
pub fn seen_by(scene: &Scene, n: usize) -> Scene {
    let crowd = scene.crowd.as_ref().expect("a scene with robots");
    let mut own = robot_scenes(scene).swap_remove(n);
    let me = crowd.robots[n].radius;
    for (_, other) in crowd.robots.iter().enumerate().filter(|&(j, _)| j != n) {
        own.obstacles.push(crate::scene::Obstacle {
            shape: crate::scene::Shape::Circle {
                center: other.start,
                radius: other.radius + me,
            },
            rho0: scene.gains.rho0,
            rho0_overridden: false,
            motion: Default::default(),
        });
    }
    own
}

/// Plans every robot of a scene with `[[robots]]` together.
pub fn plan_crowd(scene: &Scene) -> CrowdPlan {
    let crowd = scene
        .crowd
        .as_ref()
        .expect("plan_crowd needs a scene with robots");
    let scenes = robot_scenes(scene);
    let runs: Vec<Run> = scenes
        .iter()
        .zip(&crowd.robots)
        .map(|(s, r)| Run::new(s, r.start))
        .collect();
    let mut state = Stepping::new(scene, crowd, runs);
    state.run();
    state.finish()
}

/// Where a robot of the crowd stands in the run.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Status {
    Moving,
    /// Stopped for good; still a disc to the others unless it `left`.
    Stopped {
        outcome: RobotOutcome,
        left: bool,
    },
}

/// The crowd's run in progress.
struct Stepping<'a> {
    crowd: &'a Crowd,
    /// The world's body count: robot j is body `bodies + j` for the latched turns.
    bodies: usize,
    dt: f64,
    runs: Vec<Run<'a>>,
    status: Vec<Status>,
    hits: Vec<Option<Hit>>,
    iterations: usize,
    least_separation: Option<(f64, f64)>,
}

impl<'a> Stepping<'a> {
    fn new(scene: &Scene, crowd: &'a Crowd, runs: Vec<Run<'a>>) -> Self {
        let n = runs.len();
        let mut state = Stepping {
            crowd,
            bodies: scene.body_count(),
            dt: period(scene),
            runs,
            status: vec![Status::Moving; n],
            hits: vec![None; n],
            iterations: 0,
            least_separation: None,
        };
        for i in 0..n {
            if let Some(body) = state.runs[i].collided_with() {
                state.stop(i, RobotOutcome::Collided);
                state.hits[i] = Some(Hit::Body(body));
            }
        }
        state.note_separations(&state.positions(), &state.positions());
        state
    }

    fn positions(&self) -> Vec<DVec2> {
        self.runs.iter().map(Run::q).collect()
    }

    fn present(&self, j: usize) -> bool {
        !matches!(self.status[j], Status::Stopped { left: true, .. })
    }

    fn stop(&mut self, i: usize, outcome: RobotOutcome) {
        let left =
            outcome == RobotOutcome::Reached && self.crowd.robots[i].on_arrival == OnArrival::Leave;
        self.status[i] = Status::Stopped { outcome, left };
    }

    /// The others as robot `i` sees them at this iteration: each present robot's disc, moving
    /// as it moved into where it stands (still once stopped).
    /// They are listed by where they stand, not by number, so the forces sum in the same order
    /// whatever the robots' numbers.
    fn neighbours(&self, i: usize) -> Vec<Neighbour> {
        let me = &self.crowd.robots[i];
        let mut others: Vec<Neighbour> = (0..self.runs.len())
            .filter(|&j| j != i && self.present(j))
            .map(|j| Neighbour {
                body: self.bodies + j,
                centre: self.runs[j].q(),
                reach: me.radius + self.crowd.robots[j].radius,
                velocity: match self.status[j] {
                    Status::Moving => self.runs[j].last_velocity(),
                    Status::Stopped { .. } => DVec2::ZERO,
                },
            })
            .collect();
        others.sort_by(|a, b| {
            (a.centre.x.total_cmp(&b.centre.x)).then(a.centre.y.total_cmp(&b.centre.y))
        });
        others
    }

    /// Iterations until every robot has stopped or the iterations run out.
    fn run(&mut self) {
        while self.status.contains(&Status::Moving) {
            let moving: Vec<usize> = (0..self.runs.len())
                .filter(|&i| self.status[i] == Status::Moving)
                .collect();
            if !self.runs[moving[0]].has_iterations_left() {
                for i in moving {
                    let outcome = match self.runs[i].out_of_iterations() {
                        Outcome::Reached => RobotOutcome::Reached,
                        _ => RobotOutcome::IterationLimit,
                    };
                    self.stop(i, outcome);
                }
                return;
            }
            self.iterate(&moving);
        }
    }

    /// One synchronous iteration of the robots still moving.
    fn iterate(&mut self, moving: &[usize]) {
        let before = self.positions();
        let views: Vec<Vec<Neighbour>> = moving.iter().map(|&i| self.neighbours(i)).collect();
        let mut ended = Vec::new();
        for (&i, others) in moving.iter().zip(views) {
            let run = &mut self.runs[i];
            run.others = others;
            if let Some(outcome) = run.step() {
                ended.push((i, outcome));
            }
        }
        self.iterations += 1;
        let after = self.positions();
        // Touching another robot comes first: it is what ended a robot's run if it did.
        self.note_separations(&before, &after);
        for (i, outcome) in ended {
            if self.status[i] == Status::Moving {
                let outcome = self.crowd_outcome(i, outcome, &before);
                self.stop(i, outcome);
            }
        }
    }

    /// The crowd's name for how robot `i`'s run ended: a stall with another robot within ρ0
    /// (at the iteration's start) is a deadlock.
    fn crowd_outcome(&mut self, i: usize, outcome: Outcome, before: &[DVec2]) -> RobotOutcome {
        match outcome {
            Outcome::Reached => RobotOutcome::Reached,
            Outcome::Collided => {
                self.hits[i] = self.runs[i].collided_with().map(Hit::Body);
                RobotOutcome::Collided
            }
            Outcome::Trapped => {
                let rho0 = self.runs[i].rho0();
                let crowded = (0..self.runs.len()).any(|j| {
                    j != i && self.present(j) && self.crowd.gap(i, j, before[i], before[j]) < rho0
                });
                if crowded {
                    RobotOutcome::Deadlock
                } else {
                    RobotOutcome::Trapped
                }
            }
            Outcome::IterationLimit | Outcome::Unreachable => RobotOutcome::IterationLimit,
        }
    }

    /// Follows every pair of present robots over the step from `before` to `after`: the least
    /// separation of the run, and a collision for each robot of a pair that touched (a moving
    /// robot stops; one already stopped keeps its outcome).
    fn note_separations(&mut self, before: &[DVec2], after: &[DVec2]) {
        let n = self.runs.len();
        let t0 = self.iterations.saturating_sub(1) as f64 * self.dt;
        for j in 1..n {
            for i in 0..j {
                if !(self.present(i) && self.present(j)) {
                    continue;
                }
                let (gap, s) = self.crowd.swept_gap(i, j, before, after);
                let t = self.runs[i].start_time() + t0 + s * self.dt;
                if self.least_separation.is_none_or(|(least, _)| gap < least) {
                    self.least_separation = Some((gap, t));
                }
                if gap < 0.0 {
                    self.collide(i, j);
                    self.collide(j, i);
                }
            }
        }
    }

    /// Robot `i` touched robot `with`: a moving robot stops there; one already stopped keeps
    /// its outcome.
    fn collide(&mut self, i: usize, with: usize) {
        if self.status[i] == Status::Moving {
            self.stop(i, RobotOutcome::Collided);
            self.hits[i] = Some(Hit::Robot(with));
        }
    }

    fn finish(self) -> CrowdPlan {
        let Stepping {
            runs,
            status,
            hits,
            dt,
            iterations,
            least_separation,
            ..
        } = self;
        let robots = runs
            .into_iter()
            .zip(status)
            .zip(hits)
            .map(|((run, status), hit)| {
                let Status::Stopped { outcome, .. } = status else {
                    unreachable!("the run ends when every robot has stopped");
                };
                let plan = run.finish(outcome.planner_outcome());
                RobotPlan { plan, outcome, hit }
            })
            .collect();
        CrowdPlan {
            robots,
            step_time: dt,
            iterations,
            least_separation,
        }
    }
}

impl RobotOutcome {
    /// The single-robot planner's outcome closest to this one (a deadlock is a trap).
    pub fn planner_outcome(self) -> Outcome {
        match self {
            RobotOutcome::Reached => Outcome::Reached,
            RobotOutcome::Collided => Outcome::Collided,
            RobotOutcome::Trapped | RobotOutcome::Deadlock => Outcome::Trapped,
            RobotOutcome::IterationLimit => Outcome::IterationLimit,
        }
    }
}
