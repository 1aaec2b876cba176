//! The Moving AI benchmark study: every scenario of a `.scen` file planned on its map with each
//! planner variant of the planner study ([`Variant`]), from the start cell's centre to the goal
//! cell's centre, and measured against the file's optimal lengths, with our own grid A*
//! ([`vortex_apf_model::map::astar`], the benchmark's rules) as the check that we read the file right.
//! Benchmarks after N. Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2),
//! 2012.
//!
//! Results are summarised per variant and per bucket (a scenario's bucket is its optimal length
//! over 4, rounded down, in the published sets), as a CSV of every run, a Markdown summary, a
//! JSON object and a chart of success per bucket.

use std::fmt::Write as _;

use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::shard::Shard;
use crate::sweep::{StudyFiles, Variant};
use vortex_apf_model::map::astar::shortest_path;
use vortex_apf_model::map::movingai::Scenario;
use vortex_apf_model::map::OccupancyGrid;
use vortex_apf_model::planner::{plan, Outcome};
use vortex_apf_model::scene::Scene;
use vortex_apf_render::figure::LineChart;

/// How close our A* length must come to a scenario's optimal length to count as a match.
pub const MATCH_TOLERANCE: f64 = 1e-3;

/// A request the study cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BenchmarkError {
    #[error("the scene has no map to plan the scenarios on")]
    NoMap,
}

/// The variant called `name` (as [`Variant::label`] writes it), if there is one.
pub fn parse_variant(name: &str) -> Option<Variant> {
    Variant::ALL.into_iter().find(|v| v.label() == name)
}

/// The names [`parse_variant`] accepts, in [`Variant::ALL`] order.
pub fn variant_names() -> Vec<String> {
    Variant::ALL.iter().map(|v| v.label()).collect()
}

/// A scenario cell (x, y from the top, as `.scen` files give it) as a grid cell (i, j from the
/// bottom).
pub fn grid_cell(map: &OccupancyGrid, cell: (u32, u32)) -> (u32, u32) {
    (cell.0, map.height - 1 - cell.1)
}

/// `--set` assignments that put a map scene's start and goal on a scenario's cell centres.
pub fn endpoint_overrides(map: &OccupancyGrid, scenario: &Scenario) -> Vec<String> {
    let s = Scenario::centre(map, scenario.start);
    let g = Scenario::centre(map, scenario.goal);
    vec![
        format!("start=[{}, {}]", s.x, s.y),
        format!("goal=[{}, {}]", g.x, g.y),
    ]
}

/// One scenario planned with one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub variant: Variant,
    pub outcome: Outcome,
    pub iterations: usize,
    pub path_length: f64,
    pub distance_to_goal: f64,
    /// Smallest distance from the path to a blocked cell, when it came within ρ0 of one.
    pub map_clearance: Option<f64>,
}

/// One scenario: what the file says, what our A* found, and each variant's run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioResult {
    /// Position in the file, counting scenarios from 0.
    pub index: usize,
    pub scenario: Scenario,
    /// Our A*'s length, `None` when it found no path.
    pub astar_length: Option<f64>,
    /// In the order of the variants asked for.
    pub runs: Vec<Run>,
}

impl ScenarioResult {
    /// Whether our A* reproduces the file's optimal length within [`MATCH_TOLERANCE`] relative.
    pub fn astar_matches(&self) -> bool {
        let optimal = self.scenario.optimal_length;
        self.astar_length
            .is_some_and(|a| (a - optimal).abs() <= MATCH_TOLERANCE * optimal)
    }

    /// A run's path length over the optimal length, for reached runs. The last gap to the goal
    /// (at most the goal tolerance) is added, as the planner study does, so a run that starts
    /// within the tolerance scores its straight-line distance, not 0.
    pub fn length_ratio(&self, run: &Run) -> Option<f64> {
        let optimal = self.scenario.optimal_length;
        (run.outcome == Outcome::Reached && optimal > 0.0)
            .then(|| (run.path_length + run.distance_to_goal) / optimal)
    }
}

/// Plans every scenario of `shard` ([`Shard::WHOLE`] for all of them) on `scene`'s map with
/// every variant of `variants`, and runs our A* on each. `scene` gives the gains and the planner
/// settings; its start, goal, mode and direction are replaced per run. Scenarios run in parallel
/// and come back in file order, so the results depend neither on the thread count nor on how the
/// study is split. `progress` is called once per finished scenario.
pub fn run_benchmark(
    scene: &Scene,
    scenarios: &[Scenario],
    variants: &[Variant],
    shard: Shard,
    progress: impl Fn() + Sync,
) -> Result<Vec<ScenarioResult>, BenchmarkError> {
    let map = &scene.map.as_ref().ok_or(BenchmarkError::NoMap)?.bodies.grid;
    let indices: Vec<usize> = shard.items(scenarios.len()).collect();
    Ok(vortex_apf_model::par::map_slice(&indices, |&index| {
        let scenario = &scenarios[index];
        let astar_length = shortest_path(
            map,
            grid_cell(map, scenario.start),
            grid_cell(map, scenario.goal),
        )
        .map(|p| p.length() * map.resolution);
        let mut scene = scene.clone();
        scene.start = Scenario::centre(map, scenario.start);
        scene.goal = Scenario::centre(map, scenario.goal);
        let runs = variants
            .iter()
            .map(|&variant| {
                scene.field.mode = variant.mode;
                scene.field.direction = variant.direction;
                let r = plan(&scene);
                Run {
                    variant,
                    outcome: r.outcome,
                    iterations: r.iterations,
                    path_length: r.path_length,
                    distance_to_goal: r.distance_to_goal,
                    map_clearance: r.map_clearance,
                }
            })
            .collect();
        progress();
        ScenarioResult {
            index,
            scenario: scenario.clone(),
            astar_length,
            runs,
        }
    }))
}

