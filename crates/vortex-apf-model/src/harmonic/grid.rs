//! The harmonic solve's grid: which cells are free, blocked or the goal.
//!
//! A map scene solves on the map's own cells. A geometric scene gets square cells over its
//! bounds, `field.harmonic_cells` of them along the longer side (the shorter side is rounded up,
//! and cells whose centre falls outside the bounds are blocked). A cell is blocked when its
//! centre lies inside a body or outside the bounds, or when it is a map's blocked cell; a point
//! obstacle (whose body is a disc of ρ_min, far smaller than a cell) blocks the cell holding it,
//! so it is not invisible to the solve. The goal's cell is the goal even if a body covers its
//! centre. The ring of cells just outside the grid counts as blocked too.

use glam::DVec2;

use super::HarmonicSettings;
use crate::geometry::signed_distance;
use crate::map::bodies::NO_COMPONENT;
use crate::scene::{Scene, Shape};

/// What one cell holds, with the codes the WGSL kernel reads (mirrored in `harmonic.wgsl`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Cell {
    Free = 0,
    Obstacle = 1,
    Goal = 2,
}

/// The grid a harmonic potential is solved on: `width` × `height` square cells of side `cell`,
/// the lower-left corner at `origin`, row-major from the bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicGrid {
    pub width: u32,
    pub height: u32,
    pub origin: DVec2,
    pub cell: f64,
    pub cells: Vec<Cell>,
}

impl HarmonicGrid {
    /// The grid of `scene` under `settings` (see the module's rules).
    pub fn of_scene(scene: &Scene, settings: &HarmonicSettings) -> HarmonicGrid {
        let mut grid = HarmonicGrid::frame(scene, settings);
        if let Some(map) = &scene.map {
            for (cell, &label) in grid.cells.iter_mut().zip(map.bodies.labels()) {
                if label != NO_COMPONENT {
                    *cell = Cell::Obstacle;
                }
            }
        }
        grid.block_outside(scene);
        grid.block_bodies(scene);
        let goal = grid.cell_of(scene.goal);
        let k = grid.index(goal.0, goal.1);
        grid.cells[k] = Cell::Goal;
        grid
    }

    /// The cells' geometry, all free: the map's, or square cells over the bounds.
    fn frame(scene: &Scene, settings: &HarmonicSettings) -> HarmonicGrid {
        let (width, height, origin, cell) = geometry(scene, settings);
        HarmonicGrid {
            width,
            height,
            origin,
            cell,
            cells: vec![Cell::Free; width as usize * height as usize],
        }
    }

    fn block_outside(&mut self, scene: &Scene) {
        for j in 0..self.height {
            for i in 0..self.width {
                if !scene.bounds.contains(self.centre(i, j)) {
                    let k = self.index(i, j);
                    self.cells[k] = Cell::Obstacle;
                }
            }
        }
    }

    /// Blocks the cells whose centre is inside a geometric body, visiting only the cells of each
    /// body's bounding box.
    fn block_bodies(&mut self, scene: &Scene) {
        for o in &scene.obstacles {
            if let Shape::Point { center } = o.shape {
                if let Some((i, j)) = self.cell_inside(center) {
                    let k = self.index(i, j);
                    self.cells[k] = Cell::Obstacle;
                }
                continue;
            }
            let (c, r) = (o.centroid(), o.extent());
            let (i0, j0) = self.cell_of(c - r);
            let (i1, j1) = self.cell_of(c + r);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    if signed_distance(&o.shape, self.centre(i, j)) < 0.0 {
                        let k = self.index(i, j);
                        self.cells[k] = Cell::Obstacle;
                    }
                }
            }
        }
    }

    pub fn index(&self, i: u32, j: u32) -> usize {
        j as usize * self.width as usize + i as usize
    }

    pub fn at(&self, i: u32, j: u32) -> Cell {
        self.cells[self.index(i, j)]
    }

    /// The centre of cell (i, j).
    pub fn centre(&self, i: u32, j: u32) -> DVec2 {
        self.origin + self.cell * DVec2::new(i as f64 + 0.5, j as f64 + 0.5)
    }

    /// The cell holding `q`, clamped onto the grid.
    pub fn cell_of(&self, q: DVec2) -> (u32, u32) {
        let c = ((q - self.origin) / self.cell).floor();
        let clamp = |v: f64, n: u32| v.clamp(0.0, n as f64 - 1.0) as u32;
        (clamp(c.x, self.width), clamp(c.y, self.height))
    }

    /// The cell holding `q`, or `None` off the grid.
    pub fn cell_inside(&self, q: DVec2) -> Option<(u32, u32)> {
        let c = ((q - self.origin) / self.cell).floor();
        let inside =
            c.x >= 0.0 && c.y >= 0.0 && c.x < self.width as f64 && c.y < self.height as f64;
        inside.then_some((c.x as u32, c.y as u32))
    }

    /// The goal's cell.
    pub fn goal(&self) -> (u32, u32) {
        let k = self
            .cells
            .iter()
            .position(|&c| c == Cell::Goal)
            .expect("every harmonic grid holds the goal");
        (
            (k % self.width as usize) as u32,
            (k / self.width as usize) as u32,
        )
    }

    /// The grid one level coarser, each cell standing for 2 × 2: the goal where one of them is
    /// the goal, blocked where any is blocked (cells past the fine grid's edge count as blocked).
    /// Blocking on any keeps walls closed, so a coarse solve never leaks round a thin wall and
    /// starts the fine one too high behind it; a passage too narrow for the coarse grid is
    /// filled in by the fine solve instead.
    pub fn coarser(&self) -> HarmonicGrid {
        let (width, height) = (self.width.div_ceil(2), self.height.div_ceil(2));
        let mut cells = Vec::with_capacity(width as usize * height as usize);
        for j in 0..height {
            for i in 0..width {
                let children = [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(di, dj)| {
                    let (x, y) = (2 * i + di, 2 * j + dj);
                    if x < self.width && y < self.height {
                        self.at(x, y)
                    } else {
                        Cell::Obstacle
                    }
                });
                cells.push(if children.contains(&Cell::Goal) {
                    Cell::Goal
                } else if children.contains(&Cell::Obstacle) {
                    Cell::Obstacle
                } else {
                    Cell::Free
                });
            }
        }
        HarmonicGrid {
            width,
            height,
            origin: self.origin,
            cell: 2.0 * self.cell,
            cells,
        }
    }
}

/// Width, height, origin and cell side of `scene`'s grid.
fn geometry(scene: &Scene, settings: &HarmonicSettings) -> (u32, u32, DVec2, f64) {
    match &scene.map {
        Some(map) => {
            let g = &map.bodies.grid;
            (g.width, g.height, g.origin, g.resolution)
        }
        None => {
            let size = scene.bounds.max - scene.bounds.min;
            let cell = size.max_element() / settings.cells as f64;
            let count = |side: f64| ((side / cell - 1e-9).ceil() as u32).max(1);
            (count(size.x), count(size.y), scene.bounds.min, cell)
        }
    }
}
