//! The benchmarks behind `vortex-apf bench`, as a library: the field evaluators side by side on
//! five fixed cases (the paper's scene, random points, two maps) and the basin map on the GPU
//! and with the CPU planner, after a warm-up, median of several repetitions ([`run`],
//! [`Table`]); swarms of 10³ to 10⁶ robots stepped on the GPU and on the CPU ([`swarm`]); and
//! the harmonic solve on a maze at several sizes ([`harmonic`]).
//!
//! It depends on the model and GPU crates: timing the kernels is its job, so it is the one study
//! that needs an adapter, and it stays apart from the GPU-free study crate.
//!
//! The slow evaluators (CPU reference, GPU all-pairs, the CPU planner's basin map) would take
//! many minutes on the large cases on a 2-core machine, so each is timed on a centred band of
//! the grid's rows sized to a work budget and scaled to the whole grid; `measured_cells` says
//! how many cells were actually computed, and the table marks such lines "(extrapolated)", so
//! the extrapolation is never hidden.

pub mod harmonic;
pub mod swarm;

use std::fmt;
use std::time::Instant;

use glam::DVec2;

use std::sync::Arc;
use vortex_apf_gpu::evaluator::{Evaluator, GpuKernels};
use vortex_apf_gpu::{GpuError, Kernel};
use vortex_apf_model::basins::basins_cpu;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::rng::Rng;

use vortex_apf_model::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf_model::scene::{Bounds, Obstacle, Scene, SceneMap, Shape};

/// Cell–obstacle pairs one timed run of a slow evaluator may cover (a fraction of a second at
/// the ~0.1–0.2 G pairs/s of a 2-core machine).
const PAIR_BUDGET: f64 = 5e7;
/// Robots the CPU planner's basin map is timed on (a band of the 512² map).
const BASIN_CPU_CELLS: usize = 512 * 8;
/// The basin case: the paper's scene at this size.
const BASIN_SIDE: u32 = 512;

/// Every case name, in the order they run (`--case` picks among them).
pub const CASE_NAMES: [&str; 10] = [
    "paper-2048",
    "random-1k-2048",
    "random-10k-4096",
    "tb3-map-1536",
    "map-4096",
    "basins-512",
    "swarm-1000",
    "swarm-10000",
    "swarm-100000",
    "swarm-1000000",
];

#[derive(Debug, Clone, serde::Serialize)]
pub struct Record {
    pub case: &'static str,
    pub evaluator: &'static str,
    /// Cells of the case's grid (robots, for a basin map or a swarm).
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
    /// Basin map only: steps taken, summed over the grid's robots (scaled like `seconds`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<f64>,
    /// Basin map and swarm: robot steps per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell_iterations_per_second: Option<f64>,
    /// Swarm only: steps of the whole swarm in one timed run (`seconds` is that run's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// Swarm only: steps of the whole swarm per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps_per_second: Option<f64>,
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
        map_case(),
        large_map_case(),
    ]
}

/// Cells a side of the large map case's map, and of its grid.
const LARGE_MAP_SIDE: u32 = 4096;

/// A 4096×4096 map of 0.05 m cells with 3,000 seeded rectangular blocks, its field at one grid
/// cell per map cell: the distances to a large map's bodies, for every cell of it.
fn large_map_case() -> Case {
    let n = LARGE_MAP_SIDE as usize;
    let mut cells = vec![Occupancy::Free; n * n];
    let mut rng = Rng::new(0x4096);
    for _ in 0..3000 {
        let (w, h) = (rng.range(2.0, 40.0) as usize, rng.range(2.0, 40.0) as usize);
        let (x, y) = (
            rng.range(0.0, (n - w) as f64) as usize,
            rng.range(0.0, (n - h) as f64) as usize,
        );
        for j in y..y + h {
            cells[j * n + x..j * n + x + w].fill(Occupancy::Occupied);
        }
    }
    let grid = OccupancyGrid {
        width: LARGE_MAP_SIDE,
        height: LARGE_MAP_SIDE,
        resolution: 0.05,
        origin: DVec2::ZERO,
        cells,
    };
    let mut scene = Scene::builtin("tb3-world").expect("the built-in map scene is valid");
    scene.bounds = grid.extent();
    scene.map = Some(SceneMap {
        file: "a seeded 4096x4096 map".into(),
        bodies: Arc::new(MapBodies::new(grid, UnknownAs::Obstacle)),
    });
    // The field only needs a goal; a blocked one would merely sit inside a body.
    scene.goal = scene.bounds.min + 0.7 * scene.bounds.size();
    Case {
        name: "map-4096",
        spec: GridSpec::new(scene.bounds, LARGE_MAP_SIDE, LARGE_MAP_SIDE)
            .expect("bench sizes are valid"),
        scene,
    }
}

