//! `vortex-apf bench`: the field evaluators side by side on three fixed cases, after a warm-up,
//! median of several repetitions.
//!
//! The slow evaluators (CPU reference, GPU all-pairs) would take many minutes on the large
//! random cases on a 2-core machine, so each is timed on a centred band of the grid's rows sized
//! to a time budget and scaled to the whole grid; `measured_cells` says how many cells were
//! actually computed, so the extrapolation is never hidden.

use std::fmt;
use std::time::Instant;

use glam::DVec2;

use crate::gpu::{FieldPipeline, GpuContext, GpuError, Kernel};
use crate::grid::{Backend, FieldGrid, GridSpec};
use crate::rng::Rng;
use crate::scene::{Bounds, Obstacle, Scene, Shape};

/// Cell–obstacle pairs one timed run of a slow evaluator may cover (a few seconds at the
/// ~0.03–0.2 G pairs/s of a 2-core machine).
const PAIR_BUDGET: f64 = 1e8;

#[derive(Debug, Clone, serde::Serialize)]
pub struct Record {
    pub case: &'static str,
    pub evaluator: &'static str,
    /// Cells of the case's grid.
    pub cells: usize,
    pub obstacles: usize,
    /// Cells actually computed per repetition (fewer than `cells` when extrapolated).
    pub measured_cells: usize,
    /// Median seconds for the whole grid, read-back included.
    pub seconds: f64,
    /// GPU only: median seconds with the outputs left on the GPU.
    pub seconds_without_readback: Option<f64>,
    pub cells_per_second: f64,
    /// cells × obstacles / seconds: the all-pairs work rate (binning beats it by skipping pairs).
    pub pairs_per_second: f64,
    /// The adapter for GPU records, "cpu (N threads)" for the reference.
    pub device: String,
}

pub struct Case {
    pub name: &'static str,
    pub scene: Scene,
    pub spec: GridSpec,
}

/// The three cases of issue 3: the paper's scene at 2048², then 1,000 and 10,000 random point
/// obstacles at the same density (ρ0 = 50).
pub fn cases() -> Vec<Case> {
    let paper = Scene::default_scene();
    let random = |name, count, side: f64, size| {
        let scene = random_points(&paper, count, side, 0x5EED ^ count as u64);
        let spec = GridSpec::new(scene.bounds, size, size).expect("bench sizes are valid");
        Case { name, scene, spec }
    };
    vec![
        Case {
            name: "paper-2048",
            spec: GridSpec::new(paper.bounds, 2048, 2048).expect("bench sizes are valid"),
            scene: paper.clone(),
        },
        random("random-1k-2048", 1000, 400.0, 2048),
        random("random-10k-4096", 10_000, 1265.0, 4096),
    ]
}

/// The paper's gains and mode with `count` point obstacles spread uniformly over a square world.
fn random_points(base: &Scene, count: usize, side: f64, seed: u64) -> Scene {
    let mut rng = Rng::new(seed);
    let obstacles = (0..count)
        .map(|_| Obstacle {
            shape: Shape::Point {
                center: DVec2::new(rng.range(0.0, side), rng.range(0.0, side)),
            },
            rho0: 50.0,
            rho0_overridden: false,
        })
        .collect();
    Scene {
        name: format!("random-{count}"),
        bounds: Bounds {
            min: DVec2::ZERO,
            max: DVec2::splat(side),
        },
        start: DVec2::splat(0.1 * side),
        goal: DVec2::splat(0.9 * side),
        obstacles,
        ..base.clone()
    }
}

/// Times every evaluator the backend allows on every case. `Cpu` times the reference only;
/// `Auto` does too, after one warning, when no adapter can be had.
pub fn run(backend: Backend, repetitions: usize) -> Result<Vec<Record>, GpuError> {
    let gpu = match backend {
        Backend::Cpu => None,
        Backend::Gpu => Some(open_gpu()?),
        Backend::Auto => open_gpu()
            .map_err(|e| eprintln!("warning: {e}; timing the CPU reference only"))
            .ok(),
    };
    let repetitions = repetitions.max(1);
    let mut records = Vec::new();
    for case in cases() {
        if let Some((ctx, pipeline)) = &gpu {
            for (kernel, evaluator) in [
                (Kernel::Binned, "gpu-binned"),
                (Kernel::AllPairs, "gpu-all-pairs"),
            ] {
                let band = band(&case, kernel == Kernel::AllPairs);
                let with = median_seconds(repetitions, || {
                    pipeline.compute(ctx, &case.scene, band, kernel).map(drop)
                })?;
                let without = median_seconds(repetitions, || {
                    pipeline.compute_without_readback(ctx, &case.scene, band, kernel)
                })?;
                records.push(record(
                    &case,
                    evaluator,
                    band,
                    with,
                    Some(without),
                    &ctx.info.name,
                ));
            }
        }
        let band = band(&case, true);
        let seconds = median_seconds(repetitions, || {
            FieldGrid::cpu(&case.scene, band);
            Ok(())
        })?;
        let device = format!("cpu ({} threads)", rayon::current_num_threads());
        records.push(record(&case, "cpu", band, seconds, None, &device));
    }
    Ok(records)
}