/// Outcomes of one variant over a group of scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    pub scenarios: usize,
    /// Runs per outcome, in [`Outcome::ALL`] order.
    pub counts: [usize; 4],
    /// Median length ratio over the reached runs, `None` when none reached.
    pub median_length_ratio: Option<f64>,
}

impl Tally {
    fn of<'a>(results: impl Iterator<Item = (&'a ScenarioResult, &'a Run)>) -> Tally {
        let mut counts = [0; 4];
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

/// Summarises the runs of [`run_benchmark`] for `variants` (the same list, in the same order).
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

fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    Some(if values.len().is_multiple_of(2) {
        0.5 * (values[mid - 1] + values[mid])
    } else {
        values[mid]
    })
}

/// runs.csv: one row per scenario and variant, in file order.
pub fn runs_csv(results: &[ScenarioResult]) -> String {
    let mut out = String::from(
        "scenario,bucket,start_x,start_y,goal_x,goal_y,optimal_length,astar_length,variant,mode,direction,outcome,iterations,path_length,distance_to_goal,length_ratio,map_clearance\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    for r in results {
        let s = &r.scenario;
        for run in &r.runs {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{:.6},{},{},{},{},{},{},{:.6},{:.6},{},{}",
                r.index,
                s.bucket,
                s.start.0,
                s.start.1,
                s.goal.0,
                s.goal.1,
                s.optimal_length,
                opt(r.astar_length),
                run.variant.label(),
                run.variant.mode.name(),
                run.variant.direction.name(),
                run.outcome.name(),
                run.iterations,
                run.path_length,
                run.distance_to_goal,
                opt(r.length_ratio(run)),
                opt(run.map_clearance),
            );
        }
    }
    out
}

fn ratio_text(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3}")).unwrap_or_else(|| "–".into())
}

/// The per-variant table, in Markdown: reached and each outcome's share, and the median ratio.
pub fn variant_table(summary: &Summary) -> String {
    let mut out = String::from(
        "| variant | reached | trapped | collided | iteration limit | median length ratio |\n\
         |---|---|---|---|---|---|\n",
    );
    for v in &summary.variants {
        let t = &v.all;
        let pct = |o: Outcome| format!("{:.1}%", 100.0 * t.share(o));
        let _ = writeln!(
            out,
            "| {} | {} ({}/{}) | {} | {} | {} | {} |",
            v.variant.label(),
            pct(Outcome::Reached),
            t.count(Outcome::Reached),
            t.scenarios,
            pct(Outcome::Trapped),
            pct(Outcome::Collided),
            pct(Outcome::IterationLimit),
            ratio_text(t.median_length_ratio),
        );
    }
    let a = &summary.astar;
    let _ = writeln!(
        out,
        "| A* (octile, no corner cutting) | {:.1}% ({}/{}) | – | – | – | {} |",
        100.0 * share(a.found, summary.scenarios),
        a.found,
        summary.scenarios,
        ratio_text(a.median_length_ratio),
    );
    out
}

/// The per-bucket table, in Markdown: each variant's reached share and median ratio.
pub fn bucket_table(summary: &Summary) -> String {
    let mut out = String::from("| bucket | scenarios |");
    for v in &summary.variants {
        let _ = write!(out, " {} |", v.variant.label());
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(summary.variants.len()));
    out.push('\n');
    for (k, bucket) in summary.buckets().into_iter().enumerate() {
        let count = summary.variants[0].buckets[k].1.scenarios;
        let _ = write!(out, "| {bucket} | {count} |");
        for v in &summary.variants {
            let t = &v.buckets[k].1;
            let _ = write!(
                out,
                " {:.0}% ({}) |",
                100.0 * t.reached(),
                ratio_text(t.median_length_ratio)
            );
        }
        out.push('\n');
    }
    out
}

fn share(count: usize, total: usize) -> f64 {
    if total == 0 {
        0.0
    } else {
        count as f64 / total as f64
    }
}

/// summary.md: the study's inputs, the per-variant table and the per-bucket table.
pub fn summary_markdown(summary: &Summary) -> String {
    format!(
        "# Moving AI benchmark\n\n\
         Map `{}`, scenarios `{}`: {} scenario(s), each planned from the start cell's centre to \
         the goal cell's centre. Our A* (octile, diagonal √2, no corner cutting) matches the \
         file's optimal length within {} relative on {} of them.\n\n\
         Shares count every scenario. Length ratio: path length (plus the last gap to the goal) \
         over the file's optimal length, median over reached runs; an APF path is not held to \
         grid moves, so it can be shorter than the octile optimum.\n\n\
         ## Per variant\n\n{}\n## Per bucket\n\nReached share (median length ratio).\n\n{}",
        summary.map,
        summary.scen,
        summary.scenarios,
        MATCH_TOLERANCE,
        summary.astar.matched,
        variant_table(summary),
        bucket_table(summary),
    )
}

