//! A crowd scene run by ORCA (van den Berg, Guy, Lin and Manocha, "Reciprocal n-body collision
//! avoidance", 2011) through the `dodgy_2d` crate, a port of RVO2's 2-D algorithm, under the
//! outcome rules of the potential field's crowd planner.
//!
//! Every robot keeps its radius, its speed as ORCA's maximum speed and the planner's period as
//! the time step. Its preferred velocity points straight at its goal, at its speed or less, so
//! that the last step lands on the goal; like RVO2's examples, each preferred velocity is
//! nudged by a seeded random vector of length up to 1e-4 (in RVO2's Circle units: see
//! [`OrcaSettings::scaled`]) so that a perfectly symmetric crowd does not lock. All robots
//! read the others where they stand at iteration k and how they last moved, then all move.
//!
//! The outcome rules are the planner's: a robot is `reached` within `planner.goal_tolerance`;
//! `collided` when its body touches another's at any instant of a step (both move linearly
//! over it, the least distance found in closed form) or touches a static disc; `deadlock` when
//! its net displacement over the stall window ([`stall_rule`]) is below
//! [`STALL_DISPLACEMENT_IN_STEPS`] steps while another robot is within ρ0 (surface to surface),
//! `trapped` when no other is; `iteration_limit` when `planner.max_iterations` run out. A robot
//! that stops stays where it stopped, a still disc the others must avoid alone (ORCA's
//! responsibility 0 for it), unless it arrived with `on_arrival = "leave"`.
//!
//! ORCA works in f32 (its `glam` 0.29 vectors): every robot's neighbours and the discs are
//! handed over relative to the robot itself, so the f32 numbers stay small whatever the scene's
//! size; positions are kept in f64. Static discs are given to ORCA as 16-gons around them.

use std::borrow::Cow;

use dodgy_2d::{Agent, AvoidanceOptions, Obstacle, Vec2};
use glam::DVec2;
use vortex_apf_model::planner::{period, stall_rule, RobotOutcome, STALL_DISPLACEMENT_IN_STEPS};
use vortex_apf_model::rng::Rng;
use vortex_apf_model::roots::sqrt_lt;
use vortex_apf_model::scene::{Crowd, OnArrival, Scene, Shape};

use super::{Measured, RobotEnd};

/// ORCA's settings for a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrcaSettings {
    /// How far ahead (seconds) ORCA avoids other robots.
    pub time_horizon: f64,
    /// How far ahead (seconds) it avoids static discs.
    pub obstacle_time_horizon: f64,
    /// Robots farther than this (centre to centre) are not neighbours.
    pub neighbour_distance: f64,
    /// At most this many neighbours, the nearest.
    pub max_neighbours: usize,
    /// The largest perturbation of a preferred velocity (units per second).
    pub perturbation: f64,
}

/// How much larger (a share of its radius) ORCA takes every robot to be than it is: ORCA's
/// guarantee holds for velocities kept over the time horizon, and in discrete steps robots that
/// graze the edge of their constraints overlap: by up to a few hundredths of a unit with 1%
/// (two robots on circle-2 head-on did), by none in the same scenes with 5%, half a unit for
/// the study's robots.
pub const ORCA_MARGIN: f64 = 0.05;

/// Sides of the polygon a static disc is given to ORCA as.
const DISC_SIDES: usize = 16;

impl OrcaSettings {
    /// RVO2's Circle example (radius 1.5, maximum speed 2: neighbour distance 15, 10
    /// neighbours, time horizon 10 for robots and obstacles, perturbation up to 1e-4) in the
    /// units of robots of `radius` at `speed`: lengths scaled by radius / 1.5, speeds by
    /// speed / 2, times by the ratio of the two. For the study's robots (radius 10, speed 20):
    /// neighbour distance 100, time horizons 6.67 s, perturbation up to 1e-3.
    pub fn scaled(radius: f64, speed: f64) -> OrcaSettings {
        let length = radius / 1.5;
        let velocity = speed / 2.0;
        let time = length / velocity;
        OrcaSettings {
            time_horizon: 10.0 * time,
            obstacle_time_horizon: 10.0 * time,
            neighbour_distance: 15.0 * length,
            max_neighbours: 10,
            perturbation: 1e-4 * velocity,
        }
    }
}

/// `scene` (with `[[robots]]`) run by ORCA, its perturbations drawn from `seed`.
pub fn run(scene: &Scene, seed: u64) -> Measured {
    let mut sim = Orca::new(scene, seed);
    while sim.moving().next().is_some() && sim.iterations < scene.planner.max_iterations {
        sim.step();
    }
    sim.finish()
}

