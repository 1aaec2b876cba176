//! The studies' output files with their charts: what `sweep`, `movingai` and `merge` write to an
//! output folder, built in one place so that a run in one process and a run merged from shards
//! write the same bytes. The numbers come from the study crate; this module adds the chart of
//! success that `success.png` draws.

use vortex_apf_render::figure::LineChart;
use vortex_apf_study::benchmark::{self, ScenarioResult, Summary};
use vortex_apf_study::shard_file::Merged;
use vortex_apf_study::sweep::{self, Cell, Run, SweepConfig};

/// What a study writes to its output folder.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFiles {
    pub runs_csv: String,
    pub summary_md: String,
    /// Drawn to `success.png` where there is a GPU adapter to draw it.
    pub chart: LineChart,
}

/// The sweep's output files for `runs`, the runs of every scene of the study in order.
pub fn sweep_files(cfg: &SweepConfig, runs: &[Run]) -> StudyFiles {
    let cells = sweep::summarise(cfg, runs);
    StudyFiles {
        runs_csv: sweep::runs_csv(cfg, runs),
        summary_md: sweep::summary_markdown(cfg, &cells),
        chart: sweep_chart(cfg, &cells),
    }
}

/// The Moving AI study's output files (as `--out-dir` writes them) for `results`, every
/// scenario of the study in file order, summarised as `summary`.
pub fn movingai_files(summary: &Summary, results: &[ScenarioResult]) -> StudyFiles {
    StudyFiles {
        runs_csv: benchmark::runs_csv(results),
        summary_md: benchmark::summary_markdown(summary),
        chart: movingai_chart(summary),
    }
}

/// The files the unsharded run of a merged study writes.
pub fn merged_files(merged: &Merged) -> StudyFiles {
    match merged {
        Merged::Sweep { cfg, runs } => sweep_files(cfg, runs),
        Merged::Movingai { summary, results } => movingai_files(summary, results),
    }
}

/// Success rate (%) against obstacle count, one series per variant.
pub fn sweep_chart(cfg: &SweepConfig, cells: &[Cell]) -> LineChart {
    let series = cfg
        .variants
        .iter()
        .map(|&variant| {
            let points = cells
                .iter()
                .filter(|c| c.variant == variant && c.solvable > 0)
                .map(|c| (c.obstacles as f64, 100.0 * c.success_rate()))
                .collect();
            (variant.label(), points)
        })
        .collect();
    LineChart {
        title: format!(
            "Success rate, {} scenes per count{}",
            cfg.scenes,
            if cfg.aligned { ", SAROG-aligned" } else { "" }
        ),
        x_label: "obstacles".into(),
        y_label: "reached the goal (%)".into(),
        series,
        y_range: Some((0.0, 100.0)),
    }
}

/// Reached share (%) against bucket, one series per variant.
pub fn movingai_chart(summary: &Summary) -> LineChart {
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
