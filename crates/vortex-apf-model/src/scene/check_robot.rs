//! The rules for `[robot]`: a model, and for a unicycle positive limits (infinity is no limit),
//! a finite initial heading and a positive, finite control period.

use super::check::Check;
use super::robot::{DriveLimits, Robot};
use super::{raw, PlannerConfig, SceneError};

impl Check<'_> {
    /// The robot of `[robot]`, or the point robot without one.
    pub fn robot(
        &self,
        raw: Option<&raw::Robot>,
        planner: &PlannerConfig,
    ) -> Result<Robot, SceneError> {
        let mut robot = Robot::point(planner.speed, planner.step);
        let Some(r) = raw else {
            return Ok(robot);
        };
        robot.model = r.model;
        if let Some(radius) = r.radius {
            self.finite("robot.radius", &[radius])?;
            if radius < 0.0 {
                return Err(self.invalid(
                    "robot.radius",
                    format!("must not be negative, got {radius}"),
                ));
            }
            robot.radius = radius;
        }
        let d = &mut robot.drive;
        let limits = [
            ("robot.v_max", r.v_max, &mut d.v_max),
            ("robot.w_max", r.w_max, &mut d.w_max),
            ("robot.a_max", r.a_max, &mut d.a_max),
            ("robot.alpha_max", r.alpha_max, &mut d.alpha_max),
        ];
        for (key, given, limit) in limits {
            if let Some(value) = given {
                *limit = self.limit(key, value)?;
            }
        }
        if let Some(heading) = r.heading {
            self.finite("robot.heading", &[heading])?;
            d.heading = Some(heading);
        }
        if let Some(dt) = r.dt {
            self.positive("robot.dt", dt)?;
            d.dt = dt;
        }
        Ok(robot)
    }

    /// A limit: greater than 0, `inf` for none.
    fn limit(&self, key: &str, value: f64) -> Result<f64, SceneError> {
        if value > 0.0 {
            return Ok(value);
        }
        Err(self.invalid(
            key,
            format!("must be greater than 0 (inf for no limit), got {value}"),
        ))
    }
}

/// `[robot]` as written, or nothing for the point robot with no keys of its own.
pub(super) fn raw_robot(robot: &Robot, planner: &PlannerConfig) -> Option<raw::Robot> {
    let default = DriveLimits::unlimited(planner.speed, planner.step);
    if !robot.is_unicycle() && robot.drive == default && robot.radius == 0.0 {
        return None;
    }
    let d = &robot.drive;
    let given = |value: f64, default: f64| (value != default).then_some(value);
    Some(raw::Robot {
        radius: (robot.radius != 0.0).then_some(robot.radius),
        model: robot.model,
        v_max: given(d.v_max, default.v_max),
        w_max: given(d.w_max, default.w_max),
        a_max: given(d.a_max, default.a_max),
        alpha_max: given(d.alpha_max, default.alpha_max),
        heading: d.heading,
        dt: given(d.dt, default.dt),
    })
}
