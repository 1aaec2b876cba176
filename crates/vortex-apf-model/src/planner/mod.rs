//! Path tracing: q_{k+1} = q_k + step · F_t / |F_t|, from the start until something decides
//! (in a solved field, in [`sub_steps`] no longer than a quarter of its cell).
//!
//! The planner evaluates the analytic f64 field at continuous positions (never a grid), and
//! reports how the run ended instead of silently stopping:
//! - `reached`: within the goal tolerance;
//! - `trapped`: F_t vanished, or the robot made no net progress over the stall window. A
//!   fixed-step robot at a saddle does not stand still: it hops back and forth across it, so
//!   "no progress over a short window" is what catches it before round-off slides it off;
//! - `collided`: a step (or one of its sub-steps) ended inside an obstacle's body;
//! - `iteration_limit`: none of these within max_iterations (endless orbits end here);
//! - `unreachable`: (`harmonic` mode) the start's region is not connected to the goal, which the
//!   solve itself shows, so no step is taken.
//!
//! Every step asks only the obstacles near the robot ([`ObstacleIndex`]): the field, the body
//! test and the `auto` latch give what asking every obstacle would give, so a step costs the
//! local obstacle density, not the obstacle count. The per-obstacle clearances are found once,
//! after the run, from the whole path
//! (`closest_approaches`).

use std::collections::HashMap;

use glam::DVec2;
use serde::{Deserialize, Serialize};

mod crowd;
mod crowd_report;
pub mod drive;
mod guide;
mod moving;
mod probe;
mod signs;
mod trace;

use crate::field::{self, StationaryKind};
use crate::obstacle_index::ObstacleIndex;
use crate::scene::{Direction, Escape, FieldMode, Scene};
pub use crowd::{plan_crowd, robot_scenes, seen_by, CrowdPlan, Hit, RobotOutcome, RobotPlan};
pub use crowd_report::{CrowdReport, RobotReport};
pub use guide::Guide;
pub use moving::{behind_sign, period, stall_rule, velocity_attraction, velocity_repulsion};
use trace::trace;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Reached,
    Trapped,
    Collided,
    IterationLimit,
    Unreachable,
}

impl Outcome {
    pub const ALL: [Outcome; 5] = [
        Outcome::Reached,
        Outcome::Trapped,
        Outcome::Collided,
        Outcome::IterationLimit,
        Outcome::Unreachable,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Trapped => "trapped",
            Outcome::Collided => "collided",
            Outcome::IterationLimit => "iteration_limit",
            Outcome::Unreachable => "unreachable",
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
    /// The planner's escape (`planner.escape`).
    pub escape: Escape,
    /// How often the escape acted: random walks taken (`random-walk`); 1 when the robot
    /// followed an A* guide, 0 when there was none to follow (`guided`); 0 without an escape.
    pub escapes: usize,
    /// Steps taken (a random walk's steps included).
    pub iterations: usize,
    pub path_length: f64,
    pub distance_to_goal: f64,
    /// Smallest distance from the path to each obstacle's boundary (a point's centre), in scene
    /// order; infinite entries never occur since the start itself is a path point.
    pub min_clearance: Vec<f64>,
    /// On a map scene, the smallest distance from the path to a blocked cell, when the path came
    /// within ρ0 of one (a map's walls can be far too many obstacles to list one by one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map_clearance: Option<f64>,
    /// Σ |Δθ| over successive steps, in radians.
    pub turning: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trap: Option<Trap>,
    /// Index of the obstacle hit, when the outcome is `collided`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collided_with: Option<usize>,
    pub path: Vec<DVec2>,
    /// When the scene moves: the run's clock and what it measured over time (its keys sit
    /// beside the others in JSON; a still scene's plan has none of them).
    #[serde(flatten)]
    pub timing: Option<Timing>,
}

/// A run in a moving scene, in time. In such a run `min_clearance` is each body's least
/// distance at any instant (the sweeps between iterations included), not only at path points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Timing {
    /// The scene's `time`, when the run started.
    pub start_time: f64,
    /// How long an iteration lasts: `planner.step / planner.speed`.
    pub step_time: f64,
    /// When the robot reached the goal; `None` unless it did.
    pub arrival_time: Option<f64>,
    /// The least distance from the robot to any body over the run (map cells within ρ0).
    pub clearance: Option<f64>,
    /// When that least distance was reached.
    pub min_clearance_time: Option<f64>,
    /// The time of every path point, in order.
    pub times: Vec<f64>,
    /// A unicycle's heading, speed and turn rate at every path point.
    #[serde(flatten)]
    pub drive: Option<drive::DriveTrace>,
}

