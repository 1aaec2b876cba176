//! The crowd study's numbers per kind, robot count and variant, and the files it writes:
//! `crowd.csv` (one row per scene and variant), `crowd-summary.json` (the cells) and
//! `crowd.md` (their tables).
//!
//! crowd.csv's columns: `seed` (the study's), `kind`, `robots`, `scene` (its index in the
//! study), `scene_seed`, `variant`, the robots per outcome (`reached`, `collided`, `trapped`,
//! `deadlock`, `iteration_limit`), `success` (the share reached), `iterations`,
//! `makespan_ratio` (the last arrival over the straight-line time, the longest
//! |goal − start| / speed; empty unless every robot arrived), `length_ratio` (path over
//! straight line, the mean over the robots that arrived; empty if none) and
//! `least_separation` (the least surface distance between two robots at any instant).

use std::fmt::Write as _;

use serde::Serialize;
use vortex_apf_model::planner::RobotOutcome;

use super::{CrowdConfig, CrowdRun, CrowdVariant, Kind, VELOCITY_K_V};
use crate::stats::median;

/// One kind, robot count and variant over the study's seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct CrowdCell {
    pub kind: Kind,
    pub robots: usize,
    pub variant: CrowdVariant,
    /// Scenes run.
    pub runs: usize,
    /// Robots per outcome over every run, in the order of [`RobotOutcome::ALL`].
    pub outcomes: [usize; 5],
    /// Runs in which every robot arrived.
    pub all_arrived: usize,
    /// The median makespan ratio of those runs.
    pub makespan_ratio: Option<f64>,
    /// The mean length ratio of the robots that arrived, over every run.
    pub length_ratio: Option<f64>,
    /// The least separation of any run.
    pub least_separation: Option<f64>,
}

impl CrowdCell {
    pub fn count(&self, outcome: RobotOutcome) -> usize {
        let k = RobotOutcome::ALL.iter().position(|&o| o == outcome);
        self.outcomes[k.expect("ALL lists every outcome")]
    }

    /// The share of robots that arrived, over every run.
    pub fn success(&self) -> f64 {
        self.count(RobotOutcome::Reached) as f64 / (self.runs * self.robots).max(1) as f64
    }
}

/// The cells, kind major, then robot count, then variant in the study's order.
pub fn summarise(cfg: &CrowdConfig, runs: &[CrowdRun]) -> Vec<CrowdCell> {
    let mut cells = Vec::new();
    for &kind in &cfg.kinds {
        for &robots in &cfg.counts {
            for &variant in &cfg.variants {
                let these: Vec<&CrowdRun> = runs
                    .iter()
                    .filter(|r| r.kind == kind && r.robots == robots && r.variant == variant)
                    .collect();
                cells.push(cell(kind, robots, variant, &these));
            }
        }
    }
    cells
}

fn cell(kind: Kind, robots: usize, variant: CrowdVariant, runs: &[&CrowdRun]) -> CrowdCell {
    let mut outcomes = [0; 5];
    for r in runs {
        for (total, n) in outcomes.iter_mut().zip(r.outcomes) {
            *total += n;
        }
    }
    let makespans: Vec<f64> = runs.iter().filter_map(|r| r.makespan_ratio).collect();
    // Each run's mean weighted by its arrivals: the mean over every robot that arrived.
    let arrived = |r: &CrowdRun| r.count(RobotOutcome::Reached) as f64;
    let weight: f64 = runs
        .iter()
        .filter(|r| r.length_ratio.is_some())
        .map(|r| arrived(r))
        .sum();
    let length: f64 = runs
        .iter()
        .filter_map(|r| Some(r.length_ratio? * arrived(r)))
        .sum();
    CrowdCell {
        kind,
        robots,
        variant,
        runs: runs.len(),
        outcomes,
        all_arrived: makespans.len(),
        makespan_ratio: median(makespans),
        length_ratio: (weight > 0.0).then(|| length / weight),
        least_separation: runs
            .iter()
            .filter_map(|r| r.least_separation)
            .reduce(f64::min),
    }
}

