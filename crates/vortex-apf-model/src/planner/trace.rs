//! One run of the robot: the step loop, and the state it carries from step to step (the path,
//! its metrics, the latched vortex signs, the escape's walks) with the checks that end it.
//!
//! Where a step ends, the bodies near the robot are measured once ([`Probe`]): the body test
//! there, and the next step's latch and force, read the same distances.

use glam::DVec2;

use super::probe::Probe;
use super::signs::Signs;
use super::{Guide, Outcome, PlanResult, Prepared, Trap, VANISHED_FORCE};
use crate::field;
use crate::obstacle_index::{closest_approaches, ObstacleIndex};
use crate::rng::Rng;
use crate::roots::{sqrt_le, sqrt_le_scaled};
use crate::scene::{Direction, Escape, Scene};

/// Runs the robot from `start` to its outcome; `full` says whether to keep what only a whole
/// plan reports (path length, turning, the map clearance); the per-obstacle clearances come
/// from the path in `finish`. A basin map keeps only the outcome, the steps and the end.
pub(super) fn trace<'a>(prepared: &'a Prepared<'a>, start: DVec2, full: bool) -> Tracer<'a> {
    let mut tracer = Tracer::begin(prepared, start, full);
    while tracer.step() {}
    tracer
}

/// The run from `start` of a scene that escapes by random walks, taken up at `at` after
/// `steps` steps, where the same scene without an escape was trapped: until its first trap a
/// walking robot's run is that run step for step (nothing is drawn, no sign latched in the
/// conventional field), so it goes on from there with its first walk.
pub(super) fn walk_on<'a>(
    prepared: &'a Prepared<'a>,
    start: DVec2,
    steps: usize,
    at: DVec2,
) -> Tracer<'a> {
    let mut tracer = Tracer::new(prepared, start, false);
    // Past the first walk only the path's length and its last position are read.
    tracer.path.resize(steps + 1, at);
    if !tracer.walks_left() {
        // No walk to take: the run ends trapped where the plain one did.
        tracer.outcome = Some(Outcome::Trapped);
        return tracer;
    }
    let q = tracer.random_walk(at);
    tracer.here.measure(tracer.index, q);
    while tracer.step() {}
    tracer
}

/// Whether `f_t` vanished against an attraction of squared size `pull_squared`: |F_t| at most
/// [`VANISHED_FORCE`] times |F_a|, exactly as the lengths compare.
fn vanished(f_t: DVec2, pull_squared: f64) -> bool {
    sqrt_le_scaled(f_t.length_squared(), VANISHED_FORCE, pull_squared)
}

/// The state of one run: the path so far, its metrics, and the latched vortex signs.
pub(super) struct Tracer<'a> {
    index: &'a ObstacleIndex<'a>,
    guide: Option<&'a Guide>,
    scene: &'a Scene,
    pub(super) path: Vec<DVec2>,
    path_length: f64,
    turning: f64,
    /// Whether to keep path length, turning and the map clearance (a basin map needs none).
    full: bool,
    /// Per body, the vortex sign fixed when the robot first came within its ρ0 (`auto` only:
    /// a fixed direction's sign needs no latch). Only bodies met are held, so a run's memory
    /// follows where it went, not the obstacle count.
    signs: Signs,
    /// The bodies near the robot's position, measured there.
    here: Probe,
    /// The least distance to a blocked map cell seen so far, within ρ0.
    map_clearance: Option<f64>,
    trap: Option<Trap>,
    collided_with: Option<usize>,
    pub(super) outcome: Option<Outcome>,
    /// The random walks' draws, seeded by `planner.seed` and the start, so a plan is the same
    /// on every run and whatever thread runs it.
    rng: Rng,
    /// Random walks taken.
    walks: usize,
    /// The path index the stall window may reach back to: the end of the last walk.
    stall_from: usize,
    /// Parts each step is taken in ([`super::sub_steps`]).
    sub_steps: usize,
}

/// Most runs this long fit without growing the path; longer ones grow it from there.
const PATH_ROOM: usize = 4096;

/// A path holding `start`, with room for a run of `max_iterations` steps (up to [`PATH_ROOM`]):
/// a basin map starts one run per cell on every core at once, and growing each path by doubling
/// had the cores queue for the allocator's lock.
fn path_from(start: DVec2, max_iterations: usize) -> Vec<DVec2> {
    let mut path = Vec::with_capacity(max_iterations.saturating_add(1).min(PATH_ROOM));
    path.push(start);
    path
}

/// The start's coordinates as one number, to tell robots' random streams apart.
fn start_key(start: DVec2) -> u64 {
    start.x.to_bits() ^ start.y.to_bits().rotate_left(32)
}

