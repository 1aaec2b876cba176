//! The studies' output files with their charts: what `sweep`, `sweep --moving`, `movingai` and
//! `merge` write to an output folder, built in one place so that a run in one process and a run
//! merged from shards write the same bytes. The numbers come from the study crate; this module
//! adds the chart of success that `success.png` draws.

use vortex_apf_render::figure::LineChart;
use vortex_apf_study::benchmark::{self, ScenarioResult, Summary};
use vortex_apf_study::moving::{self, MovingConfig, MovingRun};
use vortex_apf_study::shard_file::Merged;
use vortex_apf_study::sweep::{self, Cell, Run, SweepConfig};

/// What a study writes to its output folder.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFiles {
    /// Each text file's name in the folder and its text, in the order they are written.
    pub texts: Vec<(&'static str, String)>,
    /// Drawn to `success.png` where there is a GPU adapter to draw it; the moving study has no
    /// chart (its table holds speeds against variants, with no axis of success to draw).
    pub chart: Option<LineChart>,
}

impl StudyFiles {
    /// The text of the file `name`, if the study writes one by that name.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.texts
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| text.as_str())
    }
}

/// The sweep's output files for `runs`, the runs of every scene of the study in order.
pub fn sweep_files(cfg: &SweepConfig, runs: &[Run]) -> StudyFiles {
    let cells = sweep::summarise(cfg, runs);
    StudyFiles {
        texts: vec![
            ("runs.csv", sweep::runs_csv(cfg, runs)),
            ("summary.md", sweep::summary_markdown(cfg, &cells)),
        ],
        chart: Some(sweep_chart(cfg, &cells)),
    }
}

/// The Moving AI study's output files (as `--out-dir` writes them) for `results`, every
/// scenario of the study in file order, summarised as `summary`.
pub fn movingai_files(summary: &Summary, results: &[ScenarioResult]) -> StudyFiles {
    StudyFiles {
        texts: vec![
            ("runs.csv", benchmark::runs_csv(results)),
            ("summary.md", benchmark::summary_markdown(summary)),
        ],
        chart: Some(movingai_chart(summary)),
    }
}

/// The moving-obstacle study's files for `runs`, the runs of every scene of the study in order:
/// moving.csv (every run) and moving.md (its table).
pub fn moving_files(cfg: &MovingConfig, runs: &[MovingRun]) -> StudyFiles {
    let cells = moving::summarise_moving(cfg, runs);
    StudyFiles {
        texts: vec![
            ("moving.csv", moving::moving_csv(cfg, runs)),
            ("moving.md", moving::moving_markdown(cfg, &cells)),
        ],
        chart: None,
    }
}

/// The files the unsharded run of a merged study writes.
pub fn merged_files(merged: &Merged) -> StudyFiles {
    match merged {
        Merged::Sweep { cfg, runs } => sweep_files(cfg, runs),
        Merged::Movingai { summary, results } => movingai_files(summary, results),
        Merged::Moving { cfg, runs } => moving_files(cfg, runs),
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