fn open_gpu() -> Result<(GpuContext, FieldPipeline), GpuError> {
    let ctx = GpuContext::headless()?;
    let pipeline = FieldPipeline::new(&ctx);
    Ok((ctx, pipeline))
}

/// The whole grid, or for an evaluator that visits every obstacle from every cell, a centred
/// band of whole rows holding about [`PAIR_BUDGET`] pairs (the same cells, at the same places).
fn band(case: &Case, visits_every_obstacle: bool) -> GridSpec {
    let spec = case.spec;
    let pairs_per_row = spec.width as f64 * case.scene.obstacles.len().max(1) as f64;
    if !visits_every_obstacle || pairs_per_row * spec.height as f64 <= PAIR_BUDGET {
        return spec;
    }
    let rows = ((PAIR_BUDGET / pairs_per_row) as u32).clamp(1, spec.height);
    let row0 = (spec.height - rows) / 2;
    let dy = spec.cell_size().y;
    let bounds = Bounds {
        min: DVec2::new(spec.bounds.min.x, spec.bounds.min.y + row0 as f64 * dy),
        max: DVec2::new(
            spec.bounds.max.x,
            spec.bounds.min.y + (row0 + rows) as f64 * dy,
        ),
    };
    GridSpec {
        bounds,
        height: rows,
        ..spec
    }
}

/// One warm-up run, then the median of `repetitions` timed runs.
fn median_seconds(
    repetitions: usize,
    mut f: impl FnMut() -> Result<(), GpuError>,
) -> Result<f64, GpuError> {
    f()?;
    let mut times = Vec::with_capacity(repetitions);
    for _ in 0..repetitions {
        let t = Instant::now();
        f()?;
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

fn record(
    case: &Case,
    evaluator: &'static str,
    band: GridSpec,
    seconds: f64,
    without: Option<f64>,
    device: &str,
) -> Record {
    // Scale a band's time to the whole grid: every row costs about the same.
    let scale = case.spec.cells() as f64 / band.cells() as f64;
    let seconds = seconds * scale;
    let cells = case.spec.cells();
    let obstacles = case.scene.obstacles.len();
    Record {
        case: case.name,
        evaluator,
        cells,
        obstacles,
        measured_cells: band.cells(),
        seconds,
        seconds_without_readback: without.map(|s| s * scale),
        cells_per_second: cells as f64 / seconds,
        pairs_per_second: (cells * obstacles.max(1)) as f64 / seconds,
        device: device.to_string(),
    }
}

/// The records as an aligned table, one line each.
pub struct Table<'a>(pub &'a [Record]);

impl fmt::Display for Table<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<16} {:<14} {:>9} {:>9} {:>10} {:>10} {:>10} {:>10}  device",
            "case",
            "evaluator",
            "cells",
            "obstacles",
            "seconds",
            "no-readbk",
            "Mcells/s",
            "Gpairs/s"
        )?;
        for r in self.0 {
            let without = r
                .seconds_without_readback
                .map_or("-".to_string(), |s| format!("{s:.4}"));
            let extrapolated = if r.measured_cells < r.cells {
                " (extrapolated)"
            } else {
                ""
            };
            writeln!(
                f,
                "{:<16} {:<14} {:>9} {:>9} {:>10.4} {:>10} {:>10.1} {:>10.3}  {}{extrapolated}",
                r.case,
                r.evaluator,
                r.cells,
                r.obstacles,
                r.seconds,
                without,
                r.cells_per_second / 1e6,
                r.pairs_per_second / 1e9,
                r.device
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_have_the_sizes_and_densities_of_the_issue() {
        let cases = cases();
        let names: Vec<_> = cases.iter().map(|c| c.name).collect();
        assert_eq!(names, ["paper-2048", "random-1k-2048", "random-10k-4096"]);
        let density = |c: &Case| c.scene.obstacles.len() as f64 / c.scene.bounds.size().x.powi(2);
        assert!((density(&cases[1]) / density(&cases[2]) - 1.0).abs() < 0.01);
        assert_eq!(cases[2].spec.cells(), 4096 * 4096);
    }

    #[test]
    fn bands_are_whole_centred_rows_of_the_same_cells() {
        let case = &cases()[2];
        let b = band(case, true);
        assert!(b.cells() as f64 * case.scene.obstacles.len() as f64 <= PAIR_BUDGET);
        assert_eq!(b.width, case.spec.width);
        let row0 = (case.spec.height - b.height) / 2;
        assert!((b.y(0) - case.spec.y(row0)).abs() < 1e-9);
        assert_eq!(band(case, false), case.spec);
    }
}