impl<'a> Tracer<'a> {
    fn new(prepared: &'a Prepared<'a>, start: DVec2, full: bool) -> Self {
        let index = &prepared.index;
        let scene = index.scene();
        let mut tracer = Tracer {
            index,
            guide: prepared.guide.as_ref(),
            scene,
            rng: Rng::for_item(scene.planner.seed, start_key(start)),
            walks: 0,
            stall_from: 0,
            sub_steps: super::sub_steps(
                scene.planner.step,
                index.harmonic().map(|field| field.as_ref()),
            ),
            path: path_from(start, scene.planner.max_iterations),
            path_length: 0.0,
            turning: 0.0,
            full,
            signs: Signs::default(),
            here: Probe::new(index, start),
            map_clearance: None,
            trap: None,
            collided_with: None,
            outcome: None,
        };
        tracer.update_clearance(start);
        tracer
    }

    /// A run from `start`, its outcome decided already when the start is inside a body or (in a
    /// solved field) cut off from the goal.
    pub(super) fn begin(prepared: &'a Prepared<'a>, start: DVec2, full: bool) -> Self {
        let mut tracer = Tracer::new(prepared, start, full);
        let index = tracer.index;
        if let Some(i) = tracer.here.containing(index) {
            tracer.collided_with = Some(i);
            tracer.outcome = Some(Outcome::Collided);
        } else if index.harmonic().is_some_and(|field| !field.reaches(start)) {
            tracer.outcome = Some(Outcome::Unreachable);
        }
        tracer
    }

    /// One step of the run (a random walk counts as one), or the check that ends it: false once
    /// the run has its outcome. The robot stands where the probe was measured.
    pub(super) fn step(&mut self) -> bool {
        if self.outcome.is_some() {
            return false;
        }
        let cfg = &self.scene.planner;
        let q = self.here.at();
        let arrived = sqrt_le(q.distance_squared(self.scene.goal), cfg.goal_tolerance);
        if arrived || self.steps() >= cfg.max_iterations {
            let end = if arrived {
                Outcome::Reached
            } else {
                Outcome::IterationLimit
            };
            self.outcome = Some(end);
            return false;
        }
        self.latch_signs();
        let (f_t, pull) = self.force();
        let stuck = if vanished(f_t, pull) {
            Some(q)
        } else {
            let (next, collided) = self.step_from(q, f_t);
            self.advance(next);
            if let Some(i) = collided {
                self.collided_with = Some(i);
                self.outcome = Some(Outcome::Collided);
                return false;
            }
            self.stalled()
        };
        let Some(centre) = stuck else {
            return true;
        };
        if self.walks_left() {
            // From where the robot stands now: the stalled step has moved it.
            let q = self.random_walk(self.here.at());
            self.here.measure(self.index, q);
            return true;
        }
        self.trap_at(centre);
        self.outcome = Some(Outcome::Trapped);
        false
    }

    /// How the run ended, once [`Tracer::step`] has said it has.
    pub(super) fn run_end(&self) -> super::RunEnd {
        super::RunEnd {
            outcome: self.outcome.expect("a finished trace has an outcome"),
            iterations: self.steps(),
            end: *self.path.last().expect("the path holds the start"),
        }
    }

    /// `auto` decides each obstacle's turn once, on entering its influence, so the robot cannot
    /// flip between sides as it moves across the obstacle–goal line.
    /// Fixes the vortex sign of every body the robot has just come within ρ0 of, at the probe's
    /// position. A mode without a vortex never reads the signs, and latches none.
    fn latch_signs(&mut self) {
        let scene = self.scene;
        if scene.field.direction != Direction::Auto || !scene.field.mode.has_vortex() {
            return;
        }
        let q = self.here.at();
        for m in self.here.in_reach() {
            let sign = || field::side_sign(m.centre, scene.goal, q);
            self.signs.latch(m.body, sign);
        }
    }

    /// The field at the probe's position with the latched signs.
    fn sample(&self) -> field::Sample {
        let scene = self.scene;
        let q = self.here.at();
        self.here.evaluate(self.index, |i, centre| {
            self.signs.get(i).unwrap_or_else(|| {
                field::direction_sign(scene.field.direction, centre, scene.goal, q)
            })
        })
    }

    /// F_t at the probe's position and the squared size of the attraction it holds
    /// ([`Tracer::pulled`]).
    fn force(&self) -> (DVec2, f64) {
        self.pulled(self.sample(), self.here.at())
    }

    /// [`Tracer::force`] anywhere: at `q`, through the index (the trap's Jacobian asks it beside
    /// the robot's position).
    fn force_at(&self, q: DVec2) -> (DVec2, f64) {
        let scene = self.scene;
        let sample = self.index.evaluate_with_signs(q, |i, centre| {
            self.signs.get(i).unwrap_or_else(|| {
                field::direction_sign(scene.field.direction, centre, scene.goal, q)
            })
        });
        self.pulled(sample, q)
    }

