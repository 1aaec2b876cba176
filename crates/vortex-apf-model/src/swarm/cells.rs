//! The robots binned by square cells, rebuilt for every step from the positions it reads: a
//! robot's neighbours within the repulsion's reach lie in its own cell or the eight around it,
//! so a step visits a few cells per robot instead of every other robot.

use glam::DVec2;

/// Cells per robot, at most: a swarm spread thin over a large area gets coarser cells rather
/// than a table mostly empty.
const CELLS_PER_ROBOT: usize = 4;
const MIN_CELLS: usize = 64;

/// Robots by cell over the box that holds them all, counted then placed (a counting sort), so
/// each cell lists its robots in ascending index order.
pub(super) struct Cells {
    min: DVec2,
    inv_side: f64,
    columns: usize,
    rows: usize,
    /// Cell c's robots are `entries[starts[c] .. starts[c + 1]]`; cells row-major from `min`.
    starts: Vec<u32>,
    entries: Vec<u32>,
    /// The position of each robot of `entries`, in the same order: a robot's candidates are
    /// then read from a few runs of memory, not from all over the swarm.
    points: Vec<DVec2>,
}

impl Cells {
    /// Cells at least `reach` wide (a hair more, so that rounding cannot put two robots less
    /// than `reach` apart two cells apart) over the box of `positions`.
    pub fn build(positions: &[DVec2], reach: f64) -> Cells {
        let (min, max) = positions
            .iter()
            .filter(|q| q.is_finite())
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &q| {
                (lo.min(q), hi.max(q))
            });
        let (min, size) = if min.x <= max.x {
            (min, max - min)
        } else {
            (DVec2::ZERO, DVec2::ZERO)
        };
        let most = (CELLS_PER_ROBOT * positions.len()).max(MIN_CELLS);
        let mut side = reach * (1.0 + 1e-9);
        let along = |length: f64, side: f64| (length / side).floor() as usize + 1;
        while along(size.x, side).saturating_mul(along(size.y, side)) > most {
            side *= 2.0;
        }
        let mut cells = Cells {
            min,
            inv_side: 1.0 / side,
            columns: along(size.x, side),
            rows: along(size.y, side),
            starts: Vec::new(),
            entries: Vec::new(),
            points: Vec::new(),
        };
        cells.fill(positions);
        cells
    }

    fn fill(&mut self, positions: &[DVec2]) {
        let homes: Vec<usize> = positions.iter().map(|&q| self.index(q)).collect();
        let mut starts = vec![0u32; self.columns * self.rows + 1];
        for &c in &homes {
            starts[c + 1] += 1;
        }
        for c in 1..starts.len() {
            starts[c] += starts[c - 1];
        }
        let mut cursor = starts.clone();
        let mut entries = vec![0u32; positions.len()];
        for (i, &c) in homes.iter().enumerate() {
            entries[cursor[c] as usize] = i as u32;
            cursor[c] += 1;
        }
        self.points = entries.iter().map(|&i| positions[i as usize]).collect();
        self.starts = starts;
        self.entries = entries;
    }

    /// The cell (column, row) holding `q`, clamped to the grid: clamping never moves two cells
    /// further apart, so a neighbour of a robot outside the box is still in the 3×3 block.
    fn cell(&self, q: DVec2) -> (usize, usize) {
        let c = ((q - self.min) * self.inv_side).floor();
        // `as` saturates: a negative or NaN coordinate becomes 0.
        let x = (c.x as usize).min(self.columns - 1);
        let y = (c.y as usize).min(self.rows - 1);
        (x, y)
    }

    fn index(&self, q: DVec2) -> usize {
        let (x, y) = self.cell(q);
        y * self.columns + x
    }

    /// The robots cell by cell: stepping them in this order keeps the cells a robot reads close
    /// to the ones the robot before it read.
    pub fn order(&self) -> &[u32] {
        &self.entries
    }

    /// Calls `visit(j, position of j)` for every robot in the 3×3 block of cells around `q`'s:
    /// each row of three cells is one run of `entries`.
    pub fn around(&self, q: DVec2, visit: &mut dyn FnMut(u32, DVec2)) {
        let (x, y) = self.cell(q);
        let (x0, x1) = (x.saturating_sub(1), (x + 1).min(self.columns - 1));
        for row in y.saturating_sub(1)..=(y + 1).min(self.rows - 1) {
            let first = self.starts[row * self.columns + x0] as usize;
            let last = self.starts[row * self.columns + x1 + 1] as usize;
            let run = self.entries[first..last]
                .iter()
                .zip(&self.points[first..last]);
            run.for_each(|(&j, &p)| visit(j, p));
        }
    }
}
