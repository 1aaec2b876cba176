//! The rules for `[swarm]`: a swarm generated from a few keys, its robots repelling each
//! other alone. A scene with a swarm has neither `[[robots]]` nor a top-level start and goal,
//! and no obstacles or map: the swarm's step sums the other robots and nothing else.

use super::check::Check;
use super::{raw, Bounds, SceneError};
use super::{Direction, FieldMode, SwarmSpec, SwarmTable};

/// A scene's `[swarm]`: the table as written (so the file writes it back), what it describes,
/// and the robots' radius it was generated for.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSwarm {
    pub table: SwarmTable,
    pub spec: SwarmSpec,
    pub radius: f64,
}

impl Check<'_> {
    /// The scene's swarm, or `None` without `[swarm]`; for a swarm, fills in the top-level
    /// start and goal from its first robot, which is what figures of one robot show.
    pub fn swarm(
        &self,
        raw: &mut raw::Scene,
        bounds: &Bounds,
    ) -> Result<Option<SceneSwarm>, SceneError> {
        let Some(table) = raw.swarm.clone() else {
            return Ok(None);
        };
        let beside = [
            (
                raw.start.is_some() || raw.goal.is_some(),
                "the top-level start and goal",
            ),
            (!raw.robots.is_empty(), "[[robots]]"),
            (
                !raw.obstacles.is_empty(),
                "[[obstacles]]: a swarm's step sums the other robots alone",
            ),
            (
                raw.map.is_some(),
                "a [map]: a swarm's step sums the other robots alone",
            ),
        ];
        if let Some((_, what)) = beside.iter().find(|(given, _)| *given) {
            return Err(self.invalid("swarm", format!("cannot stand beside {what}")));
        }
        let invalid = |message: String| {
            let (key, rest) = message.split_once(": ").unwrap_or(("swarm", &message));
            self.invalid(key, rest.to_string())
        };
        let spec = table.validate().map_err(invalid)?;
        let radius = raw.robot.as_ref().and_then(|r| r.radius).unwrap_or(0.0);
        if !(radius.is_finite() && radius > 0.0) {
            return Err(self.invalid(
                "robot.radius",
                format!("a swarm's robots are discs: must be greater than 0, got {radius}"),
            ));
        }
        for (key, region) in [
            ("swarm.start", Some(spec.start)),
            ("swarm.goal", spec.goal_region()),
        ] {
            if region.is_some_and(|r| !(bounds.contains(r.min) && bounds.contains(r.max))) {
                return Err(self.invalid(key, "must lie inside the bounds".into()));
            }
        }
        let swarm = spec
            .generate(radius)
            .map_err(|e| self.invalid("swarm.count", e))?;
        raw.start = Some(swarm.positions[0].to_array());
        raw.goal = Some(swarm.goals[0].to_array());
        Ok(Some(SceneSwarm {
            table,
            spec,
            radius,
        }))
    }
}

/// Why a swarm cannot be stepped in `mode` turning `direction`, if it cannot: only the modes
/// whose field is a sum of per-robot terms step, and the vortex turn must be fixed, since `auto`
/// picks a side of each body's line to the goal and a swarm's bodies are other robots moving
/// every step.
pub fn swarm_field_problem(mode: FieldMode, direction: Direction) -> Option<String> {
    if !matches!(
        mode,
        FieldMode::Conventional | FieldMode::Vortex | FieldMode::Hybrid
    ) {
        return Some(format!(
            "field.mode = \"{mode}\" cannot step a swarm (use conventional, vortex or hybrid)"
        ));
    }
    (mode.has_vortex() && direction == Direction::Auto).then(|| {
        "field.direction = \"auto\" cannot step a swarm: the other robots move every step, so \
         there is no fixed side to turn to; use cw or ccw"
            .to_string()
    })
}
