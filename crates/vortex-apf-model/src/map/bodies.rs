//! A map's blocked cells as bodies: each 8-connected component of blocked cells is one obstacle,
//! its body the union of its cells' closed squares. ρ for a component is the Euclidean distance
//! from q to that union and ∇ρ the unit vector from the body's nearest point to q.
//!
//! The distance to a union of squares from outside is reached on a square of a boundary cell (a
//! blocked cell with a 4-neighbour that is not blocked), so only those are indexed, in square
//! bins; a query visits the bins its reach overlaps, and keeps each component's nearest square.

use glam::DVec2;

use super::{OccupancyGrid, UnknownAs};

/// Cells a side of one index bin.
const BIN_CELLS: u32 = 8;
/// The label of a passable cell: no component holds it.
pub const NO_COMPONENT: u32 = u32::MAX;
const NONE: u32 = NO_COMPONENT;

/// One obstacle of a map.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// The mean of its cells' centres: where `auto` measures the side of the obstacle–goal line.
    pub centroid: DVec2,
    pub cells: usize,
}

/// The bodies of a map, ready to be asked for distances.
#[derive(Debug, Clone, PartialEq)]
pub struct MapBodies {
    pub grid: OccupancyGrid,
    pub unknown: UnknownAs,
    pub components: Vec<Component>,
    /// Component of each cell, row-major from the bottom; `NONE` where the cell is passable.
    labels: Vec<u32>,
    /// Boundary cells (i, j, component) of each bin, bins row-major.
    bins: Vec<Vec<(u32, u32, u32)>>,
    bins_x: u32,
    bins_y: u32,
}

impl MapBodies {
    pub fn new(grid: OccupancyGrid, unknown: UnknownAs) -> MapBodies {
        let blocked: Vec<bool> = grid.cells.iter().map(|&c| unknown.blocks(c)).collect();
        let (labels, components) = label_components(&grid, &blocked);
        let bins_x = grid.width.div_ceil(BIN_CELLS);
        let bins_y = grid.height.div_ceil(BIN_CELLS);
        let mut bodies = MapBodies {
            grid,
            unknown,
            components,
            labels,
            bins: vec![Vec::new(); (bins_x * bins_y) as usize],
            bins_x,
            bins_y,
        };
        bodies.index_boundary();
        bodies
    }

    fn label(&self, i: i64, j: i64) -> u32 {
        let (w, h) = (self.grid.width as i64, self.grid.height as i64);
        if i < 0 || j < 0 || i >= w || j >= h {
            return NONE;
        }
        self.labels[(j * w + i) as usize]
    }

    fn index_boundary(&mut self) {
        for j in 0..self.grid.height {
            for i in 0..self.grid.width {
                let c = self.label(i as i64, j as i64);
                let (x, y) = (i as i64, j as i64);
                let open = [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                    .iter()
                    .any(|&(a, b)| self.label(a, b) == NONE);
                if c != NONE && open {
                    let bin = (j / BIN_CELLS) * self.bins_x + i / BIN_CELLS;
                    self.bins[bin as usize].push((i, j, c));
                }
            }
        }
    }

    /// The component of each cell, row-major from the bottom (as [`OccupancyGrid::cells`]),
    /// [`NO_COMPONENT`] where the cell is passable: what a GPU kernel looks a position up in.
    pub fn labels(&self) -> &[u32] {
        &self.labels
    }

    /// Every boundary cell (i, j, component): a blocked cell with a 4-neighbour that is not
    /// blocked (or the map's edge). The distance to a body from outside it is reached on one of
    /// these, so they are all a distance query needs besides [`MapBodies::labels`]. Each comes
    /// once, in no particular order.
    pub fn boundary_cells(&self) -> impl Iterator<Item = (u32, u32, u32)> + '_ {
        self.bins.iter().flatten().copied()
    }

