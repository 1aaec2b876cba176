//! Where each robot is at time t: every planned path is followed at one common speed, chosen so
//! that the longest path that ends (reached, trapped or collided) is done a little before the
//! animation is, which leaves a moment to read the outcomes. A robot whose planner ran out of
//! steps (circling) has a longer path than that, so it keeps moving to the last frame.

use glam::DVec2;

use vortex_apf_model::planner::{CrowdPlan, Outcome, PlanResult, RobotPlan};
use vortex_apf_model::scene::Crowd;
use vortex_apf_render::motion::Mover;
use vortex_apf_render::style::SERIES_COLORS;
use vortex_apf_render::Rgba;
use vortex_apf_viewer::overlays::{oriented_body, plan_color};

/// The share of the animation by which the longest ending path is done.
pub const ARRIVAL_SHARE: f64 = 0.85;
/// A trail's length, as a share of that path's length.
const TRAIL_SHARE: f64 = 0.2;

/// One robot's planned path, measured along its length.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// "conventional", "vortex (cw)".
    pub name: String,
    pub color: Rgba,
    pub outcome: Outcome,
    /// How the run ended, as the legend says it ("trapped", "deadlock").
    ending: &'static str,
    /// The path's points: the start, then one per planner step.
    pub path: Vec<DVec2>,
    /// Distance along the path to each point.
    arc: Vec<f64>,
    /// Where the robot faced at each point (radians from +x), for a robot with a heading.
    headings: Option<Vec<f64>>,
    /// Its body's radius in world units, when it has one.
    radius: Option<f64>,
}

impl Track {
    /// The track of `plan`, for a robot of `radius` (world units) if it has one: a unicycle
    /// faces its own headings, a point robot with a body the way it steps.
    fn new(plan: &PlanResult, radius: Option<f64>) -> Track {
        let name = if plan.mode.has_vortex() {
            format!("{} ({})", plan.mode, plan.direction)
        } else {
            plan.mode.to_string()
        };
        let mut arc = Vec::with_capacity(plan.path.len());
        let mut total = 0.0;
        for (i, p) in plan.path.iter().enumerate() {
            if i > 0 {
                total += p.distance(plan.path[i - 1]);
            }
            arc.push(total);
        }
        Track {
            name,
            color: plan_color(plan.mode, plan.direction),
            outcome: plan.outcome,
            ending: plan.outcome.name(),
            path: plan.path.clone(),
            arc,
            headings: oriented_body(plan, radius).map(|body| body.headings),
            radius,
        }
    }

    /// Robot `i` of a crowd's run, followed in time rather than along its length: its
    /// "distance" at each point is the time since the start times `speed`, so every robot of
    /// the crowd is where it was at the same instant (and stays where it stopped).
    fn timed(i: usize, robot: &RobotPlan, radius: f64, speed: f64) -> Track {
        let plan = &robot.plan;
        let times = &plan.timing.as_ref().expect("a crowd runs in time").times;
        Track {
            name: format!("robot {i}"),
            color: SERIES_COLORS[i % SERIES_COLORS.len()],
            outcome: plan.outcome,
            ending: robot.outcome.name(),
            path: plan.path.clone(),
            arc: times.iter().map(|t| (t - times[0]) * speed).collect(),
            headings: oriented_body(plan, Some(radius)).map(|body| body.headings),
            radius: Some(radius),
        }
    }

    pub fn length(&self) -> f64 {
        self.arc.last().copied().unwrap_or(0.0)
    }

    /// The point `s` along the path (clamped to its ends), and the steps taken to get there.
    pub fn at(&self, s: f64) -> (DVec2, usize) {
        let Some(&last) = self.path.last() else {
            return (DVec2::ZERO, 0);
        };
        match self.segment(s) {
            Some((i, t)) => (self.path[i].lerp(self.path[i + 1], t), i),
            None => (last, self.path.len() - 1),
        }
    }

    /// The point `s` along the path as the segment it lies on, from point `i` to `i + 1`, and
    /// how far along that segment (0 to 1); `None` at or past the path's end.
    fn segment(&self, s: f64) -> Option<(usize, f64)> {
        if s >= self.length() {
            return None;
        }
        // The last point at or before s.
        let i = self.arc.partition_point(|&a| a <= s).saturating_sub(1);
        let span = self.arc[i + 1] - self.arc[i];
        let t = if span > 0.0 {
            (s - self.arc[i]) / span
        } else {
            0.0
        };
        Some((i, t))
    }