fn to_f32(v: DVec2) -> Vec2 {
    Vec2::new(v.x as f32, v.y as f32)
}

/// The run in progress.
struct Orca<'a> {
    scene: &'a Scene,
    crowd: &'a Crowd,
    settings: OrcaSettings,
    /// Each static disc as written (centre, radius) and as ORCA's polygon.
    discs: Vec<(DVec2, f64, Vec<DVec2>)>,
    dt: f64,
    window: usize,
    rng: Rng,
    paths: Vec<Vec<DVec2>>,
    velocities: Vec<DVec2>,
    /// `None` while the robot moves.
    ended: Vec<Option<RobotOutcome>>,
    arrivals: Vec<Option<f64>>,
    iterations: usize,
    least_separation: Option<f64>,
}

impl<'a> Orca<'a> {
    fn new(scene: &'a Scene, seed: u64) -> Orca<'a> {
        let crowd = scene.crowd.as_ref().expect("ORCA runs a crowd scene");
        let robots = &crowd.robots;
        let settings = OrcaSettings::scaled(robots[0].radius, robots[0].speed);
        let starts: Vec<DVec2> = robots.iter().map(|r| r.start).collect();
        let n = robots.len();
        let mut sim = Orca {
            scene,
            crowd,
            settings,
            discs: discs(scene),
            dt: period(scene),
            window: stall_rule(scene).0,
            rng: Rng::new(seed ^ 0x6f72_6361),
            paths: starts.iter().map(|&s| vec![s]).collect(),
            velocities: vec![DVec2::ZERO; n],
            ended: vec![None; n],
            arrivals: vec![None; n],
            iterations: 0,
            least_separation: None,
        };
        sim.note_separations(&starts, &starts);
        for i in 0..n {
            sim.judge(i, &starts);
        }
        sim
    }

    fn moving(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.crowd.robots.len()).filter(|&i| self.ended[i].is_none())
    }

    fn positions(&self) -> Vec<DVec2> {
        self.paths
            .iter()
            .map(|p| *p.last().expect("a start"))
            .collect()
    }

    /// Whether robot `j` is still in the scene (not arrived and gone).
    fn present(&self, j: usize) -> bool {
        !(self.ended[j] == Some(RobotOutcome::Reached)
            && self.crowd.robots[j].on_arrival == OnArrival::Leave)
    }

    /// One synchronous iteration: every moving robot's new velocity from where all stand now,
    /// then every one moves, then the outcomes.
    fn step(&mut self) {
        let before = self.positions();
        let moving: Vec<usize> = self.moving().collect();
        let velocities: Vec<DVec2> = moving
            .iter()
            .map(|&i| self.avoiding_velocity(i, &before))
            .collect();
        for (&i, v) in moving.iter().zip(velocities) {
            self.velocities[i] = v;
            self.paths[i].push(before[i] + v * self.dt);
        }
        self.iterations += 1;
        let after = self.positions();
        self.note_separations(&before, &after);
        for &i in &moving {
            if self.ended[i].is_none() {
                self.judge(i, &before);
            }
        }
    }

    /// The preferred velocity of robot `i`: straight at its goal, at its speed or less, so a
    /// step does not pass the goal, with its seeded nudge.
    fn preferred_velocity(&mut self, i: usize, at: DVec2) -> DVec2 {
        let r = &self.crowd.robots[i];
        let to_goal = r.goal - at;
        let distance = to_goal.length();
        let straight = if distance > 0.0 {
            to_goal * (r.speed.min(distance / self.dt) / distance)
        } else {
            DVec2::ZERO
        };
        let angle = self.rng.range(0.0, std::f64::consts::TAU);
        let length = self.rng.range(0.0, self.settings.perturbation);
        straight + length * DVec2::from_angle(angle)
    }

