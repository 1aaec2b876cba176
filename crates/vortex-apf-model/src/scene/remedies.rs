//! What a scene must be for the remedy modes: the navigation function is defined on sphere
//! worlds only (discs and points inside one world disc), so a scene with a polygon or a map is
//! refused for it, naming the first obstacle that is not a disc or a point.

use glam::DVec2;

use super::{Escape, FieldMode, Scene, SceneError, Shape};

/// The navigation function's exponent k when `gains.nav_k` is not given: the smallest whole k
/// for which `critical` finds the goal's minimum and no other on the built-in sphere scenes
/// (`sarog`, `near-goal`, `narrow-gap`), as the test `default_nav_k_leaves_one_minimum` checks.
pub const DEFAULT_NAV_K: f64 = 4.0;

impl Scene {
    /// Whether the scene can be evaluated in `mode`; the error names `source_name`, the first
    /// obstacle the mode cannot take and why. Every mode but `navigation` takes every still
    /// scene; a moving one is planned in the closed-form modes without an escape.
    pub fn check_mode(&self, mode: FieldMode, source_name: &str) -> Result<(), SceneError> {
        self.check_motion(mode, source_name)?;
        if mode == FieldMode::Navigation && self.crowd.is_some() {
            return Err(SceneError::Invalid {
                source_name: source_name.to_string(),
                key: "robots".into(),
                message: "mode `navigation` is a product over still bodies and cannot add the other robots: use conventional, vortex, hybrid or ge-cui"
                    .into(),
            });
        }
        if mode != FieldMode::Navigation {
            return Ok(());
        }
        let invalid = |key: String, message: &str| SceneError::Invalid {
            source_name: source_name.to_string(),
            key,
            message: format!("{message}: mode `navigation` is defined for discs and points only"),
        };
        if let Some(i) = self
            .obstacles
            .iter()
            .position(|o| matches!(o.shape, Shape::Polygon { .. }))
        {
            return Err(invalid(format!("obstacles[{i}]"), "is a polygon"));
        }
        if self.map.is_some() {
            let first = self.obstacles.len();
            return Err(invalid(
                "map".into(),
                &format!("its blocked cells (obstacle {first} on) are not discs or points"),
            ));
        }
        Ok(())
    }

    /// A moving scene is planned step by step in its snapshots: a solved field (harmonic) would
    /// need a solve every step, and the escapes plan in a still world. A unicycle is driven by
    /// the same loop, in time, and takes neither either.
    fn check_motion(&self, mode: FieldMode, source_name: &str) -> Result<(), SceneError> {
        let why = if self.moves() {
            "this one moves"
        } else if self.robot.is_unicycle() {
            "a unicycle (robot.model) is driven in time"
        } else if self.crowd.is_some() {
            "several robots ([[robots]]) are planned in time"
        } else {
            return Ok(());
        };
        let invalid = |key: &str, message: String| SceneError::Invalid {
            source_name: source_name.to_string(),
            key: key.to_string(),
            message,
        };
        if mode.is_solved() {
            return Err(invalid(
                "field.mode",
                format!("mode `{mode}` solves a still scene, and {why}: use a closed-form mode"),
            ));
        }
        if self.planner.escape != Escape::None {
            return Err(invalid(
                "planner.escape",
                format!(
                    "escape `{}` plans in a still scene, and {why}",
                    self.planner.escape
                ),
            ));
        }
        Ok(())
    }

    /// The navigation function's world disc (centre, radius): `field.world`, or else the circle
    /// through the bounds' corners, the smallest disc that holds the whole scene.
    pub fn navigation_world(&self) -> (DVec2, f64) {
        match self.field.world {
            Some([cx, cy, r]) => (DVec2::new(cx, cy), r),
            None => {
                let centre = (self.bounds.min + self.bounds.max) * 0.5;
                (centre, self.bounds.max.distance(centre))
            }
        }
    }
}