    /// The component whose body holds `q` (a blocked cell's closed square), if any.
    pub fn component_at(&self, q: DVec2) -> Option<usize> {
        let (i, j) = self.grid.cell_of(q)?;
        let c = self.labels[j as usize * self.grid.width as usize + i as usize];
        (c != NONE).then_some(c as usize)
    }

    /// Calls `f(component, ρ, ∇ρ)` once for every component whose body lies within `reach` of
    /// `q`, with the exact distance to its body and the unit vector from its nearest point to
    /// `q`. On a body, however deep inside, ρ is 0 and ∇ρ zero: only boundary cells are
    /// indexed, so the body holding `q` is found from `q`'s own cell. Components come in no
    /// particular order.
    pub fn near(&self, q: DVec2, reach: f64, f: impl FnMut(usize, f64, DVec2)) {
        self.near_with(q, reach, &mut Vec::new(), f);
    }

    /// [`MapBodies::near`] with `nearest` as its scratch list (emptied first), for a caller that
    /// asks at every step and keeps one list instead of allocating one each time. The list holds
    /// each component's nearest cell by squared distance, the root taken once per component.
    pub fn near_with(
        &self,
        q: DVec2,
        reach: f64,
        nearest: &mut Vec<(u32, f64, DVec2)>,
        mut f: impl FnMut(usize, f64, DVec2),
    ) {
        nearest.clear();
        if let Some(c) = self.component_at(q) {
            nearest.push((c as u32, 0.0, q));
        }
        let g = &self.grid;
        let bin_side = g.resolution * BIN_CELLS as f64;
        let lo = ((q - reach - g.origin) / bin_side).floor();
        let hi = ((q + reach - g.origin) / bin_side).floor();
        let clamp = |v: f64, n: u32| v.clamp(0.0, n as f64 - 1.0) as u32;
        if hi.x < 0.0 || hi.y < 0.0 || lo.x >= self.bins_x as f64 || lo.y >= self.bins_y as f64 {
            return;
        }
        for by in clamp(lo.y, self.bins_y)..=clamp(hi.y, self.bins_y) {
            for bx in clamp(lo.x, self.bins_x)..=clamp(hi.x, self.bins_x) {
                for &(i, j, c) in &self.bins[(by * self.bins_x + bx) as usize] {
                    let min = g.origin + g.resolution * DVec2::new(i as f64, j as f64);
                    let closest = q.clamp(min, min + g.resolution);
                    // Out of reach by squares first: most cells of the bins are, and their
                    // distance is never needed.
                    let squared = q.distance_squared(closest);
                    if !crate::roots::sqrt_le(squared, reach) {
                        continue;
                    }
                    match nearest.iter_mut().find(|n| n.0 == c) {
                        Some(n) if crate::roots::nearer(squared, n.1) => *n = (c, squared, closest),
                        Some(_) => {}
                        None => nearest.push((c, squared, closest)),
                    }
                }
            }
        }
        for &(c, squared, closest) in nearest.iter() {
            let d = squared.sqrt();
            let away = if d > 0.0 {
                (q - closest) / d
            } else {
                DVec2::ZERO
            };
            f(c as usize, d, away);
        }
    }
}