    /// Where the robot faces `s` along the path, turning the short way between the headings
    /// of the points either side; `None` for a robot without a heading.
    pub fn heading_at(&self, s: f64) -> Option<f64> {
        let headings = self.headings.as_deref()?;
        let last = *headings.last()?;
        let Some((i, t)) = self.segment(s).filter(|&(i, _)| i + 1 < headings.len()) else {
            return Some(last);
        };
        let (a, b) = (headings[i], headings[i + 1]);
        let turn =
            (b - a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        Some(a + t * turn)
    }

    /// The path from `from` to `to` along it: the points between and both ends.
    fn stretch(&self, from: f64, to: f64) -> Vec<DVec2> {
        let (start, first) = self.at(from.max(0.0));
        let (end, last) = self.at(to);
        let mut points = vec![start];
        points.extend(self.path[(first + 1).min(last + 1)..=last].iter().copied());
        points.push(end);
        points
    }
}

/// Every robot's track and the common speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    pub tracks: Vec<Track>,
    /// World units per second, the same for every robot.
    pub speed: f64,
    trail: f64,
}

impl Timeline {
    /// The timeline of `plans` over `seconds`, each robot `radius` wide (world units) when it
    /// has a body.
    pub fn new(plans: &[PlanResult], seconds: f64, radius: Option<f64>) -> Timeline {
        let tracks: Vec<Track> = plans.iter().map(|p| Track::new(p, radius)).collect();
        Timeline::of_tracks(tracks, seconds)
    }

    /// The timeline of a crowd's run over `seconds`: every robot where it was at the same
    /// instant, `speed` world units of "distance" a second of the run ([`Track::timed`]).
    pub fn crowd(plan: &CrowdPlan, crowd: &Crowd, seconds: f64, speed: f64) -> Timeline {
        let tracks = plan
            .robots
            .iter()
            .zip(&crowd.robots)
            .enumerate()
            .map(|(i, (robot, about))| Track::timed(i, robot, about.radius, speed))
            .collect();
        Timeline::of_tracks(tracks, seconds)
    }

    fn of_tracks(tracks: Vec<Track>, seconds: f64) -> Timeline {
        let longest = |ending: bool| {
            tracks
                .iter()
                .filter(|t| !ending || t.outcome != Outcome::IterationLimit)
                .map(Track::length)
                .fold(0.0, f64::max)
        };
        let reference = match longest(true) {
            l if l > 0.0 => l,
            _ => longest(false),
        };
        let reference = if reference > 0.0 { reference } else { 1.0 };
        Timeline {
            speed: reference / (ARRIVAL_SHARE * seconds),
            trail: TRAIL_SHARE * reference,
            tracks,
        }
    }

