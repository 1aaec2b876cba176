//! The planner study: many seeded random scenes, every mode and direction on each, compared
//! with an A* reference, summarised per obstacle count.

use crate::stats::median;
use std::fmt::Write as _;

use crate::shard::Shard;
use crate::study_robot::StudyRobot;
use vortex_apf_model::astar::{reference_length, AstarConfig};
use vortex_apf_model::planner::{plan, Outcome};
use vortex_apf_model::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf_model::rng::Rng;

/// One planner set-up the study compares: the model's `MODE[-DIRECTION][+ESCAPE]`.
pub use vortex_apf_model::scene::Variant;

#[derive(Debug, Clone, PartialEq)]
pub struct SweepConfig {
    /// Scenes generated for each obstacle count.
    pub scenes: usize,
    pub seed: u64,
    pub obstacle_counts: Vec<usize>,
    pub aligned: bool,
    pub shapes: Vec<ShapeKind>,
    /// The set-ups planned on every scene, in this order ([`Variant::STUDY`] by default).
    pub variants: Vec<Variant>,
    /// The robot in every scene: the point robot by default.
    pub robot: StudyRobot,
}

/// One scene planned with one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub scene: usize,
    pub scene_seed: u64,
    pub obstacles: usize,
    pub variant: Variant,
    pub outcome: Outcome,
    pub iterations: usize,
    pub path_length: f64,
    pub distance_to_goal: f64,
    /// `None` when A* found no path: the scene is unsolvable and left out of success rates.
    pub astar_length: Option<f64>,
    /// Smallest clearance to any obstacle along the path.
    pub min_clearance: f64,
    pub turning: f64,
}

impl Run {
    pub fn solvable(&self) -> bool {
        self.astar_length.is_some()
    }

    /// Path length over the A* reference, for reached runs. The last gap to the goal (at most
    /// the goal tolerance) is added so a straight run scores 1, not slightly less.
    pub fn length_ratio(&self) -> Option<f64> {
        let reference = self.astar_length?;
        (self.outcome == Outcome::Reached && reference > 0.0)
            .then(|| (self.path_length + self.distance_to_goal) / reference)
    }
}

/// The study's scenes, obstacle count major: the obstacle count of each.
pub(crate) fn scene_obstacle_counts(cfg: &SweepConfig) -> Vec<usize> {
    cfg.obstacle_counts
        .iter()
        .flat_map(|&count| std::iter::repeat_n(count, cfg.scenes))
        .collect()
}

/// Plans every scene of `shard` ([`Shard::WHOLE`] for the whole study) with every variant.
/// Scenes are drawn from generators seeded per scene (by its index in the whole study), and
/// results are collected in order, so the output depends neither on the thread count nor on how
/// the study is split. `progress` is called once per finished scene.
pub fn run_sweep(cfg: &SweepConfig, shard: Shard, progress: impl Fn() + Sync) -> Vec<Run> {
    let counts = scene_obstacle_counts(cfg);
    let scenes: Vec<usize> = shard.items(counts.len()).collect();
    vortex_apf_model::par::map_slice(&scenes, |&scene_index| {
        let count = counts[scene_index];
        let scene_seed = Rng::for_item(cfg.seed, scene_index as u64).next_u64();
        let spec = RandomSceneSpec::new(count, cfg.shapes.clone(), cfg.aligned);
        let mut scene = cfg.robot.put_in(spec.generate(&mut Rng::new(scene_seed)));
        let astar_length = reference_length(&scene, AstarConfig::default());
        // The navigation function takes sphere worlds only: a scene with a polygon has no
        // navigation run, and its summary counts the scenes it could plan.
        let applicable: Vec<Variant> = cfg
            .variants
            .iter()
            .copied()
            .filter(|v| scene.check_mode(v.mode, &scene.name).is_ok())
            .collect();
        let runs: Vec<Run> = applicable
            .into_iter()
            .map(|variant| {
                variant.apply_to(&mut scene);
                let r = plan(&scene);
                Run {
                    scene: scene_index,
                    scene_seed,
                    obstacles: count,
                    variant,
                    outcome: r.outcome,
                    iterations: r.iterations,
                    path_length: r.path_length,
                    distance_to_goal: r.distance_to_goal,
                    astar_length,
                    min_clearance: r
                        .min_clearance
                        .iter()
                        .copied()
                        .fold(f64::INFINITY, f64::min),
                    turning: r.turning,
                }
            })
            .collect();
        progress();
        runs
    })
    .into_iter()
    .flatten()
    .collect()
}

/// runs.csv: one row per scene and variant.
pub fn runs_csv(cfg: &SweepConfig, runs: &[Run]) -> String {
    let mut out = String::from(
        "seed,scene,scene_seed,obstacles,mode,direction,variant,solvable,outcome,iterations,path_length,astar_length,length_ratio,min_clearance,turning\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    for r in runs {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{:.6},{},{},{:.6},{:.6}",
            cfg.seed,
            r.scene,
            r.scene_seed,
            r.obstacles,
            r.variant.mode.name(),
            r.variant.direction.name(),
            r.variant.label(),
            r.solvable(),
            r.outcome.name(),
            r.iterations,
            r.path_length,
            opt(r.astar_length),
            opt(r.length_ratio()),
            r.min_clearance,
            r.turning,
        );
    }
    out
}