/// crowd.csv: one row per scene and variant, in the study's order.
pub fn crowd_csv(cfg: &CrowdConfig, runs: &[CrowdRun]) -> String {
    let mut out = String::from(
        "seed,kind,robots,scene,scene_seed,variant,reached,collided,trapped,deadlock,iteration_limit,success,iterations,makespan_ratio,length_ratio,least_separation\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    for r in runs {
        let counts: Vec<String> = RobotOutcome::ALL
            .iter()
            .map(|&o| r.count(o).to_string())
            .collect();
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.6},{},{},{},{}",
            cfg.seed,
            r.kind.name(),
            r.robots,
            r.item,
            r.scene_seed,
            r.variant.label(),
            counts.join(","),
            r.success(),
            r.iterations,
            opt(r.makespan_ratio),
            opt(r.length_ratio),
            opt(r.least_separation),
        );
    }
    out
}

/// A cell as crowd-summary.json writes it.
#[derive(Serialize)]
struct CellJson {
    kind: &'static str,
    robots: usize,
    variant: String,
    runs: usize,
    success: f64,
    reached: usize,
    collided: usize,
    trapped: usize,
    deadlock: usize,
    iteration_limit: usize,
    all_arrived: usize,
    makespan_ratio: Option<f64>,
    length_ratio: Option<f64>,
    least_separation: Option<f64>,
}

#[derive(Serialize)]
struct SummaryJson {
    seed: u64,
    seeds: usize,
    kinds: Vec<&'static str>,
    counts: Vec<usize>,
    variants: Vec<String>,
    velocity_aware_k_v: f64,
    cells: Vec<CellJson>,
}

/// crowd-summary.json: the study's inputs and every cell.
pub fn summary_json(cfg: &CrowdConfig, cells: &[CrowdCell]) -> String {
    let summary = SummaryJson {
        seed: cfg.seed,
        seeds: cfg.seeds,
        kinds: cfg.kinds.iter().map(|k| k.name()).collect(),
        counts: cfg.counts.clone(),
        variants: cfg.variants.iter().map(|v| v.label()).collect(),
        velocity_aware_k_v: VELOCITY_K_V,
        cells: cells
            .iter()
            .map(|c| CellJson {
                kind: c.kind.name(),
                robots: c.robots,
                variant: c.variant.label(),
                runs: c.runs,
                success: c.success(),
                reached: c.count(RobotOutcome::Reached),
                collided: c.count(RobotOutcome::Collided),
                trapped: c.count(RobotOutcome::Trapped),
                deadlock: c.count(RobotOutcome::Deadlock),
                iteration_limit: c.count(RobotOutcome::IterationLimit),
                all_arrived: c.all_arrived,
                makespan_ratio: c.makespan_ratio,
                length_ratio: c.length_ratio,
                least_separation: c.least_separation,
            })
            .collect(),
    };
    let mut text = serde_json::to_string_pretty(&summary).expect("a summary serialises");
    text.push('\n');
    text
}

/// crowd.md: one table per kind.
pub fn summary_markdown(cfg: &CrowdConfig, cells: &[CrowdCell]) -> String {
    let mut out = format!(
        "# Crowd study\n\n{} scene(s) per kind and robot count, seed {}. Success: the share of \
         robots that reached their goals; collided, deadlock: robots, over every scene; \
         makespan: the last arrival over the straight-line time (median over the scenes where \
         every robot arrived, how many in brackets); length: path over straight line (mean over \
         the robots that arrived); separation: the least surface gap between two robots.\n",
        cfg.seeds, cfg.seed
    );
    let num = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.2}"));
    for &kind in &cfg.kinds {
        let _ = write!(
            out,
            "\n## {}\n\n| robots | variant | success | collided | deadlock | makespan | length | separation |\n\
             |---|---|---|---|---|---|---|---|\n",
            kind.name()
        );
        for c in cells.iter().filter(|c| c.kind == kind) {
            let _ = writeln!(
                out,
                "| {} | {} | {:.1}% | {} | {} | {} ({}) | {} | {} |",
                c.robots,
                c.variant.label(),
                100.0 * c.success(),
                c.count(RobotOutcome::Collided),
                c.count(RobotOutcome::Deadlock),
                num(c.makespan_ratio),
                c.all_arrived,
                num(c.length_ratio),
                num(c.least_separation),
            );
        }
    }
    out
}
