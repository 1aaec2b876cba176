//! A solved harmonic potential as a field: U = −v and F = −∇U at any position, by bilinear
//! interpolation between cell centres.
//!
//! Blocked cells hold v = ln 0 in the solve, which no interpolation can use: one blocked corner
//! would swamp the other three and leave only a push away from the wall, with nothing along a
//! corridor. So for interpolation every cell that is not a reached free cell takes the lowest v of
//! its reached 8-neighbours less ln 4 (what a cell walled in on three sides loses against its
//! open neighbour), or the lowest reached v less ln 4 if it has none. U then still rises into
//! every wall, F points away from it, and the slope along a corridor survives beside one.
//!
//! The interpolant's top is the goal cell's centre, not the goal, which can be most of a cell
//! away: a robot would circle the centre out of the goal's tolerance. So within one cell of the
//! goal F points at the goal itself, F = (q_g − q)·ln 4/h² (h the cell side: about the
//! interpolated slope there, and zero only at the goal).

use std::sync::Arc;

use glam::DVec2;

use super::grid::{Cell, HarmonicGrid};
use super::solve::{padded_kinds, Solution};
use super::{LN_4, UNREACHED_LOG};

/// A solved grid, ready to be evaluated anywhere.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicField {
    pub grid: HarmonicGrid,
    pub solution: Solution,
    /// The goal the field descends to (inside the grid's goal cell).
    pub goal: DVec2,
    /// Per padded cell, whether it is a free cell (or the goal) the solve reached.
    reached: Vec<bool>,
    /// The values interpolated: v where reached, the wall rule elsewhere; padded.
    descent: Vec<f64>,
}

impl HarmonicField {
    pub fn new(grid: HarmonicGrid, solution: Solution, goal: DVec2) -> HarmonicField {
        let (w, h) = (grid.width as usize + 2, grid.height as usize + 2);
        let kinds = padded_kinds(&grid);
        let mut values = vec![f64::NEG_INFINITY; w * h];
        for j in 0..grid.height as usize {
            let row = &solution.v[j * grid.width as usize..(j + 1) * grid.width as usize];
            values[(j + 1) * w + 1..(j + 1) * w + 1 + row.len()].copy_from_slice(row);
        }
        let reached: Vec<bool> = kinds
            .iter()
            .zip(&values)
            .map(|(&kind, &v)| kind != Cell::Obstacle && v > UNREACHED_LOG)
            .collect();
        let lowest = values
            .iter()
            .zip(&reached)
            .filter(|(_, &r)| r)
            .map(|(&v, _)| v)
            .fold(0.0, f64::min);
        let descent = (0..w * h)
            .map(|k| {
                if reached[k] {
                    return values[k];
                }
                let (i, j) = ((k % w) as isize, (k / w) as isize);
                let mut low = f64::INFINITY;
                for (di, dj) in NEIGHBOURS_8 {
                    let (x, y) = (i + di, j + dj);
                    if x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h {
                        let n = y as usize * w + x as usize;
                        if reached[n] {
                            low = low.min(values[n]);
                        }
                    }
                }
                (if low.is_finite() { low } else { lowest }) - LN_4
            })
            .collect();
        HarmonicField {
            grid,
            solution,
            goal,
            reached,
            descent,
        }
    }

    /// The four interpolation corners around `q` (padded indices of the lower-left one and of the
    /// row above) and the position between them, clamped onto the padded grid.
    fn corners(&self, q: DVec2) -> (usize, usize, DVec2) {
        let w = self.grid.width as usize + 2;
        let f = (q - self.grid.origin) / self.grid.cell + DVec2::splat(0.5);
        let max = DVec2::new(self.grid.width as f64, self.grid.height as f64);
        let f = f.clamp(DVec2::ZERO, max);
        let base = f.floor().min(max - 1.0).max(DVec2::ZERO);
        let t = f - base;
        let k = base.y as usize * w + base.x as usize;
        (k, k + w, t)
    }

    /// U = −v at `q` and F = −∇U (bilinear between cell centres). `field::evaluate` reports them
    /// as the attraction to the goal, with the obstacles inside it.
    pub fn sample(&self, q: DVec2) -> (f64, DVec2) {
        let (k, above, t) = self.corners(q);
        let d = &self.descent;
        let (d00, d10, d01, d11) = (d[k], d[k + 1], d[above], d[above + 1]);
        let v =
            (1.0 - t.y) * ((1.0 - t.x) * d00 + t.x * d10) + t.y * ((1.0 - t.x) * d01 + t.x * d11);
        let dx = (1.0 - t.y) * (d10 - d00) + t.y * (d11 - d01);
        let dy = (1.0 - t.x) * (d01 - d00) + t.x * (d11 - d10);
        let h = self.grid.cell;
        let to_goal = self.goal - q;
        let f = if to_goal.length() < h {
            to_goal * (LN_4 / (h * h))
        } else {
            DVec2::new(dx, dy) / h
        };
        (-v, f)
    }

    /// Whether a robot at `q` can reach the goal: one of the cells it interpolates between is a
    /// free cell the solve reached. Known from the solve alone, before any step.
    pub fn reaches(&self, q: DVec2) -> bool {
        let (k, above, _) = self.corners(q);
        [k, k + 1, above, above + 1]
            .iter()
            .any(|&c| self.reached[c])
    }

    /// The values the robot descends, per padded cell ((width + 2) × (height + 2), row-major
    /// from the bottom): what the GPU basin kernel interpolates, as [`HarmonicField::sample`]
    /// does.
    pub fn padded_descent(&self) -> &[f64] {
        &self.descent
    }

    /// Per padded cell, whether it is a free cell (or the goal) the solve reached: what
    /// [`HarmonicField::reaches`] reads.
    pub fn padded_reached(&self) -> &[bool] {
        &self.reached
    }

    /// Whether free cell (i, j) of the grid was reached by the solve.
    pub fn cell_reached(&self, i: u32, j: u32) -> bool {
        self.reached[(j as usize + 1) * (self.grid.width as usize + 2) + i as usize + 1]
    }
}

const NEIGHBOURS_8: [(isize, isize); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// Shared so a cache entry, an index and a plan can hold the same solve.
pub type SharedField = Arc<HarmonicField>;