    /// Robot `i` at `t` seconds: where it is, its trail, and its legend text (steps so far, or
    /// the outcome once it has arrived).
    pub fn mover(&self, i: usize, t: f64) -> Mover {
        let track = &self.tracks[i];
        let s = self.speed * t;
        let (position, steps) = track.at(s);
        let arrived = s >= track.length();
        let label = match (arrived, track.outcome) {
            (_, Outcome::IterationLimit) => {
                format!("{}: still going, step {steps}", track.name)
            }
            (false, _) => format!("{}: step {steps}", track.name),
            (true, Outcome::Reached) => format!("{}: reached the goal, step {steps}", track.name),
            (true, _) => format!("{}: {} at step {steps}", track.name, track.ending),
        };
        Mover {
            label,
            color: track.color,
            position,
            trail: track.stretch(s - self.trail, s),
            trapped: arrived && track.outcome == Outcome::Trapped,
            heading: track.heading_at(s),
            radius: track.radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::scene::{FieldMode, Scene};
    use vortex_apf_viewer::overlays::plan_modes;

    #[test]
    fn a_crowds_robots_are_shown_where_they_were_at_the_same_instant() {
        let scene = Scene::builtin("circle-8").unwrap();
        let crowd = scene.crowd.as_ref().unwrap();
        let plan = vortex_apf_model::planner::plan_crowd(&scene);
        let speed = scene.planner.speed;
        let timeline = Timeline::crowd(&plan, crowd, 6.0, speed);
        for k in [0, 40, 120, plan.iterations] {
            // Animation time at which the run's iteration k is shown.
            let t = k as f64 * plan.step_time * speed / timeline.speed;
            for (i, expected) in plan.positions_at(k).into_iter().enumerate() {
                let shown = timeline.mover(i, t).position;
                assert!(
                    shown.distance(expected) < 1e-6,
                    "robot {i} at {k}: {shown} against {expected}"
                );
            }
        }
        let last = timeline.mover(0, 6.0);
        assert!(last.label.starts_with("robot 0: reached"), "{}", last.label);
    }

    #[test]
    fn robots_share_one_speed_and_follow_their_paths() {
        let scene = Scene::default_scene();
        let plans = plan_modes(&scene, &[FieldMode::Conventional, FieldMode::Vortex]);
        let timeline = Timeline::new(&plans, 6.0, None);
        let longest = timeline
            .tracks
            .iter()
            .map(Track::length)
            .fold(0.0, f64::max);
        assert!((timeline.speed - longest / (ARRIVAL_SHARE * 6.0)).abs() < 1e-9);
        for (i, plan) in plans.iter().enumerate() {
            assert_eq!(timeline.mover(i, 0.0).position, scene.start);
            let end = timeline.mover(i, 6.0);
            assert_eq!(end.position, *plan.path.last().unwrap());
            assert_eq!(end.trapped, plan.outcome == Outcome::Trapped);
            // One second in, each has gone `speed` along its own path.
            let one = timeline.mover(i, 1.0).position;
            let (expected, _) = timeline.tracks[i].at(timeline.speed);
            assert!(one.distance(expected) < 1e-9);
            assert!(one.distance(scene.start) <= timeline.speed + 1e-9);
        }
        let trapped = timeline.mover(0, 6.0);
        assert!(
            trapped.label.starts_with("conventional: trapped at step"),
            "{}",
            trapped.label
        );
        assert_eq!(*trapped.trail.last().unwrap(), trapped.position);
    }

    #[test]
    fn a_unicycle_faces_its_headings_and_turns_the_short_way_between_them() {
        let mut scene = Scene::default_scene();
        scene.robot.model = vortex_apf_model::scene::RobotModel::Unicycle;
        let plan = plan_modes(&scene, &[FieldMode::Vortex]).remove(0);
        let headings = &plan
            .timing
            .as_ref()
            .unwrap()
            .drive
            .as_ref()
            .unwrap()
            .headings;
        let timeline = Timeline::new(std::slice::from_ref(&plan), 6.0, None);
        assert_eq!(timeline.mover(0, 0.0).heading, Some(headings[0]));
        assert_eq!(timeline.mover(0, 6.0).heading, headings.last().copied());
        let point = Timeline::new(
            &plan_modes(&Scene::default_scene(), &[FieldMode::Vortex]),
            6.0,
            None,
        );
        assert_eq!(point.mover(0, 1.0).heading, None);
        assert_eq!(point.mover(0, 1.0).radius, None);
        // A point robot with a body is drawn to scale, facing the way it steps.
        let wide = Timeline::new(
            &plan_modes(&Scene::default_scene(), &[FieldMode::Vortex]),
            6.0,
            Some(4.0),
        );
        let (mover, track) = (wide.mover(0, 0.0), &wide.tracks[0]);
        assert_eq!(mover.radius, Some(4.0));
        let first_step = (track.path[1] - track.path[0]).to_angle();
        assert!((mover.heading.unwrap() - first_step).abs() < 1e-12);
        // Across ±π, halfway from just below π to just above −π is π itself.
        let track = Track {
            headings: Some(vec![3.0, -3.0]),
            ..points_track(vec![DVec2::ZERO, DVec2::X], vec![0.0, 1.0])
        };
        let halfway = track.heading_at(0.5).unwrap();
        assert!((halfway.rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI).abs() < 1e-12);
    }

    fn points_track(path: Vec<DVec2>, arc: Vec<f64>) -> Track {
        Track {
            name: "t".into(),
            color: [1.0; 4],
            outcome: Outcome::Reached,
            ending: "reached",
            path,
            arc,
            headings: None,
            radius: None,
        }
    }

    #[test]
    fn points_along_a_path_are_measured_by_length() {
        let track = points_track(
            vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 3.0)],
            vec![0.0, 1.0, 4.0],
        );
        assert_eq!(track.at(0.5), (DVec2::new(0.5, 0.0), 0));
        assert_eq!(track.at(2.5), (DVec2::new(1.0, 1.5), 1));
        assert_eq!(track.at(9.0), (DVec2::new(1.0, 3.0), 2));
        assert_eq!(
            track.stretch(0.5, 2.5),
            vec![
                DVec2::new(0.5, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 1.5)
            ]
        );
    }
}
