//! The crowd study's runs in a shard file (`crowd --shard`): one record per scene and variant,
//! every number at full precision so that the merged crowd.csv, crowd-summary.json and crowd.md
//! are the unsharded run's to the last byte.

use serde::{Deserialize, Serialize};

use super::{fail, float, MergeError, Results, ShardFile, Study};
use crate::crowd::{CrowdConfig, CrowdRun, CrowdVariant, Kind};
use crate::shard::Shard;
use std::path::Path;

/// The inputs that make a crowd study what it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrowdStudy {
    pub kinds: Vec<String>,
    pub counts: Vec<usize>,
    pub seeds: usize,
    pub seed: u64,
    pub variants: Vec<String>,
}

impl CrowdStudy {
    pub fn new(cfg: &CrowdConfig) -> CrowdStudy {
        CrowdStudy {
            kinds: cfg.kinds.iter().map(|k| k.name().to_string()).collect(),
            counts: cfg.counts.clone(),
            seeds: cfg.seeds,
            seed: cfg.seed,
            variants: cfg.variants.iter().map(|v| v.label()).collect(),
        }
    }

    /// The study this describes (as the shard `path` records it).
    pub(super) fn config(&self, path: &Path) -> Result<CrowdConfig, MergeError> {
        let kinds = self
            .kinds
            .iter()
            .map(|k| Kind::parse(k).map_err(|e| fail(path, e)))
            .collect::<Result<_, _>>()?;
        let variants = self
            .variants
            .iter()
            .map(|v| CrowdVariant::parse(v).map_err(|e| fail(path, e)))
            .collect::<Result<_, _>>()?;
        Ok(CrowdConfig {
            kinds,
            counts: self.counts.clone(),
            seeds: self.seeds,
            seed: self.seed,
            variants,
        })
    }
}

/// A crowd study's run of one scene with one variant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct CrowdRecord {
    pub(super) scene: usize,
    kind: String,
    robots: usize,
    scene_seed: u64,
    variant: String,
    outcomes: [usize; 5],
    iterations: usize,
    #[serde(with = "float::option")]
    makespan_ratio: Option<f64>,
    #[serde(with = "float::option")]
    length_ratio: Option<f64>,
    #[serde(with = "float::option")]
    least_separation: Option<f64>,
}

impl CrowdRecord {
    fn new(r: &CrowdRun) -> CrowdRecord {
        CrowdRecord {
            scene: r.item,
            kind: r.kind.name().to_string(),
            robots: r.robots,
            scene_seed: r.scene_seed,
            variant: r.variant.label(),
            outcomes: r.outcomes,
            iterations: r.iterations,
            makespan_ratio: r.makespan_ratio,
            length_ratio: r.length_ratio,
            least_separation: r.least_separation,
        }
    }

    /// The run this record holds (read from the shard `path`).
    pub(super) fn run(&self, path: &Path) -> Result<CrowdRun, MergeError> {
        Ok(CrowdRun {
            item: self.scene,
            kind: Kind::parse(&self.kind).map_err(|e| fail(path, e))?,
            robots: self.robots,
            scene_seed: self.scene_seed,
            variant: CrowdVariant::parse(&self.variant).map_err(|e| fail(path, e))?,
            outcomes: self.outcomes,
            iterations: self.iterations,
            makespan_ratio: self.makespan_ratio,
            length_ratio: self.length_ratio,
            least_separation: self.least_separation,
        })
    }
}

impl ShardFile {
    /// Shard `shard` of the crowd study `cfg`, with its runs from
    /// [`crowd::run_crowd`](crate::crowd::run_crowd).
    pub fn crowd(cfg: &CrowdConfig, shard: Shard, runs: &[CrowdRun]) -> ShardFile {
        let records = runs.iter().map(CrowdRecord::new).collect();
        ShardFile::new(
            Study::Crowd(CrowdStudy::new(cfg)),
            shard,
            Results::Crowd(records),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_survives_the_file_to_the_last_bit() {
        let run = CrowdRun {
            item: 3,
            kind: Kind::SwapObstacles,
            robots: 8,
            scene_seed: u64::MAX,
            variant: CrowdVariant::VelocityAware,
            outcomes: [1, 2, 0, 5, 0],
            iterations: 99,
            makespan_ratio: None,
            length_ratio: Some(1.0 / 3.0),
            least_separation: Some(-0.1 - 0.2),
        };
        let text = serde_json::to_string(&CrowdRecord::new(&run)).unwrap();
        let back: CrowdRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(back.run(Path::new("x")).unwrap(), run);
    }
}
