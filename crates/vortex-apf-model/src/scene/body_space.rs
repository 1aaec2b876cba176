//! The configuration space of a robot with a radius: every body grown by it, so that a
//! distance from the robot's centre to a grown body is the distance from its surface to the
//! body as written. Growing is exact for discs, points and polygons (a polygon grown by r is
//! its Minkowski sum with a disc of radius r); a map's cells grow to the cell: a free cell is
//! blocked when its centre lies within r of a blocked cell's square.

use std::sync::Arc;

use glam::DVec2;

use super::{Scene, Shape};
use crate::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};

impl Shape {
    /// The body a robot of radius `r` must keep its centre out of.
    pub fn grown(&self, r: f64) -> Shape {
        match self {
            Shape::Point { .. } if r == 0.0 => self.clone(),
            Shape::Point { center } => Shape::Circle {
                center: *center,
                radius: r,
            },
            Shape::Circle { center, radius } => Shape::Circle {
                center: *center,
                radius: radius + r,
            },
            Shape::Polygon { vertices, rounding } => Shape::Polygon {
                vertices: vertices.clone(),
                rounding: rounding + r,
            },
        }
    }

    /// The body as written, from its [`Shape::grown`] twin: a disc no wider than `r` was a
    /// point.
    pub fn as_written(&self, r: f64) -> Shape {
        match self {
            _ if r == 0.0 => self.clone(),
            Shape::Circle { center, radius } if *radius <= r => Shape::Point { center: *center },
            Shape::Circle { center, radius } => Shape::Circle {
                center: *center,
                radius: radius - r,
            },
            Shape::Polygon { vertices, rounding } => Shape::Polygon {
                vertices: vertices.clone(),
                rounding: (rounding - r).max(0.0),
            },
            Shape::Point { .. } => self.clone(),
        }
    }
}

impl Scene {
    /// The scene planned for `robot` instead of its own point robot: its bodies, as written,
    /// grown by the robot's radius. (A study puts one robot in every scene it generates.)
    pub fn with_robot(mut self, robot: &super::Robot) -> Scene {
        assert_eq!(
            self.robot.radius, 0.0,
            "the scene's bodies are grown already"
        );
        self.robot = *robot;
        self.grow_bodies();
        self
    }

    /// Grows every body by `robot.radius` (nothing to do at 0): what a scene with a robot
    /// radius holds once read.
    pub(super) fn grow_bodies(&mut self) {
        let r = self.robot.radius;
        if r == 0.0 {
            return;
        }
        for o in &mut self.obstacles {
            o.shape = o.shape.grown(r);
        }
        if let Some(map) = &mut self.map {
            let grid = dilated(&map.bodies.grid, map.bodies.unknown, r);
            map.bodies = Arc::new(MapBodies::new(grid, map.bodies.unknown));
        }
    }
}

/// `grid` with every free cell whose centre lies within `r` of a blocked cell's square blocked
/// too (unknown cells count as `unknown` says, [`UnknownAs::blocks`]).
fn dilated(grid: &OccupancyGrid, unknown: UnknownAs, r: f64) -> OccupancyGrid {
    let blocked = |c: Occupancy| unknown.blocks(c);
    let res = grid.resolution;
    let reach = (r / res).ceil() as i64;
    let mut out = grid.clone();
    let (w, h) = (grid.width as i64, grid.height as i64);
    for j in 0..h {
        for i in 0..w {
            if !blocked(grid.at(i as u32, j as u32)) {
                continue;
            }
            let low = grid.origin + DVec2::new(i as f64, j as f64) * res;
            let high = low + DVec2::splat(res);
            for y in (j - reach).max(0)..=(j + reach).min(h - 1) {
                for x in (i - reach).max(0)..=(i + reach).min(w - 1) {
                    let k = (y * w + x) as usize;
                    if blocked(out.cells[k]) {
                        continue;
                    }
                    let centre = grid.origin + (DVec2::new(x as f64, y as f64) + 0.5) * res;
                    if centre.clamp(low, high).distance(centre) < r {
                        out.cells[k] = Occupancy::Occupied;
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::signed_distance;

    #[test]
    fn a_grown_body_is_the_written_one_less_the_radius_away() {
        let square = Shape::Polygon {
            vertices: vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y],
            rounding: 0.0,
        };
        let disc = Shape::Circle {
            center: DVec2::ZERO,
            radius: 2.0,
        };
        let point = Shape::Point { center: DVec2::ONE };
        for shape in [square, disc, point] {
            let grown = shape.grown(0.3);
            for q in [
                DVec2::new(3.0, 0.5),
                DVec2::new(-2.0, -2.5),
                DVec2::new(1.5, 1.6),
            ] {
                let (a, b) = (signed_distance(&grown, q), signed_distance(&shape, q));
                assert!((a - (b - 0.3)).abs() < 1e-12, "{shape:?} at {q}: {a} {b}");
            }
            let back = grown.as_written(0.3);
            assert_eq!(
                std::mem::discriminant(&back),
                std::mem::discriminant(&shape)
            );
            let q = DVec2::new(4.0, -1.0);
            assert!((signed_distance(&back, q) - signed_distance(&shape, q)).abs() < 1e-12);
        }
    }

    #[test]
    fn a_map_grows_into_the_free_cells_within_the_radius() {
        let mut grid = OccupancyGrid {
            width: 7,
            height: 1,
            resolution: 1.0,
            origin: DVec2::ZERO,
            cells: vec![Occupancy::Free; 7],
        };
        grid.cells[3] = Occupancy::Occupied;
        let grown = dilated(&grid, UnknownAs::Obstacle, 1.2);
        let blocked: Vec<bool> = grown.cells.iter().map(|&c| c != Occupancy::Free).collect();
        // Centres 0.5 from the blocked square's side are within 1.2; 1.5 away are not.
        assert_eq!(blocked, [false, false, true, true, true, false, false]);
    }
}
