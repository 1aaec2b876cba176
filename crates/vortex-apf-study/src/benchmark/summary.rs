//! The study summarised: each variant's outcomes and median length ratio over all scenarios and
//! per bucket, and how often our A* found and matched the file's optimal length.

use super::{Run, ScenarioResult};
use crate::stats::median;
use crate::sweep::Variant;
use vortex_apf_model::planner::Outcome;

/// Outcomes of one variant over a group of scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    pub scenarios: usize,
    /// Runs per outcome, in [`Outcome::ALL`] order.
    pub counts: [usize; Outcome::ALL.len()],
    /// Median length ratio over the reached runs, `None` when none reached.
    pub median_length_ratio: Option<f64>,
}

impl Tally {
    fn of<'a>(results: impl Iterator<Item = (&'a ScenarioResult, &'a Run)>) -> Tally {
        let mut counts = [0; Outcome::ALL.len()];
        let mut ratios = Vec::new();
        let mut scenarios = 0;
        for (result, run) in results {
            scenarios += 1;
            let k = Outcome::ALL
                .iter()
                .position(|&o| o == run.outcome)
                .expect("every outcome is listed in Outcome::ALL");
            counts[k] += 1;
            ratios.extend(result.length_ratio(run));
        }
        Tally {
            scenarios,
            counts,
            median_length_ratio: median(ratios),
        }
    }

    pub fn count(&self, outcome: Outcome) -> usize {
        let k = Outcome::ALL.iter().position(|&o| o == outcome).unwrap();
        self.counts[k]
    }

    /// The share of the group's scenarios that ended in `outcome` (0 for an empty group).
    pub fn share(&self, outcome: Outcome) -> f64 {
        if self.scenarios == 0 {
            0.0
        } else {
            self.count(outcome) as f64 / self.scenarios as f64
        }
    }

    pub fn reached(&self) -> f64 {
        self.share(Outcome::Reached)
    }
}

/// One variant's results, over all scenarios and per bucket.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantSummary {
    pub variant: Variant,
    pub all: Tally,
    /// Each bucket present, in increasing order.
    pub buckets: Vec<(u32, Tally)>,
}

/// Our A*'s results: how often it found a path and matched the file.
#[derive(Debug, Clone, PartialEq)]
pub struct AstarSummary {
    pub found: usize,
    pub matched: usize,
    /// Median of our A* length over the file's optimal length.
    pub median_length_ratio: Option<f64>,
}

/// The whole study, ready to print.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The map and scenario files as the user named them.
    pub map: String,
    pub scen: String,
    pub scenarios: usize,
    pub astar: AstarSummary,
    pub variants: Vec<VariantSummary>,
}

impl Summary {
    /// The buckets present, in increasing order.
    pub fn buckets(&self) -> Vec<u32> {
        self.variants
            .first()
            .map(|v| v.buckets.iter().map(|(b, _)| *b).collect())
            .unwrap_or_default()
    }
}

/// Summarises the runs of [`run_benchmark`](super::run_benchmark) for `variants` (the same
/// list, in the same order).
pub fn summarise(
    map: &str,
    scen: &str,
    results: &[ScenarioResult],
    variants: &[Variant],
) -> Summary {
    let mut buckets: Vec<u32> = results.iter().map(|r| r.scenario.bucket).collect();
    buckets.sort_unstable();
    buckets.dedup();
    let runs_of = |k: usize| results.iter().map(move |r| (r, &r.runs[k]));
    let variants = variants
        .iter()
        .enumerate()
        .map(|(k, &variant)| VariantSummary {
            variant,
            all: Tally::of(runs_of(k)),
            buckets: buckets
                .iter()
                .map(|&b| {
                    (
                        b,
                        Tally::of(runs_of(k).filter(|(r, _)| r.scenario.bucket == b)),
                    )
                })
                .collect(),
        })
        .collect();
    Summary {
        map: map.to_string(),
        scen: scen.to_string(),
        scenarios: results.len(),
        astar: AstarSummary {
            found: results.iter().filter(|r| r.astar_length.is_some()).count(),
            matched: results.iter().filter(|r| r.astar_matches()).count(),
            median_length_ratio: median(
                results
                    .iter()
                    .filter(|r| r.scenario.optimal_length > 0.0)
                    .filter_map(|r| r.astar_length.map(|a| a / r.scenario.optimal_length))
                    .collect(),
            ),
        },
        variants,
    }
}