/// The study's output files (as `--out-dir` writes them) for `results`, every scenario of the
/// study in file order, summarised as `summary`.
pub fn study_files(summary: &Summary, results: &[ScenarioResult]) -> StudyFiles {
    StudyFiles {
        runs_csv: runs_csv(results),
        summary_md: summary_markdown(summary),
        chart: success_chart(summary),
    }
}

/// Reached share (%) against bucket, one series per variant.
pub fn success_chart(summary: &Summary) -> LineChart {
    let series = summary
        .variants
        .iter()
        .map(|v| {
            let points = v
                .buckets
                .iter()
                .filter(|(_, t)| t.scenarios > 0)
                .map(|(b, t)| (*b as f64, 100.0 * t.reached()))
                .collect();
            (v.variant.label(), points)
        })
        .collect();
    let name = summary.map.rsplit('/').next().unwrap_or(&summary.map);
    LineChart {
        title: format!(
            "Moving AI {name}: success per bucket, {} scenarios",
            summary.scenarios
        ),
        x_label: "bucket (optimal length / 4)".into(),
        y_label: "reached the goal (%)".into(),
        series,
        y_range: Some((0.0, 100.0)),
    }
}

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
/// `median_length_ratio` (null when none reached) and the same per bucket under `buckets`.
pub fn summary_json(summary: &Summary) -> String {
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
                .map(|v| {
                    let mode = ModeJson {
                        all: (&v.all).into(),
                        buckets: Ordered(v.buckets.iter().map(|(b, t)| (*b, t.into())).collect()),
                    };
                    (v.variant.label(), mode)
                })
                .collect(),
        ),
    };
    serde_json::to_string_pretty(&json).expect("the summary always serialises")
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::map::movingai::{parse_map, parse_scen};

    const MAP: &str = "type octile\nheight 5\nwidth 9\nmap\n.........\n.........\n....@....\n.........\n.........\n";

    fn scene(map_text: &str, first: &Scenario) -> Scene {
        // The map scene's own text, as `Scene::load` builds it for a `.map`, with its file served
        // from memory.
        struct One(String);
        impl vortex_apf_model::scene::MapFiles for One {
            fn read(&self, path: &str) -> Result<Vec<u8>, String> {
                (path == "t.map")
                    .then(|| self.0.clone().into_bytes())
                    .ok_or_else(|| format!("no {path}"))
            }
        }
        let grid = parse_map(map_text, "t.map").unwrap();
        let text = "[gains]\nk_a = 1.0\nk_r = 100.0\nrho0 = 2.0\n[planner]\nstep = 0.25\n\
                    goal_tolerance = 0.5\nmax_iterations = 400\n[map]\nfile = \"t.map\"\n";
        Scene::from_toml_with(
            text,
            "t",
            &endpoint_overrides(&grid, first),
            &One(map_text.into()),
        )
        .unwrap()
    }

    #[test]
    fn a_small_map_runs_every_variant_and_summarises() {
        let grid = parse_map(MAP, "t.map").unwrap();
        let scen =
            "version 1\n0\tt.map\t9\t5\t0\t2\t8\t2\t8.82843\n1\tt.map\t9\t5\t0\t0\t8\t4\t9.65685\n";
        let scenarios = parse_scen(scen, "t.scen", &grid).unwrap();
        let scene = scene(MAP, &scenarios[0]);
        let variants = Variant::ALL.to_vec();
        let results = run_benchmark(&scene, &scenarios, &variants, Shard::WHOLE, || {}).unwrap();
        assert_eq!(results.len(), 2);
        assert!(results.iter().all(ScenarioResult::astar_matches));
        let summary = summarise("t.map", "t.scen", &results, &variants);
        assert_eq!(summary.astar.matched, 2);
        assert_eq!(summary.buckets(), [0, 1]);
        for v in &summary.variants {
            let total: f64 = Outcome::ALL.iter().map(|&o| v.all.share(o)).sum();
            assert!((total - 1.0).abs() < 1e-12);
        }
        assert_eq!(
            runs_csv(&results).lines().count(),
            1 + 2 * Variant::ALL.len()
        );
        let json: serde_json::Value = serde_json::from_str(&summary_json(&summary)).unwrap();
        assert_eq!(json["astar_matched"], 2);
        assert!(json["modes"]["vortex-auto"]["outcomes"]["reached"].is_number());
        assert!(summary_markdown(&summary).contains("| hybrid-auto |"));
    }

    #[test]
    fn variant_names_round_trip() {
        for name in variant_names() {
            assert_eq!(parse_variant(&name).unwrap().label(), name);
        }
        assert_eq!(parse_variant("vortex"), None);
    }
}