    /// ORCA's velocity for robot `i`, its neighbours and the discs near it handed over relative
    /// to it.
    fn avoiding_velocity(&mut self, i: usize, at: &[DVec2]) -> DVec2 {
        let me = at[i];
        let preferred = self.preferred_velocity(i, me);
        let r = self.crowd.robots[i];
        let radius = r.radius * (1.0 + ORCA_MARGIN);
        let agent = Agent {
            position: Vec2::ZERO,
            velocity: to_f32(self.velocities[i]),
            radius: radius as f32,
            avoidance_responsibility: 1.0,
        };
        // dodgy_2d keeps an agent `obstacle_margin` from a static obstacle's edges, where RVO2
        // uses the agent's radius: the margin is the radius.
        let options = AvoidanceOptions {
            obstacle_margin: radius as f32,
            time_horizon: self.settings.time_horizon as f32,
            obstacle_time_horizon: self.settings.obstacle_time_horizon as f32,
        };
        let neighbours: Vec<Cow<Agent>> = self
            .neighbours(i, at)
            .into_iter()
            .map(|j| {
                Cow::Owned(Agent {
                    position: to_f32(at[j] - me),
                    velocity: to_f32(self.velocities[j]),
                    radius: (self.crowd.robots[j].radius * (1.0 + ORCA_MARGIN)) as f32,
                    // A robot that stopped does not make way: the moving one avoids it alone.
                    avoidance_responsibility: if self.ended[j].is_none() { 1.0 } else { 0.0 },
                })
            })
            .collect();
        let reach = self.settings.obstacle_time_horizon * r.speed + r.radius;
        let obstacles: Vec<Cow<Obstacle>> = self
            .discs
            .iter()
            .filter(|(c, radius, _)| c.distance(me) - radius < reach)
            .map(|(_, _, polygon)| {
                let vertices = polygon.iter().map(|&v| to_f32(v - me)).collect();
                Cow::Owned(Obstacle::Closed { vertices })
            })
            .collect();
        let v = agent.compute_avoiding_velocity(
            &neighbours,
            &obstacles,
            to_f32(preferred),
            r.speed as f32,
            self.dt as f32,
            &options,
        );
        // ORCA keeps within the maximum speed up to f32's rounding; the robot's speed is a limit.
        DVec2::new(f64::from(v.x), f64::from(v.y)).clamp_length_max(r.speed)
    }

    /// Robot `i`'s neighbours: the nearest present robots within the neighbour distance (centre
    /// to centre), ties by number, at most `max_neighbours`.
    fn neighbours(&self, i: usize, at: &[DVec2]) -> Vec<usize> {
        let range = self.settings.neighbour_distance;
        let mut near: Vec<(f64, usize)> = (0..self.crowd.robots.len())
            .filter(|&j| j != i && self.present(j))
            .map(|j| (at[j].distance_squared(at[i]), j))
            .filter(|&(d2, _)| d2 < range * range)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near.truncate(self.settings.max_neighbours);
        near.into_iter().map(|(_, j)| j).collect()
    }

    /// Robot `i`'s outcome after a step from `before`, if the step ended its run.
    fn judge(&mut self, i: usize, before: &[DVec2]) {
        let path = &self.paths[i];
        let here = *path.last().expect("a start");
        let from = path[path.len().saturating_sub(2)];
        let r = self.crowd.robots[i];
        let outcome = if self.touches_disc(i, from, here) {
            Some(RobotOutcome::Collided)
        } else if here.distance(r.goal) <= self.scene.planner.goal_tolerance {
            self.arrivals[i] = Some(self.iterations as f64 * self.dt);
            Some(RobotOutcome::Reached)
        } else if self.stalled(i) {
            let crowded = (0..self.crowd.robots.len()).any(|j| {
                j != i
                    && self.present(j)
                    && self.crowd.gap(i, j, before[i], before[j]) < self.scene.gains.rho0
            });
            Some(if crowded {
                RobotOutcome::Deadlock
            } else {
                RobotOutcome::Trapped
            })
        } else {
            None
        };
        if let Some(outcome) = outcome {
            self.stop(i, outcome);
        }
    }

    fn stop(&mut self, i: usize, outcome: RobotOutcome) {
        self.ended[i] = Some(outcome);
        self.velocities[i] = DVec2::ZERO;
    }

    /// Whether robot `i`'s body touched a static disc while it moved from `a` to `b`.
    fn touches_disc(&self, i: usize, a: DVec2, b: DVec2) -> bool {
        let reach = self.crowd.robots[i].radius;
        self.discs
            .iter()
            .any(|(c, radius, _)| segment_distance(a, b, *c) < radius + reach)
    }

    /// The planner's stall rule: net displacement over the stall window below
    /// [`STALL_DISPLACEMENT_IN_STEPS`] of the robot's steps.
    fn stalled(&self, i: usize) -> bool {
        let path = &self.paths[i];
        let n = path.len();
        if n <= self.window {
            return false;
        }
        let step = self.crowd.robots[i].speed * self.dt;
        let displacement = path[n - 1].distance_squared(path[n - 1 - self.window]);
        sqrt_lt(displacement, STALL_DISPLACEMENT_IN_STEPS * step)
    }

