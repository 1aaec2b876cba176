//! A grid of categorical cells laid over the plot (an occupancy grid, for one), drawn as
//! rectangles: each row's runs of one class make one rectangle, and a run that repeats the run
//! below it extends that rectangle instead, so a wall is a handful of shapes, not one per cell.
//! Grids finer than the plot's pixels are first coarsened to them, a block taking its highest
//! class, so a thin wall never vanishes and the shape count follows the figure, not the grid.

use std::collections::HashMap;

use glam::DVec2;

use super::draw_list::DrawList;
use super::layout::{Rect, WorldToPixel};
use super::style::Rgba;

/// Cells over a world rectangle, row-major with row 0 at the bottom. Class 0 is not drawn;
/// class k > 0 is filled with `colors[k - 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellOverlay {
    pub min: DVec2,
    pub max: DVec2,
    pub width: u32,
    pub height: u32,
    pub classes: Vec<u8>,
    pub colors: Vec<Rgba>,
}

impl CellOverlay {
    /// The same cells in blocks of `k`×`k`, each block its highest class.
    fn coarsened(&self, k: u32) -> CellOverlay {
        let (w, h) = (self.width.div_ceil(k), self.height.div_ceil(k));
        let mut classes = vec![0u8; (w * h) as usize];
        for j in 0..self.height {
            for i in 0..self.width {
                let c = self.classes[(j * self.width + i) as usize];
                let block = &mut classes[((j / k) * w + i / k) as usize];
                *block = (*block).max(c);
            }
        }
        // The blocks at the far edges may reach past the grid: keep the world size per cell.
        let cell = (self.max - self.min) / DVec2::new(self.width as f64, self.height as f64);
        CellOverlay {
            min: self.min,
            max: self.min + cell * k as f64 * DVec2::new(w as f64, h as f64),
            width: w,
            height: h,
            classes,
            colors: self.colors.clone(),
        }
    }

    /// Runs of one class as cell rectangles (i0, j0, i1, j1, class), half-open, merged upward.
    fn runs(&self) -> Vec<(u32, u32, u32, u32, u8)> {
        let mut done = Vec::new();
        let mut open: HashMap<(u32, u32, u8), (u32, u32)> = HashMap::new();
        for j in 0..self.height {
            let mut next = HashMap::new();
            let row = &self.classes[(j * self.width) as usize..((j + 1) * self.width) as usize];
            let mut i = 0;
            while i < self.width {
                let c = row[i as usize];
                let start = i;
                while i < self.width && row[i as usize] == c {
                    i += 1;
                }
                if c == 0 {
                    continue;
                }
                let j0 = open.remove(&(start, i, c)).map_or(j, |(j0, _)| j0);
                next.insert((start, i, c), (j0, j + 1));
            }
            done.extend(
                open.drain()
                    .map(|((i0, i1, c), (j0, j1))| (i0, j0, i1, j1, c)),
            );
            open = next;
        }
        done.extend(
            open.drain()
                .map(|((i0, i1, c), (j0, j1))| (i0, j0, i1, j1, c)),
        );
        done.sort_unstable();
        done
    }
}

/// Draws `overlay` into `list`, clipped to the world rectangle `to_px` shows.
pub fn draw_cells(list: &mut DrawList, overlay: &CellOverlay, to_px: &WorldToPixel) {
    if overlay.width == 0 || overlay.height == 0 {
        return;
    }
    let cells_per_px =
        overlay.width as f32 / (to_px.scale_x() * (overlay.max.x - overlay.min.x) as f32);
    let k = cells_per_px.ceil().max(1.0) as u32;
    let coarse = if k > 1 {
        overlay.coarsened(k)
    } else {
        overlay.clone()
    };
    let cell = (coarse.max - coarse.min) / DVec2::new(coarse.width as f64, coarse.height as f64);
    let (lo, hi) = (to_px.world_min, to_px.world_max);
    for (i0, j0, i1, j1, class) in coarse.runs() {
        let Some(&color) = coarse.colors.get(class as usize - 1) else {
            continue;
        };
        let a = (coarse.min + cell * DVec2::new(i0 as f64, j0 as f64)).clamp(lo, hi);
        let b = (coarse.min + cell * DVec2::new(i1 as f64, j1 as f64)).clamp(lo, hi);
        if a.x >= b.x || a.y >= b.y {
            continue;
        }
        let (p, q) = (
            to_px.map(DVec2::new(a.x, b.y)),
            to_px.map(DVec2::new(b.x, a.y)),
        );
        let rect = Rect {
            x: p[0],
            y: p[1],
            w: q[0] - p[0],
            h: q[1] - p[1],
        };
        list.rect(rect, color, 0.0, color, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlay(width: u32, height: u32, classes: Vec<u8>) -> CellOverlay {
        CellOverlay {
            min: DVec2::ZERO,
            max: DVec2::new(width as f64, height as f64),
            width,
            height,
            classes,
            colors: vec![[0.0, 0.0, 0.0, 1.0], [0.5, 0.5, 0.5, 0.5]],
        }
    }

    #[test]
    fn a_wall_is_one_rectangle_and_gaps_split_it() {
        // Two rows: a full wall of class 1, then the same wall over a gap.
        let wall = overlay(4, 3, vec![1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1]);
        assert_eq!(
            wall.runs(),
            [(0, 0, 4, 2, 1), (0, 2, 1, 3, 1), (3, 2, 4, 3, 1)]
        );
    }

    #[test]
    fn coarsening_keeps_the_highest_class() {
        let fine = overlay(4, 2, vec![0, 0, 0, 2, 0, 1, 0, 0]);
        let coarse = fine.coarsened(2);
        assert_eq!((coarse.width, coarse.height), (2, 1));
        assert_eq!(coarse.classes, [1, 2]);
        assert_eq!(coarse.max, DVec2::new(4.0, 2.0));
    }
}