/// 8-connected components of the blocked cells, by flood fill: each cell's label and each
/// component's centroid and size, components numbered in the order their first cell is met.
fn label_components(grid: &OccupancyGrid, blocked: &[bool]) -> (Vec<u32>, Vec<Component>) {
    let (w, h) = (grid.width as i64, grid.height as i64);
    let mut labels = vec![NONE; blocked.len()];
    let mut components = Vec::new();
    let mut stack = Vec::new();
    for start in 0..blocked.len() {
        if !blocked[start] || labels[start] != NONE {
            continue;
        }
        let id = components.len() as u32;
        let (mut sum, mut cells) = (DVec2::ZERO, 0usize);
        labels[start] = id;
        stack.push(start);
        while let Some(k) = stack.pop() {
            let (i, j) = (k as i64 % w, k as i64 / w);
            sum += grid.centre(i as u32, j as u32);
            cells += 1;
            for (di, dj) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= w || b >= h {
                    continue;
                }
                let n = (b * w + a) as usize;
                if blocked[n] && labels[n] == NONE {
                    labels[n] = id;
                    stack.push(n);
                }
            }
        }
        components.push(Component {
            centroid: sum / cells as f64,
            cells,
        });
    }
    (labels, components)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::movingai::parse_map;
    use crate::map::Occupancy;

    fn bodies(rows: &str) -> MapBodies {
        let h = rows.lines().count();
        let w = rows.lines().next().unwrap().len();
        let text = format!("type octile\nheight {h}\nwidth {w}\nmap\n{rows}");
        MapBodies::new(parse_map(&text, "t.map").unwrap(), UnknownAs::Obstacle)
    }

    #[test]
    fn diagonal_neighbours_join_one_component() {
        let b = bodies("@....\n.@...\n....@\n");
        // Numbered from the bottom row up: the lone cell at the lower right comes first.
        assert_eq!(b.components.len(), 2);
        assert_eq!(b.components[1].cells, 2);
        assert_eq!(b.component_at(DVec2::new(4.5, 0.5)), Some(0));
        assert_eq!(b.component_at(DVec2::new(0.5, 2.5)), Some(1));
        assert_eq!(b.component_at(DVec2::new(1.5, 1.5)), Some(1));
        assert_eq!(b.component_at(DVec2::new(2.5, 1.5)), None);
    }

    #[test]
    fn distances_are_to_the_nearest_square_of_each_component() {
        // Two walls: column 0 (rows 0..5) and a block at (6..8, 2).
        let b = bodies("@.......\n@.......\n@.....@@\n@.......\n@.......\n");
        let q = DVec2::new(3.0, 2.5);
        let mut seen = Vec::new();
        b.near(q, 10.0, |c, d, away| seen.push((c, d, away)));
        seen.sort_by_key(|s| s.0);
        assert_eq!(seen.len(), 2);
        let (wall, block) = (seen[0], seen[1]);
        assert!(
            (wall.1 - 2.0).abs() < 1e-12 && wall.2 == DVec2::X,
            "{wall:?}"
        );
        assert!(
            (block.1 - 3.0).abs() < 1e-12 && block.2 == -DVec2::X,
            "{block:?}"
        );
        let mut near_only = 0;
        b.near(q, 2.5, |_, _, _| near_only += 1);
        assert_eq!(near_only, 1, "the block is beyond a reach of 2.5");
        // From a corner's diagonal, the nearest point is the corner itself.
        b.near(DVec2::new(4.0, 4.0), 10.0, |c, d, _| {
            if c == 1 {
                assert!((d - (4.0f64 + 1.0).sqrt()).abs() < 1e-12, "{d}");
            }
        });
    }

    #[test]
    fn deep_inside_a_body_the_distance_is_zero() {
        let b = bodies(
            "@@@@@@@@@@@@@@@@@@@@@@@@\n@@@@@@@@@@@@@@@@@@@@@@@@\n@@@@@@@@@@@@@@@@@@@@@@@@\n",
        );
        let mut seen = Vec::new();
        b.near(DVec2::new(12.5, 1.5), 0.5, |c, d, away| {
            seen.push((c, d, away))
        });
        assert_eq!(seen, [(0, 0.0, DVec2::ZERO)]);
    }

    #[test]
    fn unknown_cells_block_only_when_the_scene_says_so() {
        let grid = OccupancyGrid {
            width: 2,
            height: 1,
            resolution: 0.5,
            origin: DVec2::ZERO,
            cells: vec![Occupancy::Unknown, Occupancy::Free],
        };
        assert_eq!(
            MapBodies::new(grid.clone(), UnknownAs::Obstacle)
                .components
                .len(),
            1
        );
        assert!(MapBodies::new(grid, UnknownAs::Free).components.is_empty());
    }
}
