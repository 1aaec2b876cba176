//! The rules for the keys that make a scene move: a body's `velocity` or `path` (with
//! `repeat`), the goal's `goal_velocity` or `goal_path` (with `goal_repeat`), the start `time`
//! and `planner.speed`.

use glam::DVec2;

use super::check::Check;
use super::{Motion, Repeat, SceneError, TimedPath, DEFAULT_SPEED};

/// The motion keys of one thing, as read: what `velocity`, `path` and `repeat` are called for
/// it, and their values.
pub(super) struct MotionKeys<'a> {
    pub velocity: (&'a str, Option<[f64; 2]>),
    pub path: (&'a str, Option<&'a [[f64; 3]]>),
    pub repeat: (&'a str, Option<Repeat>),
}

impl Check<'_> {
    /// A velocity (finite), or a path of at least two `[t, x, y]` points with strictly
    /// increasing times and a repeat rule, or neither: never both.
    pub fn motion(&self, keys: MotionKeys) -> Result<Motion, SceneError> {
        let (v_key, velocity) = keys.velocity;
        let (p_key, path) = keys.path;
        let (r_key, repeat) = keys.repeat;
        match (velocity, path) {
            (Some(_), Some(_)) => Err(self.invalid(
                p_key,
                format!("give either `{v_key}` or `{p_key}`, not both"),
            )),
            (Some(v), None) => {
                if repeat.is_some() {
                    return Err(self.invalid(r_key, format!("needs a `{p_key}` to repeat")));
                }
                self.finite(v_key, &v)?;
                Ok(Motion::Velocity(DVec2::from_array(v)))
            }
            (None, Some(points)) => self.path(p_key, points, repeat.unwrap_or_default()),
            (None, None) => match repeat {
                Some(_) => Err(self.invalid(r_key, format!("needs a `{p_key}` to repeat"))),
                None => Ok(Motion::Still),
            },
        }
    }

    fn path(&self, key: &str, points: &[[f64; 3]], repeat: Repeat) -> Result<Motion, SceneError> {
        if points.len() < 2 {
            return Err(self.invalid(
                key,
                format!("needs at least two points [t, x, y], got {}", points.len()),
            ));
        }
        for p in points {
            self.finite(key, p)?;
        }
        if let Some(w) = points.windows(2).find(|w| w[1][0] <= w[0][0]) {
            return Err(self.invalid(
                key,
                format!(
                    "times must strictly increase, but {} follows {}",
                    w[1][0], w[0][0]
                ),
            ));
        }
        Ok(Motion::Path(TimedPath {
            points: points
                .iter()
                .map(|&[t, x, y]| (t, DVec2::new(x, y)))
                .collect(),
            repeat,
        }))
    }

    /// `time`: the scene's start time, a finite number of seconds, 0 or more (default 0).
    pub fn start_time(&self, time: Option<f64>) -> Result<f64, SceneError> {
        let t = time.unwrap_or(0.0);
        self.finite("time", &[t])?;
        if t < 0.0 {
            return Err(self.invalid("time", format!("must be 0 or more, got {t}")));
        }
        Ok(t)
    }

    /// `planner.speed`: world units a second, greater than 0 (default 1).
    pub fn speed(&self, speed: Option<f64>) -> Result<f64, SceneError> {
        let v = speed.unwrap_or(DEFAULT_SPEED);
        self.positive("planner.speed", v)?;
        Ok(v)
    }
}

/// A motion as the file writes it: `velocity`, `path` and `repeat` (or their goal twins).
pub(super) type RawMotion = (Option<[f64; 2]>, Option<Vec<[f64; 3]>>, Option<Repeat>);

/// The keys a motion writes back as: its velocity, or its path and repeat rule (nothing for a
/// still thing, and no repeat when it is the default).
pub(super) fn raw_motion(motion: &Motion) -> RawMotion {
    match motion {
        Motion::Still => (None, None, None),
        Motion::Velocity(v) => (Some(v.to_array()), None, None),
        Motion::Path(path) => (
            None,
            Some(path.points.iter().map(|(t, p)| [*t, p.x, p.y]).collect()),
            (path.repeat != Repeat::default()).then_some(path.repeat),
        ),
    }
}