/// How many scenes the study plans: its items, as [`Shard`] splits them.
pub fn scene_count(cfg: &SweepConfig) -> usize {
    cfg.scenes * cfg.obstacle_counts.len()
}

/// Success statistics of one variant at one obstacle count, over solvable scenes only.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub obstacles: usize,
    pub variant: Variant,
    pub solvable: usize,
    pub unsolvable: usize,
    pub reached: usize,
    pub trapped: usize,
    pub collided: usize,
    pub iteration_limit: usize,
    pub unreachable: usize,
    pub median_ratio: Option<f64>,
    pub median_clearance: Option<f64>,
}

impl Cell {
    pub fn success_rate(&self) -> f64 {
        if self.solvable == 0 {
            0.0
        } else {
            self.reached as f64 / self.solvable as f64
        }
    }

    /// Wilson score interval at 95%: sensible even for rates of 0 or 1 and small counts.
    pub fn interval(&self) -> (f64, f64) {
        wilson_interval(self.reached, self.solvable)
    }
}

pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let n = trials as f64;
    let p = successes as f64 / n;
    let centre = p + z * z / (2.0 * n);
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    let scale = 1.0 + z * z / n;
    (
        ((centre - half) / scale).max(0.0),
        ((centre + half) / scale).min(1.0),
    )
}

/// The summary table's cells, obstacle count major, variants in the study's order.
pub fn summarise(cfg: &SweepConfig, runs: &[Run]) -> Vec<Cell> {
    let mut cells = Vec::new();
    for &obstacles in &cfg.obstacle_counts {
        for &variant in &cfg.variants {
            let group: Vec<&Run> = runs
                .iter()
                .filter(|r| r.obstacles == obstacles && r.variant == variant)
                .collect();
            let solvable: Vec<&Run> = group.iter().copied().filter(|r| r.solvable()).collect();
            let count = |o: Outcome| solvable.iter().filter(|r| r.outcome == o).count();
            cells.push(Cell {
                obstacles,
                variant,
                solvable: solvable.len(),
                unsolvable: group.len() - solvable.len(),
                reached: count(Outcome::Reached),
                trapped: count(Outcome::Trapped),
                collided: count(Outcome::Collided),
                iteration_limit: count(Outcome::IterationLimit),
                unreachable: count(Outcome::Unreachable),
                median_ratio: median(solvable.iter().filter_map(|r| r.length_ratio()).collect()),
                median_clearance: median(solvable.iter().map(|r| r.min_clearance).collect()),
            });
        }
    }
    cells
}

/// summary.md: one table per obstacle count.
pub fn summary_markdown(cfg: &SweepConfig, cells: &[Cell]) -> String {
    let shapes: Vec<&str> = cfg.shapes.iter().map(|s| s.name()).collect();
    let mut out = format!(
        "# Planner study\n\n{} scenes per obstacle count, seed {}, shapes {}{}.\n\
         Success rates count solvable scenes only (A* found a path); the interval is Wilson's 95%.\n\
         Length ratio: path length over the A* reference, for reached runs.\n",
        cfg.scenes,
        cfg.seed,
        shapes.join(", "),
        if cfg.aligned { ", one obstacle on the start–goal line (SAROG)" } else { "" },
    );
    let fmt = |v: Option<f64>| v.map(|x| format!("{x:.3}")).unwrap_or_else(|| "–".into());
    for &obstacles in &cfg.obstacle_counts {
        let rows: Vec<&Cell> = cells.iter().filter(|c| c.obstacles == obstacles).collect();
        let unsolvable = rows.first().map_or(0, |c| c.unsolvable);
        let _ = write!(
            out,
            "\n## {obstacles} obstacles\n\n{unsolvable} unsolvable scene(s) left out.\n\n\
             | variant | success | 95% interval | trapped | collided | iteration limit | unreachable | median length ratio | median clearance |\n\
             |---|---|---|---|---|---|---|---|---|\n"
        );
        for c in rows {
            let (lo, hi) = c.interval();
            let _ = writeln!(
                out,
                "| {} | {:.1}% ({}/{}) | {:.1}–{:.1}% | {} | {} | {} | {} | {} | {} |",
                c.variant.label(),
                100.0 * c.success_rate(),
                c.reached,
                c.solvable,
                100.0 * lo,
                100.0 * hi,
                c.trapped,
                c.collided,
                c.iteration_limit,
                c.unreachable,
                fmt(c.median_ratio),
                fmt(c.median_clearance),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_brackets_the_rate() {
        let (lo, hi) = wilson_interval(50, 100);
        assert!(lo < 0.5 && hi > 0.5 && (lo - 0.4038).abs() < 1e-3 && (hi - 0.5962).abs() < 1e-3);
        let (lo, hi) = wilson_interval(0, 10);
        assert_eq!(lo, 0.0);
        assert!(hi > 0.2 && hi < 0.35);
    }
}