impl PlanResult {
    /// The closest the path came to any body: every geometric obstacle and, on a map, its
    /// blocked cells (seen within ρ0). `None` when there is neither.
    pub fn clearance(&self) -> Option<f64> {
        self.min_clearance
            .iter()
            .copied()
            .chain(self.map_clearance)
            .reduce(f64::min)
    }

    /// The run as far as it got by time `t`: its path up to then, its trap only once it has
    /// stopped. A still scene's run has no clock and is itself at every time.
    pub fn until(&self, t: f64) -> PlanResult {
        let Some(timing) = &self.timing else {
            return self.clone();
        };
        let upto = timing.times.partition_point(|&time| time <= t).max(1);
        let mut cut = self.clone();
        cut.path.truncate(upto);
        if upto < self.path.len() {
            cut.trap = None;
        }
        cut
    }

    /// The `k` geometric obstacles the path came closest to, as (index, clearance), nearest
    /// first (ties by index): what a summary prints instead of one number per obstacle.
    pub fn closest(&self, k: usize) -> Vec<(usize, f64)> {
        let mut all: Vec<(usize, f64)> = self.min_clearance.iter().copied().enumerate().collect();
        let order = |a: &(usize, f64), b: &(usize, f64)| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0));
        if k < all.len() {
            all.select_nth_unstable_by(k, order);
            all.truncate(k);
        }
        all.sort_by(order);
        all
    }
}

/// A stall: net displacement over the window below this many steps (mirrored in basins.wgsl).
pub const STALL_DISPLACEMENT_IN_STEPS: f64 = 2.0;
/// |F_t| this small relative to |F_a| counts as a vanished force (mirrored in basins.wgsl).
pub const VANISHED_FORCE: f64 = 1e-9;

/// Sub-steps one step of length `step` is taken in: as many as keep each within a quarter of a
/// cell of the `solved` field's grid, one in a closed-form field. A solved field's force is
/// bilinear within a cell and turns at its edges. Taken whole along the force where it starts, a
/// step of a cell can cut a wall's corner (on Moving AI's den312d it did, in 3 of 320
/// scenarios). In half-cell parts it still stalled in two of 16room_000's one-cell doors (of the
/// first 12 scenarios), which quarter-cell parts pass; a part's heading turns along a crease
/// ([`along_crease`]) for the doors that no part size passes. A step still covers `step` (the
/// sum of its sub-steps), and counts as one iteration.
pub fn sub_steps(step: f64, solved: Option<&crate::harmonic::HarmonicField>) -> usize {
    const QUARTER: f64 = 0.25;
    // The slack keeps a step of a whole number of quarter cells from rounding up to one more.
    solved.map_or(1, |field| {
        (step / (QUARTER * field.grid.cell) - 1e-9).ceil().max(1.0) as usize
    })
}

/// The heading of a step's next part, from the last part's heading and the unit force where it
/// ended: that force, unless it turned back by more than a right angle. Then the last part
/// crossed a crease and the next follows it, along the two headings' bisector. A solved field
/// is bilinear between cell centres, so across a valley one cell wide (a door) its gradient
/// flips at the centre line however close to it the robot is: following the force, every part
/// crosses the line, and a step advances only by the force's small share along the valley (on
/// 16room_000 a twentieth of a cell, which the stall window calls a trap). An exact reversal
/// keeps the force (a stationary point, for the stall window to judge).
pub fn along_crease(last: DVec2, force: DVec2) -> DVec2 {
    let bisector = last + force;
    if last.dot(force) >= 0.0 || bisector.length_squared() < OPPOSITE {
        return force;
    }
    bisector.normalize()
}

/// How close to opposite two unit headings are (their sum's squared length) for
/// [`along_crease`] to take them as exactly opposite (mirrored in basins.wgsl).
pub const OPPOSITE: f64 = 1e-12;

/// The centre of the last `window` + 1 positions of `path` when their net displacement is below
/// [`STALL_DISPLACEMENT_IN_STEPS`] steps: where a robot that hops on the spot stalled. Positions
/// before index `from` (the end of an escape's walk) do not count.
pub(crate) fn stall_centre(path: &[DVec2], from: usize, window: usize, step: f64) -> Option<DVec2> {
    let n = path.len();
    if n <= window + from {
        return None;
    }
    let recent = &path[n - 1 - window..];
    let displacement_squared = recent[window].distance_squared(recent[0]);
    crate::roots::sqrt_lt(displacement_squared, STALL_DISPLACEMENT_IN_STEPS * step)
        .then(|| recent.iter().copied().sum::<DVec2>() / recent.len() as f64)
}

