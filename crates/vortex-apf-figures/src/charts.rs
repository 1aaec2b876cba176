//! The studies' output files with their charts: what `sweep`, `sweep --moving`, `movingai`,
//! `crowd` and `merge` write to an output folder, built in one place so that a run in one
//! process and a run merged from shards write the same bytes. The numbers come from the study
//! crate; this module adds the charts (`success.png`, `crowd.png`) and draws them.

use vortex_apf_gpu::GpuContext;
use vortex_apf_render::figure::{chart_draw_list, LineChart};
use vortex_apf_render::{render_draw_list, RenderError};
use vortex_apf_study::benchmark::{self, ScenarioResult, Summary};
use vortex_apf_study::crowd::summary::{self as crowd_summary, CrowdCell};
use vortex_apf_study::crowd::{CrowdConfig, CrowdRun, Kind};
use vortex_apf_study::moving::{self, MovingConfig, MovingRun};
use vortex_apf_study::shard_file::Merged;
use vortex_apf_study::sweep::{self, Cell, Run, SweepConfig};

/// What a study writes to its output folder.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFiles {
    /// Each text file's name in the folder and its text, in the order they are written.
    pub texts: Vec<(&'static str, String)>,
    /// Drawn where there is a GPU adapter to draw it; the moving study has no chart (its table
    /// holds speeds against variants, with no axis of success to draw).
    pub chart: Option<StudyChart>,
}

/// A study's picture: one line chart, or a grid of them, as one PNG file.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyChart {
    /// The file's name in the output folder.
    pub file: &'static str,
    /// The panels, row by row.
    pub panels: Vec<LineChart>,
    /// Panels in a row.
    pub columns: usize,
    /// Each panel's size in pixels.
    pub panel_size: (u32, u32),
}

impl StudyChart {
    /// One chart alone, drawn 1000×640 as `success.png`.
    pub fn success(chart: LineChart) -> StudyChart {
        StudyChart {
            file: "success.png",
            panels: vec![chart],
            columns: 1,
            panel_size: (1000, 640),
        }
    }

    /// Every panel drawn on one device and laid out in its grid.
    pub fn draw(&self) -> Result<image::RgbaImage, RenderError> {
        let (w, h) = self.panel_size;
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns);
        let ctx = GpuContext::headless()?;
        let mut sheet = image::RgbaImage::from_pixel(
            w * columns as u32,
            h * rows as u32,
            image::Rgba([255, 255, 255, 255]),
        );
        for (k, chart) in self.panels.iter().enumerate() {
            let panel = render_draw_list(&ctx, &chart_draw_list(chart, w, h)?)?;
            let (x, y) = ((k % columns) as u32 * w, (k / columns) as u32 * h);
            image::imageops::replace(&mut sheet, &panel, i64::from(x), i64::from(y));
        }
        Ok(sheet)
    }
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
        chart: Some(StudyChart::success(sweep_chart(cfg, &cells))),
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
        chart: Some(StudyChart::success(movingai_chart(summary))),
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
        Merged::Crowd { cfg, runs } => crowd_files(cfg, runs),
    }
}

/// The crowd study's files for `runs`, every scene's runs in the study's order: crowd.csv,
/// crowd-summary.json, crowd.md and the chart crowd.png.
pub fn crowd_files(cfg: &CrowdConfig, runs: &[CrowdRun]) -> StudyFiles {
    let cells = crowd_summary::summarise(cfg, runs);
    StudyFiles {
        texts: vec![
            ("crowd.csv", crowd_summary::crowd_csv(cfg, runs)),
            (
                "crowd-summary.json",
                crowd_summary::summary_json(cfg, &cells),
            ),
            ("crowd.md", crowd_summary::summary_markdown(cfg, &cells)),
        ],
        chart: Some(crowd_chart(cfg, &cells)),
    }
}

/// The crowd study's chart: per kind (a column each), the share of robots that arrived and the
/// makespan over the straight-line time (median over the scenes where all arrived) against
/// the robot count on a log2 axis, one line per variant.
pub fn crowd_chart(cfg: &CrowdConfig, cells: &[CrowdCell]) -> StudyChart {
    let panel = |kind: Kind, success: bool| {
        let series = cfg
            .variants
            .iter()
            .map(|&variant| {
                let points = cells
                    .iter()
                    .filter(|c| c.kind == kind && c.variant == variant)
                    .filter_map(|c| {
                        let x = (c.robots as f64).log2();
                        if success {
                            Some((x, 100.0 * c.success()))
                        } else {
                            c.makespan_ratio.map(|m| (x, m))
                        }
                    })
                    .collect();
                (variant.label(), points)
            })
            .collect();
        LineChart {
            title: format!(
                "{}: {}",
                kind.name(),
                if success {
                    "robots arrived"
                } else {
                    "makespan / straight line"
                }
            ),
            x_label: "log2 robots".into(),
            y_label: if success {
                "arrived (%)"
            } else {
                "makespan ratio (all arrived)"
            }
            .into(),
            series,
            y_range: success.then_some((0.0, 100.0)),
        }
    };
    let mut panels: Vec<LineChart> = cfg.kinds.iter().map(|&k| panel(k, true)).collect();
    panels.extend(cfg.kinds.iter().map(|&k| panel(k, false)));
    StudyChart {
        file: "crowd.png",
        panels,
        columns: cfg.kinds.len(),
        panel_size: (560, 400),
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
