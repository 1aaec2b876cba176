//! The guided escape's reference: a shortest-path tree toward the goal over an occupancy grid,
//! computed once per scene (one Dijkstra search from the goal, 8-connected, no corner cutting),
//! so that every start — one plan or every cell of a basin map — reads its A* path from the same
//! table. The guided robot's attraction pulls toward the point `planner.lookahead` ahead of it
//! along that path, as python_motion_planning's APF local planner pulls toward a lookahead point
//! of its global path; the mode's repulsion or vortex is kept.
//!
//! The grid is the map's own cells on a map scene, else cells of about two steps (at most 512
//! along a side) over the bounds; a cell is blocked when its centre lies in a body or within one
//! cell of a geometric obstacle. A move's cost grows within ρ0 of a blocked cell (up to
//! 1 + CLEARANCE_PENALTY times its length next to one), so the path keeps to the middle of a
//! corridor, where the repulsion lets the robot follow it, instead of hugging a wall.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::DVec2;

use crate::astar::{DIAGONAL, NEIGHBOURS, STRAIGHT};
use crate::geometry::signed_distance;
use crate::obstacle_index::ObstacleIndex;

/// No next cell: the goal's own cell, a blocked cell, or one the goal cannot be reached from.
const NONE: u32 = u32::MAX;
/// Most cells along a side of a geometric scene's grid.
const MAX_SIDE: f64 = 512.0;
/// Extra cost of a move beside a blocked cell, as a multiple of its length; it falls off
/// quadratically to nothing at ρ0.
const CLEARANCE_PENALTY: f64 = 4.0;

/// Every free cell's next cell toward the goal.
#[derive(Debug, Clone)]
pub struct Guide {
    origin: DVec2,
    resolution: f64,
    width: usize,
    height: usize,
    next: Vec<u32>,
    goal_cell: usize,
    goal: DVec2,
}

impl Guide {
    /// The tree of `index`'s scene, or `None` when the goal's cell is blocked.
    pub fn new(index: &ObstacleIndex) -> Option<Guide> {
        let scene = index.scene();
        let (origin, resolution) = match &scene.map {
            Some(map) => (map.bodies.grid.origin, map.bodies.grid.resolution),
            None => {
                let side = scene.bounds.size().max_element();
                (
                    scene.bounds.min,
                    (2.0 * scene.planner.step).max(side / MAX_SIDE),
                )
            }
        };
        let cells = ((scene.bounds.max - origin) / resolution).ceil();
        let (width, height) = (cells.x.max(1.0) as usize, cells.y.max(1.0) as usize);
        let centre = |k: usize| {
            origin + (DVec2::new((k % width) as f64, (k / width) as f64) + 0.5) * resolution
        };
        let blocked: Vec<bool> = (0..width * height)
            .map(|k| {
                let p = centre(k);
                index.obstacle_containing(p).is_some()
                    || index
                        .near(p)
                        .any(|i| signed_distance(&scene.obstacles[i].shape, p) < resolution)
            })
            .collect();
        let mut guide = Guide {
            origin,
            resolution,
            width,
            height,
            next: vec![NONE; width * height],
            goal_cell: 0,
            goal: scene.goal,
        };
        guide.goal_cell = guide.cell_of(scene.goal)?;
        if blocked[guide.goal_cell] {
            return None;
        }
        let clearance = guide.clearance(&blocked);
        let rho0_cells = scene.gains.rho0 / resolution;
        let weight: Vec<u64> = clearance
            .iter()
            .map(|&c| {
                let short = (1.0 - c as f64 / (STRAIGHT as f64 * rho0_cells)).max(0.0);
                (1000.0 * (1.0 + CLEARANCE_PENALTY * short * short)) as u64
            })
            .collect();
        guide.search(&blocked, &weight);
        Some(guide)
    }

    fn cell_of(&self, q: DVec2) -> Option<usize> {
        let c = ((q - self.origin) / self.resolution).floor();
        let inside = c.x >= 0.0 && c.y >= 0.0;
        let (i, j) = (c.x as usize, c.y as usize);
        (inside && i < self.width && j < self.height).then_some(j * self.width + i)
    }