/// Latches the `auto` turn of every map component within ρ0 of `q` that has none yet, by the
/// still side rule toward `scene`'s goal (map cells never move). Body `obstacles.len() + c` is
/// component c, as the field numbers them.
pub(crate) fn latch_map_signs(scene: &Scene, q: DVec2, signs: &mut HashMap<usize, f64>) {
    let Some(map) = &scene.map else {
        return;
    };
    let first = scene.obstacles.len();
    map.bodies.near(q, scene.gains.rho0, |c, _, _| {
        let centre = map.bodies.components[c].centroid;
        signs
            .entry(first + c)
            .or_insert_with(|| field::side_sign(centre, scene.goal, q));
    });
}

/// The trap at `position` of a robot that follows `force`: what kind of stationary point holds
/// it there, from the force's Jacobian (differences of a ten-thousandth of a `step`).
pub(crate) fn trap_of(force: impl Fn(DVec2) -> DVec2, position: DVec2, step: f64) -> Trap {
    let stationary = field::classify(field::jacobian(force, position, 1e-4 * step));
    Trap {
        position,
        kind: stationary.kind,
        spirals: stationary.spirals,
    }
}

/// How a run ended, without the path and its per-obstacle metrics: what a basin map keeps of
/// each robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEnd {
    pub outcome: Outcome,
    /// Steps taken.
    pub iterations: usize,
    /// Where the robot stopped.
    pub end: DVec2,
}

/// What every plan of one scene shares: the obstacle index and, for the `guided` escape, the
/// shortest-path tree toward the goal. Built once, used for any number of starts.
#[derive(Debug, Clone)]
pub struct Prepared<'a> {
    pub index: ObstacleIndex<'a>,
    /// The guide of a `guided` scene; `None` otherwise, or when the goal's cell is blocked.
    pub guide: Option<Guide>,
}