/// The built-in TurtleBot3 map over its whole extent at four grid cells per map cell: the
/// cost of a field whose obstacles are a map's components.
fn map_case() -> Case {
    let mut scene = Scene::builtin("tb3-world").expect("the built-in map scene is valid");
    let grid = &scene.map.as_ref().expect("tb3-world has a map").bodies.grid;
    let side = 4 * grid.width.max(grid.height);
    scene.bounds = grid.extent();
    Case {
        name: "tb3-map-1536",
        spec: GridSpec::new(scene.bounds, side, side).expect("bench sizes are valid"),
        scene,
    }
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
            motion: Default::default(),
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

/// Times the evaluators `evaluator` offers on the cases named in `only` (every case when it is
/// empty; names are [`CASE_NAMES`]): the CPU ones always, the GPU kernels one by one while the
/// evaluator is on the GPU.
pub fn run(
    evaluator: &Evaluator,
    repetitions: usize,
    only: &[String],
) -> Result<Vec<Record>, GpuError> {
    let gpu = evaluator.gpu();
    let repetitions = repetitions.max(1);
    let wanted = |name: &str| only.is_empty() || only.iter().any(|o| o == name);
    let mut records = Vec::new();
    for case in cases().into_iter().filter(|c| wanted(c.name)) {
        if let Some(gpu) = gpu {
            for kernel in [Kernel::Binned, Kernel::AllPairs] {
                records.extend(gpu_record(gpu, &case, kernel, repetitions)?);
            }
        }
        // The CPU reference visits every geometric obstacle and, through its index, the map's
        // nearby cells only.
        let band = band(&case, case.scene.obstacles.len());
        let seconds = median_seconds(repetitions, true, || {
            FieldGrid::cpu(&case.scene, band);
            Ok(())
        })?;
        records.push(record(&case, "cpu", band, seconds, None, &cpu_name()));
    }
    if wanted("basins-512") {
        records.extend(basin_records(gpu, repetitions)?);
    }
    for (name, count) in swarm::SWARM_CASES {
        if wanted(name) {
            records.extend(swarm::swarm_records(gpu, name, count, repetitions)?);
        }
    }
    Ok(records)
}

/// One GPU field kernel timed on `case`, with and without the read-back; `None` when the
/// kernel refuses the case as beyond what it can do (all-pairs on a large map), which the
/// table then leaves out rather than failing the whole run.
fn gpu_record(
    gpu: &GpuKernels,
    case: &Case,
    kernel: Kernel,
    repetitions: usize,
) -> Result<Option<Record>, GpuError> {
    let (visits, name) = match kernel {
        Kernel::AllPairs => (every_record(case), "gpu-all-pairs"),
        Kernel::Binned => (0, "gpu-binned"),
    };
    let band = band(case, visits);
    let timed = median_seconds(repetitions, true, || {
        gpu.field
            .compute(&gpu.ctx, &case.scene, band, kernel)
            .map(drop)
    });
    let with = match timed {
        Err(GpuError::Unsupported(_)) => return Ok(None),
        other => other?,
    };
    // The run above has compiled the pipeline and warmed the caches.
    let without = median_seconds(repetitions, false, || {
        gpu.field
            .compute_without_readback(&gpu.ctx, &case.scene, band, kernel)
    })?;
    let device = &gpu.ctx.info.name;
    Ok(Some(record(case, name, band, with, Some(without), device)))
}

pub(crate) fn cpu_name() -> String {
    format!("cpu ({} threads)", vortex_apf_model::par::threads())
}

/// The basin map of the paper's scene at 512²: the whole map on the GPU, a band of it with the
/// CPU planner (`basins_cpu`), both as robot steps per second.
fn basin_records(gpu: Option<&GpuKernels>, repetitions: usize) -> Result<Vec<Record>, GpuError> {
    let scene = Scene::default_scene();
    let spec = GridSpec::new(scene.bounds, BASIN_SIDE, BASIN_SIDE).expect("bench sizes are valid");
    let case = Case {
        name: "basins-512",
        scene,
        spec,
    };
    let steps =
        |map: &vortex_apf_model::basins::BasinMap| map.iterations.iter().map(|&i| i as f64).sum();
    let mut records = Vec::new();
    if let Some(gpu) = gpu {
        // Warm up (compile the pipeline) on a small map rather than a full extra run.
        let small = GridSpec::new(case.scene.bounds, 64, 64).expect("bench sizes are valid");
        gpu.basins.compute(&gpu.ctx, &case.scene, small)?;
        let mut total = 0.0;
        let seconds = median_seconds(repetitions, false, || {
            total = steps(&gpu.basins.compute(&gpu.ctx, &case.scene, spec)?);
            Ok(())
        })?;
        records.push(basin_record(
            &case,
            "gpu-basins",
            spec,
            seconds,
            total,
            &gpu.ctx.info.name,
        ));
    }
    let rows = (BASIN_CPU_CELLS / spec.width as usize).clamp(1, spec.height as usize) as u32;
    let band = centred_rows(&spec, rows);
    let mut total = 0.0;
    let seconds = median_seconds(repetitions, false, || {
        total = steps(&basins_cpu(&case.scene, band));
        Ok(())
    })?;
    records.push(basin_record(
        &case,
        "cpu-basins",
        band,
        seconds,
        total,
        &cpu_name(),
    ));
    Ok(records)
}

fn basin_record(
    case: &Case,
    evaluator: &'static str,
    band: GridSpec,
    seconds: f64,
    steps: f64,
    device: &str,
) -> Record {
    let scale = case.spec.cells() as f64 / band.cells() as f64;
    Record {
        iterations: Some(steps * scale),
        cell_iterations_per_second: Some(steps / seconds),
        ..record(case, evaluator, band, seconds, None, device)
    }
}

/// The whole grid, or for an evaluator that visits `visits_per_cell` records from every cell,
/// a centred band of whole rows holding about [`PAIR_BUDGET`] visits (the same cells, at the
/// same places).
fn band(case: &Case, visits_per_cell: usize) -> GridSpec {
    let spec = case.spec;
    let pairs_per_row = spec.width as f64 * visits_per_cell as f64;
    if pairs_per_row * spec.height as f64 <= PAIR_BUDGET {
        return spec;
    }
    let rows = ((PAIR_BUDGET / pairs_per_row) as u32).clamp(1, spec.height);
    centred_rows(&spec, rows)
}

/// What one cell of an evaluator that visits every record visits: every obstacle, and on a map
/// every boundary cell.
fn every_record(case: &Case) -> usize {
    case.scene.obstacles.len()
        + case
            .scene
            .map
            .as_ref()
            .map_or(0, |m| m.bodies.boundary_cells().count())
}

/// `rows` whole rows from the middle of `spec`: the same cells, at the same places.
fn centred_rows(spec: &GridSpec, rows: u32) -> GridSpec {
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
        ..*spec
    }
}