    /// Each cell's octile distance to the nearest blocked cell, in thousandths of a cell (the
    /// grid's edge counts as free: the bounds are not a wall).
    fn clearance(&self, blocked: &[bool]) -> Vec<u64> {
        let mut distance = vec![u64::MAX; blocked.len()];
        let mut heap = BinaryHeap::new();
        for (k, _) in blocked.iter().enumerate().filter(|(_, &b)| b) {
            distance[k] = 0;
            heap.push(Reverse((0u64, k)));
        }
        self.dijkstra(&mut distance, &mut heap, |_, _| true, |_| 1000, |_, _| {});
        distance
    }

    /// Dijkstra from the goal's cell over the free cells, each move's length times its target's
    /// `weight` (thousandths): each free cell learns its neighbour on a cheapest path.
    fn search(&mut self, blocked: &[bool], weight: &[u64]) {
        let mut cost = vec![u64::MAX; blocked.len()];
        let mut heap = BinaryHeap::new();
        cost[self.goal_cell] = 0;
        heap.push(Reverse((0u64, self.goal_cell)));
        let mut next = std::mem::take(&mut self.next);
        let free = |n: usize| !blocked[n];
        self.dijkstra(
            &mut cost,
            &mut heap,
            |from, to| free(from) && free(to),
            |n| weight[n],
            |n, k| next[n] = k as u32,
        );
        self.next = next;
    }

    /// The 8-connected search both passes share: a diagonal move needs both cells beside it
    /// `open`, and costs √2 times a straight one; `improved(n, k)` hears that n's best way is k.
    fn dijkstra(
        &self,
        cost: &mut [u64],
        heap: &mut BinaryHeap<Reverse<(u64, usize)>>,
        open: impl Fn(usize, usize) -> bool,
        weight: impl Fn(usize) -> u64,
        mut improved: impl FnMut(usize, usize),
    ) {
        let (w, h) = (self.width as i64, self.height as i64);
        while let Some(Reverse((c, k))) = heap.pop() {
            if c > cost[k] {
                continue;
            }
            let (i, j) = ((k % self.width) as i64, (k / self.width) as i64);
            let at = |di: i64, dj: i64| {
                let (x, y) = (i + di, j + dj);
                (x >= 0 && y >= 0 && x < w && y < h).then(|| (y * w + x) as usize)
            };
            for (di, dj) in NEIGHBOURS {
                let Some(n) = at(di, dj).filter(|&n| open(k, n)) else {
                    continue;
                };
                let diagonal = di != 0 && dj != 0;
                if diagonal {
                    let side = |c: Option<usize>| c.is_some_and(|c| open(k, c));
                    if !(side(at(di, 0)) && side(at(0, dj))) {
                        continue;
                    }
                }
                let length = if diagonal { DIAGONAL } else { STRAIGHT };
                let through = c + length * weight(n) / 1000;
                if through < cost[n] {
                    cost[n] = through;
                    improved(n, k);
                    heap.push(Reverse((through, n)));
                }
            }
        }
    }

    /// The point `lookahead` ahead of `q` along its path to the goal: the centre of the cell that
    /// many cells on (the goal itself once the path ends there), or `None` where `q`'s cell has no
    /// path (blocked, outside the grid, or cut off), so the robot feels the plain attraction.
    pub fn aim(&self, q: DVec2, lookahead: f64) -> Option<DVec2> {
        let mut k = self.cell_of(q)?;
        if k != self.goal_cell && self.next[k] == NONE {
            return None;
        }
        let cells = (lookahead / self.resolution).ceil().max(1.0) as usize;
        for _ in 0..cells {
            if k == self.goal_cell {
                return Some(self.goal);
            }
            k = self.next[k] as usize;
        }
        if k == self.goal_cell {
            return Some(self.goal);
        }
        let (i, j) = (k % self.width, k / self.width);
        Some(self.origin + (DVec2::new(i as f64, j as f64) + 0.5) * self.resolution)
    }
}