impl<'a> Prepared<'a> {
    pub fn new(scene: &'a Scene) -> Prepared<'a> {
        let index = ObstacleIndex::new(scene);
        let guide = match scene.planner.escape {
            Escape::Guided => Guide::new(&index),
            Escape::None | Escape::RandomWalk => None,
        };
        Prepared { index, guide }
    }
}

/// Traces the path for the scene's mode and direction.
pub fn plan(scene: &Scene) -> PlanResult {
    plan_from(scene, scene.start)
}

/// Traces the path from `start` instead of the scene's start. A start inside a body is a
/// collision before the first step. Builds the scene's [`Prepared`] state (one pass over the
/// obstacles, and the guide); to plan from many starts, build it once and call [`plan_with`] or
/// [`run_from`].
pub fn plan_from(scene: &Scene, start: DVec2) -> PlanResult {
    plan_with(&Prepared::new(scene), start)
}

/// [`plan_from`] on a prepared scene. A scene where something moves, or whose repulsion
/// depends on the robot's velocity, is planned in time (`moving`): its iterations see the world
/// as it is then. A solved field cannot follow the
/// motion (it would need a solve every step), so in a solved mode a moving scene is planned in
/// its still snapshot at its start time; [`Scene::check_mode`] refuses that combination for
/// the command line and Python.
pub fn plan_with(prepared: &Prepared, start: DVec2) -> PlanResult {
    let scene = prepared.index.scene();
    if scene.in_time() && !scene.field.mode.is_solved() {
        return moving::plan_moving(scene, start);
    }
    if scene.moves() {
        return plan_from(&scene.at(scene.time), start);
    }
    trace(prepared, start, true).finish()
}

/// The outcome, step count and end of [`plan_with`]'s run, without its clearances (the basin map
/// starts a robot in every cell and keeps only these).
pub fn run_from(prepared: &Prepared, start: DVec2) -> RunEnd {
    if prepared.index.scene().in_time() {
        let r = plan_with(prepared, start);
        return RunEnd {
            outcome: r.outcome,
            iterations: r.iterations,
            end: *r.path.last().expect("the path holds the start"),
        };
    }
    trace(prepared, start, false).run_end()
}

/// [`run_from`] of a scene that escapes by random walks, given `plain`: the run from the same
/// start of the same scene without an escape, by this f64 planner. Only a run `plain` ended
/// trapped is traced, from its trap on ([`trace::walk_on`]); any other ends as `plain` did. A
/// scene in time is run from the start.
pub fn walk_on_from(prepared: &Prepared, start: DVec2, plain: &RunEnd) -> RunEnd {
    let scene = prepared.index.scene();
    if scene.in_time() || scene.planner.escape != Escape::RandomWalk {
        return run_from(prepared, start);
    }
    match plain.outcome {
        Outcome::Trapped => trace::walk_on(prepared, start, plain.iterations, plain.end).run_end(),
        _ => *plain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field;
    use crate::geometry::signed_distance;
    use crate::scene::{Obstacle, Shape};

    const OBSTACLE_2: usize = 1;

    /// The default scene's gains and planner settings with the given start, goal, obstacles
    /// and mode (the vortex direction stays the default scene's).
    fn scene_with(start: DVec2, goal: DVec2, obstacles: Vec<Shape>, mode: FieldMode) -> Scene {
        let mut scene = Scene::default_scene();
        scene.start = start;
        scene.goal = goal;
        scene.field.mode = mode;
        scene.obstacles = obstacles
            .into_iter()
            .map(|shape| Obstacle {
                shape,
                rho0: scene.gains.rho0,
                rho0_overridden: false,
                motion: Default::default(),
            })
            .collect();
        scene
    }

    /// Start, one point obstacle and goal on the line y = 200, conventional: the SAROG saddle
    /// on an axis, so every y stays exactly 200 and the robot hops across the saddle for ever
    /// unless the stall window catches it.
    fn aligned_scene(stall_window: usize) -> Scene {
        let mut scene = scene_with(
            DVec2::new(50.0, 200.0),
            DVec2::new(350.0, 200.0),
            vec![Shape::Point {
                center: DVec2::new(200.0, 200.0),
            }],
            FieldMode::Conventional,
        );
        scene.planner.stall_window = stall_window;
        scene.planner.max_iterations = 2000;
        scene
    }

    /// Index of the first step that goes against the one before: where the hopping begins.
    fn first_reversal(path: &[DVec2]) -> usize {
        (2..path.len())
            .find(|&k| (path[k] - path[k - 1]).dot(path[k - 1] - path[k - 2]) < 0.0)
            .expect("the path turns back at some point")
    }

    #[test]
    fn closest_lists_the_nearest_obstacles_first() {
        let mut r = plan(&Scene::default_scene());
        r.min_clearance = vec![5.0, 1.0, 3.0, 1.0, -2.0, 9.0];
        assert_eq!(r.closest(3), vec![(4, -2.0), (1, 1.0), (3, 1.0)]);
        assert_eq!(r.closest(10).len(), 6);
        assert_eq!(r.closest(10)[5], (5, 9.0));
        assert!(r.closest(0).is_empty());
    }

    #[test]
    fn a_free_straight_run_reaches_the_goal_in_the_expected_number_of_steps() {
        let scene = scene_with(
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            vec![],
            FieldMode::Vortex,
        );
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Reached);
        // Unit steps along x from 0 reach x = 9, exactly one tolerance short of the goal.
        assert_eq!(r.iterations, 9);
        assert_eq!(r.path.len(), 10);
        assert_eq!(*r.path.last().unwrap(), DVec2::new(9.0, 0.0));
        assert_eq!(r.distance_to_goal, 1.0);
        assert_eq!(r.path_length, 9.0);
        assert_eq!(r.turning, 0.0);
        assert!(r.trap.is_none() && r.collided_with.is_none());
    }

    #[test]
    fn arriving_on_the_last_allowed_step_counts_as_reached() {
        let mut scene = scene_with(
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            vec![],
            FieldMode::Vortex,
        );
        scene.planner.max_iterations = 9;
        assert_eq!(plan(&scene).outcome, Outcome::Reached);
        scene.planner.max_iterations = 8;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::IterationLimit);
        assert_eq!(r.iterations, 8);
        assert_eq!(r.distance_to_goal, 2.0);
    }

    #[test]
    fn starting_at_the_goal_is_reached_without_a_step() {
        let scene = Scene::default_scene();
        let r = plan_from(&scene, scene.goal);
        assert_eq!(r.outcome, Outcome::Reached);
        assert_eq!(r.iterations, 0);
        assert_eq!(r.path, vec![scene.goal]);
    }