/// A warm-up run (when asked for), then the median of `repetitions` timed runs.
pub(crate) fn median_seconds(
    repetitions: usize,
    warm_up: bool,
    mut f: impl FnMut() -> Result<(), GpuError>,
) -> Result<f64, GpuError> {
    if warm_up {
        f()?;
    }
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
    let obstacles = case.scene.body_count();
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
        iterations: None,
        cell_iterations_per_second: None,
        steps: None,
        steps_per_second: None,
        device: device.to_string(),
    }
}

/// The records as an aligned table, one line each.
pub struct Table<'a>(pub &'a [Record]);

impl fmt::Display for Table<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let fields = self
            .0
            .iter()
            .filter(|r| r.cell_iterations_per_second.is_none());
        if fields.clone().next().is_some() {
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
        }
        for r in fields {
            let without = r
                .seconds_without_readback
                .map_or("-".to_string(), |s| format!("{s:.4}"));
            writeln!(
                f,
                "{:<16} {:<14} {:>9} {:>9} {:>10.4} {:>10} {:>10.1} {:>10.3}  {}{}",
                r.case,
                r.evaluator,
                r.cells,
                r.obstacles,
                r.seconds,
                without,
                r.cells_per_second / 1e6,
                r.pairs_per_second / 1e9,
                r.device,
                extrapolated(r)
            )?;
        }
        let basins: Vec<&Record> = self
            .0
            .iter()
            .filter(|r| r.cell_iterations_per_second.is_some() && r.steps.is_none())
            .collect();
        if !basins.is_empty() {
            writeln!(
                f,
                "\n{:<16} {:<14} {:>9} {:>10} {:>12} {:>10}  device",
                "case", "evaluator", "cells", "seconds", "steps", "Msteps/s"
            )?;
        }
        for r in basins {
            writeln!(
                f,
                "{:<16} {:<14} {:>9} {:>10.3} {:>12.3e} {:>10.2}  {}{}",
                r.case,
                r.evaluator,
                r.cells,
                r.seconds,
                r.iterations.unwrap_or(0.0),
                r.cell_iterations_per_second.unwrap_or(0.0) / 1e6,
                r.device,
                extrapolated(r)
            )?;
        }
        swarm_table(f, self.0)
    }
}

