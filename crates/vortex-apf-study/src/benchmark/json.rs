//! The summary as one JSON object, its maps written in the study's order rather than sorted.

use serde::ser::{Serialize, SerializeMap, Serializer};

use super::{Summary, Tally};
use vortex_apf_model::planner::Outcome;

/// A map serialised in the order of its entries (serde_json's own map sorts its keys).
struct Ordered<K, V>(Vec<(K, V)>);

impl<K: Serialize, V: Serialize> Serialize for Ordered<K, V> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(serde::Serialize)]
struct TallyJson {
    scenarios: usize,
    reached: f64,
    outcomes: Ordered<&'static str, f64>,
    median_length_ratio: Option<f64>,
}

impl From<&Tally> for TallyJson {
    fn from(t: &Tally) -> TallyJson {
        TallyJson {
            scenarios: t.scenarios,
            reached: t.reached(),
            outcomes: Ordered(
                Outcome::ALL
                    .iter()
                    .map(|&o| (o.name(), t.share(o)))
                    .collect(),
            ),
            median_length_ratio: t.median_length_ratio,
        }
    }
}

#[derive(serde::Serialize)]
struct ModeJson {
    #[serde(flatten)]
    all: TallyJson,
    /// Mean wall-clock time per plan, when the runs were timed (not for merged shards).
    #[serde(skip_serializing_if = "Option::is_none")]
    mean_plan_ms: Option<f64>,
    buckets: Ordered<u32, TallyJson>,
}

#[derive(serde::Serialize)]
struct AstarJson {
    found: usize,
    matched: usize,
    median_length_ratio: Option<f64>,
}

#[derive(serde::Serialize)]
struct SummaryJson<'a> {
    map: &'a str,
    scen: &'a str,
    scenarios: usize,
    astar_matched: usize,
    astar: AstarJson,
    modes: Ordered<String, ModeJson>,
}

/// The summary as one JSON object: `map`, `scen`, `scenarios`, `astar_matched`, `astar`, and
/// `modes`, each variant by name with `reached`, `outcomes` (each outcome's share),
/// `median_length_ratio` (null when none reached), `mean_plan_ms` when `times` gives each
/// variant's (in the summary's order), and the same per bucket under `buckets`.
pub fn summary_json(summary: &Summary, times: Option<&[f64]>) -> String {
    let json = SummaryJson {
        map: &summary.map,
        scen: &summary.scen,
        scenarios: summary.scenarios,
        astar_matched: summary.astar.matched,
        astar: AstarJson {
            found: summary.astar.found,
            matched: summary.astar.matched,
            median_length_ratio: summary.astar.median_length_ratio,
        },
        modes: Ordered(
            summary
                .variants
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    let mode = ModeJson {
                        all: (&v.all).into(),
                        mean_plan_ms: times.map(|t| t[k]),
                        buckets: Ordered(v.buckets.iter().map(|(b, t)| (*b, t.into())).collect()),
                    };
                    (v.variant.label(), mode)
                })
                .collect(),
        ),
    };
    serde_json::to_string_pretty(&json).expect("the summary always serialises")
}