    #[test]
    fn vortex_goes_round_the_paper_scene_to_the_goal() {
        let scene = Scene::default_scene();
        assert_eq!(scene.field.mode, FieldMode::Vortex);
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Reached);
        assert!(r.distance_to_goal <= scene.planner.goal_tolerance);
        assert!(r.iterations < scene.planner.max_iterations);
        assert_eq!(r.path.len(), r.iterations + 1);
        assert!(r.trap.is_none() && r.collided_with.is_none());
        // It went round obstacle 2 rather than through its influence's centre.
        assert!(r.min_clearance[OBSTACLE_2] > 0.0);
        assert!(r.turning > 0.5);
    }

    #[test]
    fn conventional_stalls_at_the_sarog_saddle_before_obstacle_2() {
        let mut scene = Scene::default_scene();
        scene.field.mode = FieldMode::Conventional;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Trapped);
        let trap = r.trap.expect("a trapped run says where");
        assert_eq!(trap.kind, StationaryKind::Saddle);
        assert!(!trap.spirals);
        // On the start–goal line, between the start and obstacle 2, inside its influence.
        let o2 = scene.obstacles[OBSTACLE_2].centroid();
        let axis = (scene.goal - scene.start).normalize();
        assert!(axis.perp_dot(trap.position - scene.start).abs() < 1e-6);
        let to_o2 = o2.distance(trap.position);
        assert!(to_o2 < scene.obstacles[OBSTACLE_2].rho0);
        assert!((trap.position - o2).dot(scene.start - o2) > 0.0);
        // The robot stopped where the forces cancel: F_t is small against F_a there.
        let s = field::evaluate(&scene, trap.position);
        assert!(s.f_t.length() < 0.05 * s.f_a.length(), "{s:?}");
        assert!(r.collided_with.is_none());
        assert!(r.distance_to_goal > 50.0);
    }

    #[test]
    fn a_step_into_a_body_is_a_collision_with_that_obstacle() {
        // Without repulsion nothing turns the robot away from the second disc on its line.
        let mut scene = scene_with(
            DVec2::new(0.0, 0.0),
            DVec2::new(100.0, 0.0),
            vec![
                Shape::Circle {
                    center: DVec2::new(50.0, 40.0),
                    radius: 5.0,
                },
                Shape::Circle {
                    center: DVec2::new(50.0, 0.0),
                    radius: 5.0,
                },
            ],
            FieldMode::Conventional,
        );
        scene.gains.k_r = 0.0;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Collided);
        assert_eq!(r.collided_with, Some(1));
        // The first step that ends past x = 45 ends inside the disc.
        assert_eq!(r.iterations, 46);
        let body = &scene.obstacles[1].shape;
        assert!(signed_distance(body, *r.path.last().unwrap()) < 0.0);
        assert!(signed_distance(body, r.path[r.path.len() - 2]) >= 0.0);
        assert!(r.min_clearance[1] < 0.0);
        assert!(r.trap.is_none());
    }

    #[test]
    fn a_start_inside_a_body_collides_before_the_first_step() {
        let scene = Scene::default_scene();
        let centre = scene.obstacles[OBSTACLE_2].centroid();
        let r = plan_from(&scene, centre);
        assert_eq!(r.outcome, Outcome::Collided);
        assert_eq!(r.collided_with, Some(OBSTACLE_2));
        assert_eq!(r.iterations, 0);
        assert_eq!(r.path, vec![centre]);
    }

    #[test]
    fn too_few_iterations_end_at_the_limit() {
        let mut scene = Scene::default_scene();
        scene.planner.max_iterations = 10;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::IterationLimit);
        assert_eq!(r.iterations, 10);
        assert_eq!(r.path.len(), 11);
        assert!(r.distance_to_goal > scene.planner.goal_tolerance);
        assert!(r.trap.is_none() && r.collided_with.is_none());
    }

    #[test]
    fn an_orbit_around_the_goal_ends_at_the_iteration_limit() {
        // The goal sits inside an obstacle's influence: the vortex field does not vanish there,
        // so the robot circles the goal, always moving, never arriving.
        let scene = Scene::builtin("near-goal").unwrap();
        assert_eq!(scene.field.mode, FieldMode::Vortex);
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::IterationLimit);
        assert_eq!(r.iterations, scene.planner.max_iterations);
        assert!(r.trap.is_none() && r.collided_with.is_none());
        // The last few hundred steps stay near the goal but out of its tolerance, and the robot
        // keeps moving: far more than the stall displacement over every window.
        let tail = &r.path[r.path.len() - 300..];
        let reach = |p: &DVec2| p.distance(scene.goal);
        assert!(tail.iter().all(|p| reach(p) > scene.planner.goal_tolerance));
        assert!(tail.iter().all(|p| reach(p) < 2.0 * scene.gains.rho0));
        let window = scene.planner.stall_window;
        for w in tail.windows(window + 1) {
            assert!(w[window].distance(w[0]) >= STALL_DISPLACEMENT_IN_STEPS * scene.planner.step);
        }
    }

    #[test]
    fn hopping_across_a_saddle_is_caught_within_the_stall_window() {
        let window = 12;
        let scene = aligned_scene(window);
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Trapped);
        // Exact symmetry: the robot never leaves the line, so only the stall window stops it.
        assert!(r.path.iter().all(|p| p.y == 200.0));
        let hop = first_reversal(&r.path);
        assert!(
            r.iterations >= hop && r.iterations <= hop + window,
            "hopping from step {hop}, trapped at {}",
            r.iterations
        );
        // From the first reversal on, the robot went back and forth between two positions.
        let after = &r.path[hop - 1..];
        for k in 2..after.len() {
            assert_eq!(after[k], after[k - 2]);
        }
        let trap = r.trap.expect("a trapped run says where");
        assert_eq!(trap.kind, StationaryKind::Saddle);
        assert!(!trap.spirals);
        // The reported position is the window's centre, between the two hop positions.
        let (lo, hi) = (after[0].x.min(after[1].x), after[0].x.max(after[1].x));
        assert!(
            trap.position.x > lo && trap.position.x < hi,
            "{}",
            trap.position
        );
        assert_eq!(trap.position.y, 200.0);
    }

    #[test]
    fn a_longer_stall_window_reports_the_trap_later() {
        let runs: Vec<(usize, PlanResult)> = [4, 12, 40]
            .into_iter()
            .map(|w| (w, plan(&aligned_scene(w))))
            .collect();
        let hop = first_reversal(&runs[0].1.path);
        for (window, r) in &runs {
            assert_eq!(r.outcome, Outcome::Trapped, "stall window {window}");
            assert_eq!(first_reversal(&r.path), hop, "the approach is the same");
            assert!(
                r.iterations + 2 >= hop + window && r.iterations <= hop + window,
                "stall window {window}: hopping from step {hop}, trapped at {}",
                r.iterations
            );
            assert_eq!(r.trap.unwrap().kind, StationaryKind::Saddle);
        }
        assert!(runs
            .windows(2)
            .all(|w| w[0].1.iterations < w[1].1.iterations));
    }

    #[test]
    fn without_the_stall_window_a_hopping_robot_would_run_to_the_limit() {
        // A window longer than the whole run never fills: the same hopping robot is then only
        // stopped by the iteration limit, which is what the stall window exists to prevent.
        let mut scene = aligned_scene(12);
        scene.planner.stall_window = scene.planner.max_iterations + 1;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::IterationLimit);
        assert!(r.trap.is_none());
    }

    #[test]
    fn a_start_where_the_force_vanishes_is_trapped_before_the_first_step() {
        // Bisect along the line for the saddle itself, where F_t cancels to round-off.
        let scene = aligned_scene(12);
        let push = |x: f64| field::evaluate(&scene, DVec2::new(x, 200.0)).f_t.x;
        let (mut lo, mut hi) = (150.0, 199.0);
        assert!(push(lo) > 0.0 && push(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if push(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let saddle = DVec2::new(lo, 200.0);
        let r = plan_from(&scene, saddle);
        assert_eq!(r.outcome, Outcome::Trapped);
        assert_eq!(r.iterations, 0);
        let trap = r.trap.expect("a trapped run says where");
        assert_eq!(trap.position, saddle);
        assert_eq!(trap.kind, StationaryKind::Saddle);
    }

    #[test]
    fn a_stall_in_front_of_a_narrow_gap_is_a_minimum() {
        // Two discs repel from both sides of the gap: the conventional robot settles at a
        // minimum of U_t in front of it, not at a saddle.
        let mut scene = Scene::builtin("narrow-gap").unwrap();
        scene.field.mode = FieldMode::Conventional;
        let r = plan(&scene);
        assert_eq!(r.outcome, Outcome::Trapped);
        let trap = r.trap.expect("a trapped run says where");
        assert_eq!(trap.kind, StationaryKind::Minimum);
        assert!(
            trap.position.x < 200.0,
            "in front of the gap: {}",
            trap.position
        );
    }
}

#[cfg(test)]
mod escape_tests;

#[cfg(test)]
mod golden_tests;
