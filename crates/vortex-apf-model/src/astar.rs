//! The reference path length: A* on an occupancy grid (bodies inflated by a safety margin),
//! then shortened by line-of-sight, so APF paths are compared with a near-optimal one rather
//! than with a staircase.

use glam::DVec2;
use pathfinding::prelude::astar;

use crate::geometry::signed_distance;
use crate::scene::Scene;

/// Cost of a straight and of a diagonal move in milli-cells: integers because A* needs a totally
/// ordered cost type. The planner's guide (`planner/guide.rs`) searches with the same costs.
pub(crate) const STRAIGHT: u64 = 1000;
pub(crate) const DIAGONAL: u64 = 1414;
/// The eight moves of a grid search, straight ones first.
pub(crate) const NEIGHBOURS: [(i64, i64); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

#[derive(Debug, Clone, Copy)]
pub struct AstarConfig {
    /// Side of one occupancy cell, in world units.
    pub resolution: f64,
    /// Free space kept around every body.
    pub margin: f64,
}

impl Default for AstarConfig {
    fn default() -> Self {
        AstarConfig {
            resolution: 2.0,
            margin: 2.0,
        }
    }
}

struct Occupancy<'a> {
    scene: &'a Scene,
    cfg: AstarConfig,
    width: usize,
    height: usize,
    blocked: Vec<bool>,
}

impl<'a> Occupancy<'a> {
    fn new(scene: &'a Scene, cfg: AstarConfig) -> Self {
        let size = scene.bounds.size();
        let width = (size.x / cfg.resolution).ceil().max(1.0) as usize;
        let height = (size.y / cfg.resolution).ceil().max(1.0) as usize;
        let mut grid = Occupancy {
            scene,
            cfg,
            width,
            height,
            blocked: vec![false; width * height],
        };
        // Rasterise each body over its own bounding box only: far cheaper than testing every
        // cell against every obstacle.
        for o in &scene.obstacles {
            let reach = o.extent() + cfg.margin + cfg.resolution;
            let c = o.centroid();
            let (x0, y0) = grid.cell_of(c - DVec2::splat(reach));
            let (x1, y1) = grid.cell_of(c + DVec2::splat(reach));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if signed_distance(&o.shape, grid.centre(x, y)) < cfg.margin {
                        grid.blocked[y * width + x] = true;
                    }
                }
            }
        }
        grid
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let rel = (p - self.scene.bounds.min) / self.cfg.resolution;
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        (clamp(rel.x, self.width), clamp(rel.y, self.height))
    }

    fn centre(&self, x: usize, y: usize) -> DVec2 {
        self.scene.bounds.min + (DVec2::new(x as f64, y as f64) + 0.5) * self.cfg.resolution
    }

    fn free(&self, x: i64, y: i64) -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < self.width
            && (y as usize) < self.height
            && !self.blocked[y as usize * self.width + x as usize]
    }

    /// Whether the straight segment stays clear of every inflated body.
    fn line_of_sight(&self, a: DVec2, b: DVec2) -> bool {
        let samples = (a.distance(b) / (0.5 * self.cfg.resolution)).ceil() as usize;
        (0..=samples).all(|i| {
            let p = a.lerp(b, i as f64 / samples.max(1) as f64);
            self.scene
                .obstacles
                .iter()
                .all(|o| signed_distance(&o.shape, p) >= self.cfg.margin)
        })
    }
}

/// Length of a near-shortest collision-free path from start to goal, or `None` if the occupancy
/// grid has no path (the scene is unsolvable at this margin).
pub fn reference_length(scene: &Scene, cfg: AstarConfig) -> Option<f64> {
    let grid = Occupancy::new(scene, cfg);
    let start = grid.cell_of(scene.start);
    let goal = grid.cell_of(scene.goal);
    let (cells, _) = astar(
        &(start.0 as i64, start.1 as i64),
        |&(x, y)| {
            let mut next = Vec::with_capacity(8);
            for (dx, dy) in NEIGHBOURS {
                let diagonal = dx != 0 && dy != 0;
                // No cutting corners between two blocked cells.
                if grid.free(x + dx, y + dy)
                    && (!diagonal || (grid.free(x + dx, y) && grid.free(x, y + dy)))
                {
                    next.push(((x + dx, y + dy), if diagonal { DIAGONAL } else { STRAIGHT }));
                }
            }
            next
        },
        |&(x, y)| {
            let (dx, dy) = (
                (x - goal.0 as i64).unsigned_abs(),
                (y - goal.1 as i64).unsigned_abs(),
            );
            STRAIGHT * dx.max(dy) + (DIAGONAL - STRAIGHT) * dx.min(dy)
        },
        |&(x, y)| (x as usize, y as usize) == goal,
    )?;
    let mut points: Vec<DVec2> = cells
        .iter()
        .map(|&(x, y)| grid.centre(x as usize, y as usize))
        .collect();
    points[0] = scene.start;
    *points.last_mut().expect("A* paths hold at least the start") = scene.goal;
    Some(shortcut_length(&grid, &points))
}

/// Greedy string pulling: from each kept point, jump to the furthest point still in sight.
fn shortcut_length(grid: &Occupancy, points: &[DVec2]) -> f64 {
    let mut length = 0.0;
    let mut i = 0;
    while i + 1 < points.len() {
        let mut j = points.len() - 1;
        while j > i + 1 && !grid.line_of_sight(points[i], points[j]) {
            j -= 1;
        }
        length += points[i].distance(points[j]);
        i = j;
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_space_gives_the_straight_line_and_walls_block() {
        let text = r#"
            bounds = [0.0, 0.0, 100.0, 100.0]
            start = [10.0, 50.0]
            goal = [90.0, 50.0]
            [gains]
            k_a = 1.0
            k_r = 1.0
            rho0 = 5.0
        "#;
        let open = Scene::from_toml_str(text, "t", &[]).unwrap();
        let length = reference_length(&open, AstarConfig::default()).unwrap();
        assert!((length - 80.0).abs() < 1e-9, "{length}");

        let wall = format!("{text}\n[[obstacles]]\nvertices = [[45.0, -1.0], [55.0, -1.0], [55.0, 101.0], [45.0, 101.0]]\n");
        let blocked = Scene::from_toml_str(&wall, "t", &[]).unwrap();
        assert_eq!(reference_length(&blocked, AstarConfig::default()), None);

        let disc = format!("{text}\n[[obstacles]]\ncenter = [50.0, 50.0]\nradius = 20.0\n");
        let around = Scene::from_toml_str(&disc, "t", &[]).unwrap();
        let length = reference_length(&around, AstarConfig::default()).unwrap();
        // Tangent–arc–tangent around the inflated disc is about 97.5 long.
        assert!(length > 90.0 && length < 102.0, "{length}");
    }
}