    /// F_t of `sample` (taken at `q`) and the squared size of the attraction it holds (its
    /// root is taken only where needed: [`vanished`]). A `guided` robot's attraction pulls
    /// toward its guide's aim instead of the goal, with the goal's strength: the aim is never
    /// more than `lookahead` away, and a pull that shrank with it would lose to the repulsion
    /// the gains were set against. The rest of the field is the mode's own.
    fn pulled(&self, sample: field::Sample, q: DVec2) -> (DVec2, f64) {
        let pull_squared = sample.f_a.length_squared();
        let aim = self
            .guide
            .and_then(|g| g.aim(q, self.scene.planner.lookahead));
        match aim {
            Some(aim) if aim != self.scene.goal && aim != q => {
                let toward = (aim - q).normalize();
                let pull = pull_squared.sqrt();
                (sample.f_t - sample.f_a + pull * toward, pull_squared)
            }
            _ => (sample.f_t, pull_squared),
        }
    }

    /// Where one step of the step length from `q` along `f_t` ends, and the obstacle it ended
    /// in, if any: taken in `sub_steps` parts, each along the force where it starts, or along a
    /// crease the last part crossed ([`super::along_crease`]). It ends early at a part inside a
    /// body, or where the force vanishes (the next step's check then traps the robot there).
    /// The probe is left measured where the step ended.
    fn step_from(&mut self, q: DVec2, f_t: DVec2) -> (DVec2, Option<usize>) {
        let part = self.scene.planner.step / self.sub_steps as f64;
        let mut heading = f_t.normalize();
        let mut p = q + part * heading;
        self.here.measure(self.index, p);
        for _ in 1..self.sub_steps {
            if let Some(i) = self.here.containing(self.index) {
                return (p, Some(i));
            }
            let (f, pull) = self.force();
            if vanished(f, pull) {
                break;
            }
            heading = super::along_crease(heading, f.normalize());
            p += part * heading;
            self.here.measure(self.index, p);
        }
        (p, self.here.containing(self.index))
    }

    /// Steps taken so far.
    fn steps(&self) -> usize {
        self.path.len() - 1
    }

    fn walks_left(&self) -> bool {
        let cfg = &self.scene.planner;
        cfg.escape == Escape::RandomWalk && self.walks < cfg.walk_tries
    }

    /// Barraquand & Latombe's way out of a trap: `walk_steps` steps of the step length in
    /// uniformly random directions, each one that would end inside a body or outside the bounds
    /// left out; then descent resumes, and the stall window starts afresh.
    fn random_walk(&mut self, mut q: DVec2) -> DVec2 {
        let cfg = &self.scene.planner;
        self.walks += 1;
        for _ in 0..cfg.walk_steps {
            if self.steps() >= cfg.max_iterations
                || q.distance(self.scene.goal) <= cfg.goal_tolerance
            {
                break;
            }
            let angle = self.rng.range(0.0, std::f64::consts::TAU);
            let next = q + cfg.step * DVec2::from_angle(angle);
            if !self.scene.bounds.contains(next) || self.index.obstacle_containing(next).is_some() {
                continue;
            }
            q = next;
            self.advance(q);
        }
        self.stall_from = self.steps();
        q
    }

    fn advance(&mut self, q: DVec2) {
        if self.full {
            let n = self.path.len();
            let previous = self.path[n - 1];
            self.path_length += q.distance(previous);
            if n >= 2 {
                let before = previous - self.path[n - 2];
                let now = q - previous;
                self.turning += before.angle_to(now).abs();
            }
            self.update_clearance(q);
        }
        self.path.push(q);
    }

    fn update_clearance(&mut self, q: DVec2) {
        if !self.full {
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
        let cfg = &self.scene.planner;
        super::stall_centre(&self.path, self.stall_from, cfg.stall_window, cfg.step)
    }

    /// Records where the robot stopped and what kind of stationary point holds it there.
    fn trap_at(&mut self, position: DVec2) {
        let trap = super::trap_of(|p| self.force_at(p).0, position, self.scene.planner.step);
        self.trap = Some(trap);
    }

    pub(super) fn finish(self) -> PlanResult {
        let end = *self.path.last().expect("the path holds the start");
        PlanResult {
            outcome: self.outcome.expect("a finished trace has an outcome"),
            mode: self.scene.field.mode,
            direction: self.scene.field.direction,
            escape: self.scene.planner.escape,
            escapes: match self.scene.planner.escape {
                Escape::None => 0,
                Escape::RandomWalk => self.walks,
                Escape::Guided => self.guide.is_some() as usize,
            },
            iterations: self.path.len() - 1,
            path_length: self.path_length,
            distance_to_goal: end.distance(self.scene.goal),
            min_clearance: closest_approaches(&self.scene.obstacles, &self.path),
            map_clearance: self.map_clearance,
            turning: self.turning,
            trap: self.trap,
            collided_with: self.collided_with,
            path: self.path,
            timing: None,
        }
    }
}