    /// Every pair of present robots over the step from `before` to `after`: the least
    /// separation of the run, and a collision for each moving robot of a pair that touched.
    fn note_separations(&mut self, before: &[DVec2], after: &[DVec2]) {
        let n = self.crowd.robots.len();
        for j in 1..n {
            for i in 0..j {
                if !(self.present(i) && self.present(j)) {
                    continue;
                }
                let g = self.crowd.swept_gap(i, j, before, after).0;
                if self.least_separation.is_none_or(|least| g < least) {
                    self.least_separation = Some(g);
                }
                if g < 0.0 {
                    for k in [i, j] {
                        if self.ended[k].is_none() {
                            self.stop(k, RobotOutcome::Collided);
                        }
                    }
                }
            }
        }
    }

    fn finish(self) -> Measured {
        let ends: Vec<RobotEnd> = (0..self.crowd.robots.len())
            .map(|i| {
                let path = &self.paths[i];
                let length = path.windows(2).map(|w| w[0].distance(w[1])).sum();
                RobotEnd {
                    outcome: self.ended[i].unwrap_or(RobotOutcome::IterationLimit),
                    arrival: self.arrivals[i],
                    path_length: length,
                    distance_to_goal: path
                        .last()
                        .expect("a start")
                        .distance(self.crowd.robots[i].goal),
                }
            })
            .collect();
        Measured::of(self.scene, &ends, self.iterations, self.least_separation)
    }
}

/// The scene's static discs as written (centre, radius), each with the counter-clockwise
/// polygon around it that ORCA avoids (its sides touch the disc).
fn discs(scene: &Scene) -> Vec<(DVec2, f64, Vec<DVec2>)> {
    let outer = 1.0 / (std::f64::consts::PI / DISC_SIDES as f64).cos();
    scene
        .obstacles
        .iter()
        .map(|o| match o.shape.as_written(scene.robot.radius) {
            Shape::Circle { center, radius } => (center, radius),
            Shape::Point { center } => (center, 0.0),
            Shape::Polygon { .. } => unreachable!("the crowd study's bodies are discs"),
        })
        .map(|(c, radius)| {
            let polygon = (0..DISC_SIDES)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / DISC_SIDES as f64;
                    c + radius.max(1e-3) * outer * DVec2::from_angle(angle)
                })
                .collect();
            (c, radius, polygon)
        })
        .collect()
}

/// The distance from `c` to the segment from `a` to `b`.
fn segment_distance(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    let along = b - a;
    let span = along.length_squared();
    let s = if span > 0.0 {
        ((c - a).dot(along) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    c.distance(a + s * along)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_distance_to_a_segment_is_to_its_nearest_point() {
        assert_eq!(
            segment_distance(DVec2::ZERO, DVec2::X * 2.0, DVec2::new(1.0, 1.0)),
            1.0
        );
    }

    #[test]
    fn rvo2s_circle_settings_in_the_studys_units() {
        let s = OrcaSettings::scaled(10.0, 20.0);
        assert!((s.neighbour_distance - 100.0).abs() < 1e-9);
        assert!((s.time_horizon - 20.0 / 3.0).abs() < 1e-9);
        assert_eq!(s.max_neighbours, 10);
        assert!((s.perturbation - 1e-3).abs() < 1e-15);
    }
}

#[cfg(test)]
mod scene_tests {
    use super::*;

    #[test]
    fn orca_takes_circle_8_across_without_a_collision() {
        let scene = Scene::builtin("circle-8").unwrap();
        let m = run(&scene, 1);
        let reached = m.outcomes[0];
        assert_eq!(RobotOutcome::ALL[0], RobotOutcome::Reached);
        assert_eq!(reached, 8, "{m:?}");
        assert!(m.least_separation.unwrap() >= 0.0, "{m:?}");
        assert!(m.makespan_ratio.unwrap() >= 1.0, "{m:?}");
    }
}
#[cfg(test)]
mod disc_tests {
    use super::*;

    #[test]
    fn orca_goes_round_a_disc_on_the_way() {
        let text = "name = 'disc'\nbounds = [0.0, 0.0, 400.0, 400.0]\n\
            [gains]\nk_a = 1.0\nk_r = 1.0e6\nrho0 = 50.0\n[field]\nmode = 'vortex'\n\
            [planner]\nstep = 1.0\nspeed = 20.0\nmax_iterations = 1000\ngoal_tolerance = 1.0\n\
            [robot]\nradius = 10.0\n\
            [[robots]]\nstart = [50.0, 200.0]\ngoal = [350.0, 201.0]\n\
            [[robots]]\nstart = [50.0, 20.0]\ngoal = [60.0, 20.0]\n\
            [[obstacles]]\ncenter = [200.0, 200.0]\nradius = 25.0\n";
        let scene = Scene::from_toml_str(text, "disc", &[]).unwrap();
        let m = run(&scene, 1);
        assert_eq!(m.outcomes[0], 2, "{m:?}");
        assert!(m.length_ratio.unwrap() > 1.0);
    }
}
