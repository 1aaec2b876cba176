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

mod inputs;
mod json;
mod output;
mod summary;

pub use inputs::{InputError, MovingaiInputs};
pub use json::summary_json;
pub use output::{bucket_table, runs_csv, summary_markdown, variant_table};
pub use summary::{summarise, AstarSummary, Summary, Tally, VariantSummary};

use crate::shard::Shard;
use crate::sweep::Variant;
use vortex_apf_model::map::astar::shortest_path;
use vortex_apf_model::map::movingai::Scenario;
use vortex_apf_model::map::OccupancyGrid;
use vortex_apf_model::planner::{plan, Outcome};
use vortex_apf_model::scene::Scene;

/// How close our A* length must come to a scenario's optimal length to count as a match.
pub const MATCH_TOLERANCE: f64 = 1e-3;

/// A request the study cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BenchmarkError {
    #[error("the scene has no map to plan the scenarios on")]
    NoMap,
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
    /// Wall-clock seconds the plan took (a guided plan's search for its guide included); 0 for
    /// a run merged from shards, whose files keep no times. Never written to the study's files,
    /// which stay the same from run to run.
    pub seconds: f64,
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
                variant.apply_to(&mut scene);
                let started = std::time::Instant::now();
                let r = plan(&scene);
                let seconds = started.elapsed().as_secs_f64();
                Run {
                    variant,
                    outcome: r.outcome,
                    iterations: r.iterations,
                    path_length: r.path_length,
                    distance_to_goal: r.distance_to_goal,
                    map_clearance: r.map_clearance,
                    seconds,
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

/// Each variant's mean wall-clock time per plan, in milliseconds, in the order of `variants`
/// (the runs' own order in every scenario).
pub fn mean_plan_ms(results: &[ScenarioResult], variants: usize) -> Vec<f64> {
    (0..variants)
        .map(|k| {
            let total: f64 = results.iter().map(|r| r.runs[k].seconds).sum();
            1e3 * total / results.len().max(1) as f64
        })
        .collect()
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
        let variants = Variant::STUDY.to_vec();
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
            1 + 2 * Variant::STUDY.len()
        );
        let json: serde_json::Value = serde_json::from_str(&summary_json(&summary, None)).unwrap();
        assert_eq!(json["astar_matched"], 2);
        assert!(json["modes"]["vortex-auto"]["outcomes"]["reached"].is_number());
        assert!(summary_markdown(&summary).contains("| hybrid-auto |"));
    }
}
