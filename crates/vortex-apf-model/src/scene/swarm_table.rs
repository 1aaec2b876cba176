//! The scene file's `[swarm]` table as it is written, and the checks that turn it into a
//! [`SwarmSpec`]:
//!
//! ```toml
//! [swarm]
//! count = 1000
//! start = [0.0, 0.0, 100.0, 100.0]   # x0, y0, x1, y1
//! goal = "opposite"                  # or "mirror-x", "mirror-y", or a region [x0, y0, x1, y1]
//! seed = 7                           # optional, 0 when left out
//! ```

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::{Bounds, GoalRule, SwarmSpec};

/// `[swarm]` as read from a scene file, before any check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmTable {
    /// Signed, so a negative count is refused by [`SwarmTable::validate`] with the key's name.
    pub count: i64,
    pub start: [f64; 4],
    pub goal: GoalValue,
    #[serde(default)]
    pub seed: u64,
}

/// `swarm.goal`: a rule's name or a region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum GoalValue {
    Named(String),
    Region([f64; 4]),
}

/// The names `swarm.goal` takes, with the rule each stands for.
const GOAL_NAMES: [(&str, GoalRule); 3] = [
    ("opposite", GoalRule::Opposite),
    ("mirror-x", GoalRule::MirrorX),
    ("mirror-y", GoalRule::MirrorY),
];

impl SwarmTable {
    /// The spec the table describes, or the first problem as `swarm.KEY: what is wrong`.
    /// Whether the robots fit their regions depends on their radius, so
    /// [`SwarmSpec::generate`] checks that.
    pub fn validate(&self) -> Result<SwarmSpec, String> {
        if self.count < 1 {
            return Err(format!(
                "swarm.count: must be at least 1, got {}",
                self.count
            ));
        }
        let start = region("swarm.start", self.start)?;
        let goal = match &self.goal {
            GoalValue::Region(r) => GoalRule::Region(region("swarm.goal", *r)?),
            GoalValue::Named(name) => GOAL_NAMES
                .iter()
                .find(|(n, _)| n == name)
                .map(|&(_, rule)| rule)
                .ok_or_else(|| {
                    format!(
                        "swarm.goal: unknown rule `{name}` (expected \"opposite\", \"mirror-x\", \
                         \"mirror-y\" or a region [x0, y0, x1, y1])"
                    )
                })?,
        };
        Ok(SwarmSpec {
            count: self.count as usize,
            start,
            goal,
            seed: self.seed,
        })
    }
}

/// `[x0, y0, x1, y1]` as a box with x0 < x1 and y0 < y1, every number finite.
fn region(key: &str, [x0, y0, x1, y1]: [f64; 4]) -> Result<Bounds, String> {
    if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
        return Err(format!(
            "{key}: must be four finite numbers (not nan or inf)"
        ));
    }
    if x0 >= x1 || y0 >= y1 {
        return Err(format!(
            "{key}: [{x0}, {y0}, {x1}, {y1}] is empty; write [x0, y0, x1, y1] with x0 < x1 and y0 < y1"
        ));
    }
    Ok(Bounds {
        min: DVec2::new(x0, y0),
        max: DVec2::new(x1, y1),
    })
}
