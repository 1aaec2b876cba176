//! `vortex-apf bench --harmonic`: the harmonic solve timed on a maze-like map at several sizes,
//! by the f64 CPU reference, by the WGSL kernel on the adapter, and by a vectorised NumPy solver
//! of the same equations (`tests/bench/harmonic_numpy.py`), all to the same tolerance.
//!
//! The maze has the same 16 × 16 rooms at every size, so its corridors widen with the grid and
//! the path to the goal stays the same shape: the sweep count of a good solve should then grow
//! no faster than the side.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use vortex_apf_gpu::evaluator::GpuKernels;
use vortex_apf_gpu::GpuError;
use vortex_apf_model::harmonic::{self, Cell, HarmonicGrid, HarmonicSettings, Solution};
use vortex_apf_model::rng::Rng;

/// Sides the bench solves at.
pub const SIDES: [u32; 4] = [256, 512, 1024, 2048];
/// Rooms along each side of the maze.
const ROOMS: u32 = 16;

/// One solve, timed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SolveRecord {
    pub side: u32,
    pub solver: String,
    pub seconds: f64,
    /// Sweeps on the finest level, and over every level.
    pub sweeps: u32,
    pub total_sweeps: u32,
    pub converged: bool,
}

/// A `side`² maze of `ROOMS`² rooms (a seeded depth-first carving), walls a quarter of a room
/// thick, the goal in the middle of the lower-left room.
pub fn maze(side: u32) -> HarmonicGrid {
    let room = side / ROOMS;
    let wall = (room / 4).max(1);
    let mut cells = vec![Cell::Obstacle; side as usize * side as usize];
    let mut open = |x0: u32, y0: u32, x1: u32, y1: u32| {
        for j in y0..y1.min(side) {
            for i in x0..x1.min(side) {
                cells[j as usize * side as usize + i as usize] = Cell::Free;
            }
        }
    };
    let mut seen = vec![false; (ROOMS * ROOMS) as usize];
    let mut stack = vec![(0u32, 0u32)];
    let mut rng = Rng::new(0x3A2E);
    seen[0] = true;
    while let Some(&(x, y)) = stack.last() {
        open(
            x * room + wall,
            y * room + wall,
            (x + 1) * room,
            (y + 1) * room,
        );
        let next: Vec<(u32, u32)> = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
            .into_iter()
            .map(|(dx, dy)| (x as i64 + dx, y as i64 + dy))
            .filter(|&(a, b)| a >= 0 && b >= 0 && a < ROOMS as i64 && b < ROOMS as i64)
            .map(|(a, b)| (a as u32, b as u32))
            .filter(|&(a, b)| !seen[(b * ROOMS + a) as usize])
            .collect();
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next[rng.below(next.len())];
        // Knock out the wall between the two rooms.
        let (lo_x, lo_y) = (x.min(a), y.min(b));
        open(
            lo_x * room + wall,
            lo_y * room + wall,
            (x.max(a) + 1) * room,
            (y.max(b) + 1) * room,
        );
        seen[(b * ROOMS + a) as usize] = true;
        stack.push((a, b));
    }
    let goal = (room / 2 + wall / 2) as usize;
    cells[goal * side as usize + goal] = Cell::Goal;
    HarmonicGrid {
        width: side,
        height: side,
        origin: glam::DVec2::ZERO,
        cell: 1.0,
        cells,
    }
}

fn record(side: u32, solver: &str, seconds: f64, s: &Solution) -> SolveRecord {
    SolveRecord {
        side,
        solver: solver.to_string(),
        seconds,
        sweeps: s.sweeps,
        total_sweeps: s.total_sweeps,
        converged: s.converged,
    }
}

/// Every side of `sides` solved by the CPU, the GPU (when `gpu` is given) and NumPy (when
/// `numpy` names the script), with the default tolerance and budget.
pub fn run(
    gpu: Option<&GpuKernels>,
    sides: &[u32],
    numpy: Option<&Path>,
) -> Result<Vec<SolveRecord>, String> {
    let settings = HarmonicSettings::default();
    let mut records = Vec::new();
    for &side in sides {
        let grid = maze(side);
        let began = Instant::now();
        let cpu = harmonic::solve(&grid, &settings);
        let threads = vortex_apf_model::par::threads();
        records.push(record(
            side,
            &format!("cpu f64 ({threads} threads)"),
            began.elapsed().as_secs_f64(),
            &cpu,
        ));
        if let Some(gpu) = gpu {
            let began = Instant::now();
            let solved = gpu
                .harmonic
                .solve(&gpu.ctx, &grid, &settings)
                .map_err(|e: GpuError| e.to_string())?;
            let name = format!("gpu f32 ({})", gpu.ctx.info.name);
            records.push(record(side, &name, began.elapsed().as_secs_f64(), &solved));
        }
        if let Some(script) = numpy {
            records.push(numpy_record(script, &grid, &settings)?);
        }
    }
    Ok(records)
}

/// The NumPy solver on `grid`, run as `python3 SCRIPT` on a temporary file of the cells.
fn numpy_record(
    script: &Path,
    grid: &HarmonicGrid,
    settings: &HarmonicSettings,
) -> Result<SolveRecord, String> {
    let file = std::env::temp_dir().join(format!(
        "vortex-apf-maze-{}-{}.u8",
        grid.width,
        std::process::id()
    ));
    let bytes: Vec<u8> = grid.cells.iter().map(|&c| c as u8).collect();
    std::fs::write(&file, bytes).map_err(|e| format!("{}: {e}", file.display()))?;
    let output = Command::new("python3")
        .arg(script)
        .arg(&file)
        .args([grid.width.to_string(), grid.height.to_string()])
        .args([
            settings.tolerance.to_string(),
            settings.max_sweeps.to_string(),
        ])
        .output();
    let _ = std::fs::remove_file(&file);
    let output = output.map_err(|e| format!("python3 {}: {e}", script.display()))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(format!(
            "python3 {}: {}",
            script.display(),
            stderr.lines().last().unwrap_or("failed")
        ));
    }
    let json: serde_json::Value = serde_json::from_slice(&output.stdout)
        .map_err(|e| format!("python3 {}: {e}", script.display()))?;
    let number = |key: &str| json[key].as_f64().unwrap_or(f64::NAN);
    Ok(SolveRecord {
        side: grid.width,
        solver: "numpy f64".into(),
        seconds: number("seconds"),
        sweeps: number("sweeps") as u32,
        total_sweeps: number("total_sweeps") as u32,
        converged: json["converged"].as_bool().unwrap_or(false),
    })
}

/// The records as a Markdown table.
pub fn table(records: &[SolveRecord]) -> String {
    let mut out = String::from("| side | solver | seconds | sweeps (finest) | sweeps (all levels) | converged |\n|---|---|---|---|---|---|\n");
    for r in records {
        out += &format!(
            "| {}² | {} | {:.3} | {} | {} | {} |\n",
            r.side, r.solver, r.seconds, r.sweeps, r.total_sweeps, r.converged
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maze_is_connected_so_the_solve_reaches_every_free_cell() {
        let grid = maze(128);
        let free = grid.cells.iter().filter(|&&c| c != Cell::Obstacle).count();
        assert!(free > grid.cells.len() / 3, "{free} free cells");
        let solution = harmonic::solve(&grid, &HarmonicSettings::default());
        assert!(solution.converged);
        let reached = grid
            .cells
            .iter()
            .zip(&solution.v)
            .filter(|(&c, &v)| c != Cell::Obstacle && v > harmonic::UNREACHED_LOG)
            .count();
        assert_eq!(reached, free);
    }
}
