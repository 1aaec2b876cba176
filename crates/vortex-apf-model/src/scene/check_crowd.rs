//! The rules for `[[robots]]`: each robot's start and goal inside the bounds and clear of every
//! body, a positive radius and speed, a mode that sums over bodies, no two robots overlapping
//! at their starts, and no goal a robot that stays there would block for another.

use glam::DVec2;

use super::check::Check;
use super::crowd::{Crowd, CrowdRobot, OnArrival};
use super::{raw, Bounds, FieldMode, Scene, SceneError};

impl Check<'_> {
    /// Refuses the top-level `start` or `goal` beside `[[robots]]`, and a robot's start or
    /// goal outside the bounds; else, for a scene with robots, fills in the top-level ones from
    /// the first robot, which is what figures of one robot show.
    pub fn crowd_endpoints(&self, raw: &mut raw::Scene, bounds: &Bounds) -> Result<(), SceneError> {
        let Some(first) = raw.robots.first() else {
            return Ok(());
        };
        if raw.start.is_some() || raw.goal.is_some() {
            let key = if raw.start.is_some() { "start" } else { "goal" };
            return Err(self.invalid(
                key,
                "a scene has either [[robots]] or the top-level start and goal, not both".into(),
            ));
        }
        for (i, r) in raw.robots.iter().enumerate() {
            self.crowd_point(&format!("robots[{i}].start"), r.start, bounds)?;
            self.crowd_point(&format!("robots[{i}].goal"), r.goal, bounds)?;
            if r.start == r.goal {
                let key = format!("robots[{i}].goal");
                return Err(self.invalid(&key, "must differ from its start".into()));
            }
        }
        raw.start = Some(first.start);
        raw.goal = Some(first.goal);
        Ok(())
    }

    /// The robots of `[[robots]]`, their defaults taken from `scene` (its robot radius, speed,
    /// mode and direction), or `None` for a scene without them.
    pub fn crowd(
        &self,
        raw: &[raw::CrowdRobot],
        scene: &Scene,
    ) -> Result<Option<Crowd>, SceneError> {
        if raw.is_empty() {
            return Ok(None);
        }
        let robots = raw
            .iter()
            .enumerate()
            .map(|(i, r)| self.crowd_robot(i, r, scene))
            .collect::<Result<Vec<_>, _>>()?;
        let crowd = Crowd { robots };
        self.crowd_apart(&crowd)?;
        self.goals_reachable(&crowd)?;
        Ok(Some(crowd))
    }

    fn crowd_robot(
        &self,
        i: usize,
        r: &raw::CrowdRobot,
        scene: &Scene,
    ) -> Result<CrowdRobot, SceneError> {
        let key = |k: &str| format!("robots[{i}].{k}");
        let robot = CrowdRobot {
            start: DVec2::from_array(r.start),
            goal: DVec2::from_array(r.goal),
            radius: r.radius.unwrap_or(scene.robot.radius),
            speed: r.speed.unwrap_or(scene.planner.speed),
            mode: r.mode.unwrap_or(scene.field.mode),
            direction: r.direction.unwrap_or(scene.field.direction),
            on_arrival: r.on_arrival.unwrap_or_default(),
        };
        self.crowd_radius(&key("radius"), robot.radius, scene)?;
        self.positive(&key("speed"), robot.speed)?;
        if matches!(robot.mode, FieldMode::Harmonic | FieldMode::Navigation) {
            return Err(self.invalid(
                &key("mode"),
                format!(
                    "mode `{}` is a whole-field potential that cannot add the other robots as \
                     moving bodies: use conventional, vortex, hybrid or ge-cui",
                    robot.mode
                ),
            ));
        }
        for (what, p) in [("start", robot.start), ("goal", robot.goal)] {
            self.crowd_point_clear(&key(what), p, robot.radius, scene)?;
        }
        Ok(robot)
    }

    fn crowd_point(&self, key: &str, p: [f64; 2], b: &Bounds) -> Result<(), SceneError> {
        self.finite(key, &p)?;
        if !b.contains(DVec2::from_array(p)) {
            let bounds = [b.min.x, b.min.y, b.max.x, b.max.y];
            return Err(self.invalid(key, format!("{p:?} lies outside the bounds {bounds:?}")));
        }
        Ok(())
    }

    /// A robot's radius: greater than 0 (robots are discs to each other), and in a map scene
    /// the map's own (`robot.radius`), because the map's cells are grown once, for that radius.
    fn crowd_radius(&self, key: &str, radius: f64, scene: &Scene) -> Result<(), SceneError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(self.invalid(
                key,
                format!(
                    "must be greater than 0 (robots are discs to each other; set it here or \
                     as robot.radius), got {radius}"
                ),
            ));
        }
        if scene.map.is_some() && radius != scene.robot.radius {
            return Err(self.invalid(
                key,
                format!(
                    "is {radius}, but in a scene with a [map] every robot has robot.radius ({}): \
                     the map's cells are grown once, by that radius",
                    scene.robot.radius
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a robot's start or goal within its radius of a body (at the scene's time).
    fn crowd_point_clear(
        &self,
        key: &str,
        p: DVec2,
        radius: f64,
        scene: &Scene,
    ) -> Result<(), SceneError> {
        let now = scene.at(scene.time);
        let inside = now.obstacles.iter().position(|o| {
            let body = o.shape.as_written(scene.robot.radius).grown(radius);
            crate::geometry::signed_distance(&body, p) < now.body_margin(o)
        });
        let on_map = now.map.as_ref().and_then(|m| m.bodies.component_at(p));
        let body = match (inside, on_map) {
            (Some(i), _) => format!("obstacles[{i}]"),
            (None, Some(c)) => format!("a blocked cell of the map (its obstacle {c})"),
            (None, None) => return Ok(()),
        };
        let message = format!(
            "{:?} lies within its radius ({radius}) of {body}",
            p.to_array()
        );
        Err(self.invalid(key, message))
    }

    /// Refuses two robots whose bodies overlap at their starts.
    fn crowd_apart(&self, crowd: &Crowd) -> Result<(), SceneError> {
        let robots = &crowd.robots;
        for j in 1..robots.len() {
            for i in 0..j {
                let gap = crowd.gap(i, j, robots[i].start, robots[j].start);
                if gap < 0.0 {
                    let apart = robots[i].start.distance(robots[j].start);
                    let radii = robots[i].radius + robots[j].radius;
                    return Err(self.invalid(
                        &format!("robots[{j}].start"),
                        format!(
                            "overlaps robots[{i}] at the start: their centres are {apart} \
                             apart, less than their radii's sum {radii}"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Refuses two robots whose bodies would overlap at their goals while one of them stays at
    /// its goal on arrival: whichever arrives second could never reach its own.
    fn goals_reachable(&self, crowd: &Crowd) -> Result<(), SceneError> {
        let robots = &crowd.robots;
        for j in 1..robots.len() {
            for i in 0..j {
                let (a, b) = (&robots[i], &robots[j]);
                let stays = a.on_arrival == OnArrival::Stay || b.on_arrival == OnArrival::Stay;
                if stays && crowd.gap(i, j, a.goal, b.goal) < 0.0 {
                    return Err(self.invalid(
                        &format!("robots[{j}].goal"),
                        format!(
                            "overlaps the goal of robots[{i}], and a robot stays at its goal \
                             (on_arrival = \"stay\"), so the second to arrive could never reach \
                             its own: move a goal, or set on_arrival = \"leave\" on both"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// `[[robots]]` as written, or none for a scene of one robot.
pub(super) fn raw_robots(scene: &Scene) -> Vec<raw::CrowdRobot> {
    let Some(crowd) = &scene.crowd else {
        return Vec::new();
    };
    let given = |value: f64, default: f64| (value != default).then_some(value);
    crowd
        .robots
        .iter()
        .map(|r| raw::CrowdRobot {
            start: r.start.to_array(),
            goal: r.goal.to_array(),
            radius: given(r.radius, scene.robot.radius),
            speed: given(r.speed, scene.planner.speed),
            mode: (r.mode != scene.field.mode).then_some(r.mode),
            direction: (r.direction != scene.field.direction).then_some(r.direction),
            on_arrival: (r.on_arrival != OnArrival::Stay).then_some(r.on_arrival),
        })
        .collect()
}
