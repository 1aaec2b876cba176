//! Shortest paths between two cells of a map under the Moving AI benchmark's rules (N. Sturtevant,
//! "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG 4(2), 2012): 8-connected moves, straight
//! ones cost 1 and diagonal ones √2, and no corner cutting (a diagonal move needs both orthogonal
//! neighbours free). Every cell that is not [`Occupancy::Free`] is blocked.
//!
//! This is the reference the `movingai` study measures its scenario files against: with these
//! rules it reproduces the files' optimal lengths. Unlike the top-level `astar` module (a
//! near-shortest any-angle length around inflated geometric bodies) it works on the map's own
//! cells.
//!
//! Costs are counted exactly, as so many straight and so many diagonal moves, rather than in
//! rounded fixed point: two paths compare by their true lengths, and the length returned is
//! `straight + diagonal·√2` with no accumulated rounding.

use std::cmp::Ordering;
use std::ops::Add;

use pathfinding::num_traits::Zero;
use pathfinding::prelude::astar;

use super::{Occupancy, OccupancyGrid};

/// A path length on the grid: `straight` moves of 1 and `diagonal` moves of √2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct OctileCost {
    pub straight: u32,
    pub diagonal: u32,
}

impl OctileCost {
    /// The length in cells.
    pub fn length(self) -> f64 {
        self.straight as f64 + self.diagonal as f64 * std::f64::consts::SQRT_2
    }

    /// The octile distance between two cells: the length of the shortest path on an empty grid.
    pub fn between(a: (u32, u32), b: (u32, u32)) -> OctileCost {
        let dx = a.0.abs_diff(b.0);
        let dy = a.1.abs_diff(b.1);
        OctileCost {
            straight: dx.max(dy) - dx.min(dy),
            diagonal: dx.min(dy),
        }
    }
}

impl Ord for OctileCost {
    /// By length; the move counts break ties only so the order agrees with `Eq`.
    fn cmp(&self, other: &Self) -> Ordering {
        self.length()
            .total_cmp(&other.length())
            .then((self.straight, self.diagonal).cmp(&(other.straight, other.diagonal)))
    }
}

impl PartialOrd for OctileCost {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Add for OctileCost {
    type Output = OctileCost;
    fn add(self, other: OctileCost) -> OctileCost {
        OctileCost {
            straight: self.straight + other.straight,
            diagonal: self.diagonal + other.diagonal,
        }
    }
}

impl Zero for OctileCost {
    fn zero() -> OctileCost {
        OctileCost::default()
    }
    fn is_zero(&self) -> bool {
        *self == OctileCost::default()
    }
}

/// A shortest path: its cells from start to goal (both included) and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Cells (i, j) with j counted from the bottom, as in [`OccupancyGrid`].
    pub cells: Vec<(u32, u32)>,
    pub cost: OctileCost,
}

impl GridPath {
    /// The path's length in cells (multiply by the map's resolution for world units).
    pub fn length(&self) -> f64 {
        self.cost.length()
    }
}

const STRAIGHT: OctileCost = OctileCost {
    straight: 1,
    diagonal: 0,
};
const DIAGONAL: OctileCost = OctileCost {
    straight: 0,
    diagonal: 1,
};

fn free(grid: &OccupancyGrid, i: i64, j: i64) -> bool {
    i >= 0
        && j >= 0
        && i < grid.width as i64
        && j < grid.height as i64
        && grid.at(i as u32, j as u32) == Occupancy::Free
}

/// The cells one move from (i, j), with the move's cost.
fn moves(grid: &OccupancyGrid, (i, j): (u32, u32)) -> Vec<((u32, u32), OctileCost)> {
    let (x, y) = (i as i64, j as i64);
    let mut next = Vec::with_capacity(8);
    for dy in -1..=1_i64 {
        for dx in -1..=1_i64 {
            if (dx, dy) == (0, 0) || !free(grid, x + dx, y + dy) {
                continue;
            }
            let diagonal = dx != 0 && dy != 0;
            if diagonal && !(free(grid, x + dx, y) && free(grid, x, y + dy)) {
                continue; // no corner cutting
            }
            let cell = ((x + dx) as u32, (y + dy) as u32);
            next.push((cell, if diagonal { DIAGONAL } else { STRAIGHT }));
        }
    }
    next
}

/// A shortest path from `start` to `goal` (cells (i, j), j from the bottom), or `None` when
/// either is blocked or outside the map, or no path joins them.
pub fn shortest_path(
    grid: &OccupancyGrid,
    start: (u32, u32),
    goal: (u32, u32),
) -> Option<GridPath> {
    let inside = |(i, j): (u32, u32)| free(grid, i as i64, j as i64);
    if !inside(start) || !inside(goal) {
        return None;
    }
    let (cells, cost) = astar(
        &start,
        |&cell| moves(grid, cell),
        // The octile distance never overestimates and is consistent: an admissible heuristic.
        |&cell| OctileCost::between(cell, goal),
        |&cell| cell == goal,
    )?;
    Some(GridPath { cells, cost })
}

#[cfg(test)]
mod tests {
    use super::super::movingai::parse_map;
    use super::*;

    #[test]
    fn open_grids_give_the_octile_distance() {
        let map = parse_map(
            "type octile\nheight 4\nwidth 6\nmap\n......\n......\n......\n......\n",
            "t.map",
        )
        .unwrap();
        let path = shortest_path(&map, (0, 0), (5, 2)).unwrap();
        assert_eq!(
            path.cost,
            OctileCost {
                straight: 3,
                diagonal: 2
            }
        );
        assert_eq!(path.cells.first(), Some(&(0, 0)));
        assert_eq!(path.cells.last(), Some(&(5, 2)));
        assert_eq!(path.cells.len(), 6);
        assert_eq!(shortest_path(&map, (1, 1), (1, 1)).unwrap().length(), 0.0);
    }

    #[test]
    fn corners_are_not_cut_and_walls_block() {
        // Row 0 of the text is the top: the blocked cell is (1, 0) in grid terms, so the
        // diagonal (0, 0) → (1, 1) would cut its corner and has to go round: 2 straight moves.
        let map = parse_map("type octile\nheight 2\nwidth 2\nmap\n..\n.@\n", "t.map").unwrap();
        assert_eq!(map.at(1, 0), Occupancy::Occupied);
        let path = shortest_path(&map, (0, 0), (1, 1)).unwrap();
        assert_eq!(path.length(), 2.0);
        assert_eq!(shortest_path(&map, (0, 0), (1, 0)), None, "a blocked goal");

        let walled = parse_map(
            "type octile\nheight 3\nwidth 3\nmap\n.@.\n.@.\n.@.\n",
            "t.map",
        )
        .unwrap();
        assert_eq!(shortest_path(&walled, (0, 0), (2, 2)), None);
    }

    #[test]
    fn costs_order_by_true_length() {
        let a = OctileCost {
            straight: 3,
            diagonal: 0,
        };
        let b = OctileCost {
            straight: 0,
            diagonal: 2,
        };
        assert!(b < a, "2√2 < 3");
        assert!(a + b > a);
    }
}
