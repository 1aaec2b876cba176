//! The moving-obstacle study's runs in a shard file (`sweep --moving --shard`): one record per
//! scene, speed and variant, every number at full precision so the merged moving.csv and
//! moving.md are the unsharded run's to the last byte. A `+velocity` twin's record says
//! `"velocity": true` beside its plain variant's label; a plain run's has no such field, so a
//! study without the velocity-aware term writes the files it wrote before there was one.

use serde::{Deserialize, Serialize};

use super::{float, Results, ShardFile, Study};
use crate::moving::{MovingConfig, MovingRun};
use crate::shard::Shard;
use crate::sweep::Variant;
use vortex_apf_model::planner::Outcome;

/// A moving study's run of one scene at one speed with one variant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct MovingRecord {
    pub(super) scene: usize,
    scene_seed: u64,
    obstacles: usize,
    speed: f64,
    pub(super) variant: String,
    /// Planned with the study's `k_v` (the `+velocity` twin).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    velocity: bool,
    outcome: Outcome,
    iterations: usize,
    #[serde(with = "float::option")]
    clearance: Option<f64>,
    #[serde(with = "float::option")]
    time_ratio: Option<f64>,
}

impl MovingRecord {
    fn new(r: &MovingRun) -> MovingRecord {
        MovingRecord {
            scene: r.scene,
            scene_seed: r.scene_seed,
            obstacles: r.obstacles,
            speed: r.speed,
            variant: r.variant.label(),
            velocity: r.velocity,
            outcome: r.outcome,
            iterations: r.iterations,
            clearance: r.clearance,
            time_ratio: r.time_ratio,
        }
    }

    /// The run this record holds, its variant label already read as `variant`.
    pub(super) fn run(&self, variant: Variant) -> MovingRun {
        MovingRun {
            scene: self.scene,
            scene_seed: self.scene_seed,
            obstacles: self.obstacles,
            speed: self.speed,
            variant,
            velocity: self.velocity,
            outcome: self.outcome,
            iterations: self.iterations,
            clearance: self.clearance,
            time_ratio: self.time_ratio,
        }
    }
}

impl ShardFile {
    /// Shard `shard` of the moving study `cfg`, with its runs from
    /// [`moving::run_moving`](crate::moving::run_moving).
    pub fn moving(cfg: &MovingConfig, shard: Shard, runs: &[MovingRun]) -> ShardFile {
        let records = runs.iter().map(MovingRecord::new).collect();
        ShardFile::new(Study::moving(cfg), shard, Results::Moving(records))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::scene::{Direction, FieldMode};

    #[test]
    fn a_run_survives_the_file_to_the_last_bit() {
        let run = MovingRun {
            scene: 4,
            scene_seed: u64::MAX,
            obstacles: 10,
            speed: 0.1 + 0.2,
            variant: Variant::plain(FieldMode::Vortex, Direction::Auto),
            velocity: false,
            outcome: Outcome::Collided,
            iterations: 17,
            clearance: Some(f64::INFINITY),
            time_ratio: Some(1.0 / 3.0),
        };
        let text = serde_json::to_string(&MovingRecord::new(&run)).unwrap();
        assert!(
            !text.contains("velocity"),
            "a plain run's record as before: {text}"
        );
        let back: MovingRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(back.run(run.variant), run);
        let twin = MovingRun {
            velocity: true,
            ..run.clone()
        };
        let text = serde_json::to_string(&MovingRecord::new(&twin)).unwrap();
        let back: MovingRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(back.run(twin.variant), twin);
        let none = MovingRun {
            clearance: None,
            time_ratio: None,
            ..run
        };
        let text = serde_json::to_string(&MovingRecord::new(&none)).unwrap();
        let back: MovingRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(back.run(none.variant), none);
    }
}