/// The swarm records: steps of the whole swarm per second, and robot steps per second.
fn swarm_table(f: &mut fmt::Formatter<'_>, records: &[Record]) -> fmt::Result {
    let swarms: Vec<&Record> = records.iter().filter(|r| r.steps.is_some()).collect();
    if !swarms.is_empty() {
        // A blank line sets the section apart from the tables above it, when there are any.
        let gap = if swarms.len() < records.len() {
            "\n"
        } else {
            ""
        };
        writeln!(
            f,
            "{gap}{:<16} {:<14} {:>9} {:>7} {:>10} {:>10} {:>10}  device",
            "case", "evaluator", "robots", "steps", "seconds", "steps/s", "Msteps/s"
        )?;
    }
    for r in swarms {
        writeln!(
            f,
            "{:<16} {:<14} {:>9} {:>7} {:>10.3} {:>10.1} {:>10.2}  {}",
            r.case,
            r.evaluator,
            r.cells,
            r.steps.unwrap_or(0),
            r.seconds,
            r.steps_per_second.unwrap_or(0.0),
            r.cell_iterations_per_second.unwrap_or(0.0) / 1e6,
            r.device,
        )?;
    }
    Ok(())
}

fn extrapolated(r: &Record) -> &'static str {
    if r.measured_cells < r.cells {
        " (extrapolated)"
    } else {
        ""
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_have_the_sizes_and_densities_of_the_issue() {
        let cases = cases();
        let names: Vec<_> = cases.iter().map(|c| c.name).collect();
        assert_eq!(
            names,
            [
                "paper-2048",
                "random-1k-2048",
                "random-10k-4096",
                "tb3-map-1536",
                "map-4096"
            ]
        );
        assert_eq!(cases[4].spec.cells(), 4096 * 4096);
        let map = &cases[3];
        assert_eq!(map.spec.width, 4 * 384, "four grid cells per map cell");
        let density = |c: &Case| c.scene.obstacles.len() as f64 / c.scene.bounds.size().x.powi(2);
        assert!((density(&cases[1]) / density(&cases[2]) - 1.0).abs() < 0.01);
        assert_eq!(cases[2].spec.cells(), 4096 * 4096);
    }

    #[test]
    fn bands_are_whole_centred_rows_of_the_same_cells() {
        let case = &cases()[2];
        let b = band(case, every_record(case));
        assert!(b.cells() as f64 * case.scene.obstacles.len() as f64 <= PAIR_BUDGET);
        assert_eq!(b.width, case.spec.width);
        let row0 = (case.spec.height - b.height) / 2;
        assert!((b.y(0) - case.spec.y(row0)).abs() < 1e-9);
        assert_eq!(band(case, 0), case.spec);
    }
}
