//! Occupancy-grid maps as obstacles: ROS map_server maps ([`ros`]), Moving AI benchmark maps
//! ([`movingai`]), and the bodies the field sees in them ([`bodies`]).
//!
//! A map is W×H square cells of side `resolution` whose lower-left corner sits at `origin`
//! (map_server's convention, y up): cell (i, j), j counted from the bottom, covers
//! [ox + i·r, ox + (i+1)·r] × [oy + j·r, oy + (j+1)·r]. Image row k (from the top) is row
//! j = H − 1 − k. Like the rest of the model, nothing here touches the file system: readers take
//! text and bytes, and the scene loader fetches them.

pub mod astar;
pub mod bodies;
pub mod movingai;
pub mod ros;

use glam::DVec2;

pub use bodies::MapBodies;

use crate::geometry::Bounds;

/// What one cell of a map holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Occupancy {
    Free,
    Occupied,
    Unknown,
}

/// How a scene treats the map's unknown cells (`[map] unknown`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnknownAs {
    /// Blocked, like occupied cells: a robot does not drive where nobody has looked.
    #[default]
    Obstacle,
    Free,
}

impl UnknownAs {
    pub fn name(self) -> &'static str {
        match self {
            UnknownAs::Obstacle => "obstacle",
            UnknownAs::Free => "free",
        }
    }

    pub fn parse(name: &str) -> Option<UnknownAs> {
        [UnknownAs::Obstacle, UnknownAs::Free]
            .into_iter()
            .find(|u| u.name() == name)
    }

    /// Whether a cell of this occupancy blocks the robot: an occupied one, and an unknown one
    /// unless unknown cells count as free.
    pub fn blocks(self, cell: Occupancy) -> bool {
        cell == Occupancy::Occupied || (cell == Occupancy::Unknown && self == UnknownAs::Obstacle)
    }
}

/// A map's cells, rows from the bottom (row 0 at the lowest y), as every grid in the crate.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    pub width: u32,
    pub height: u32,
    /// Side of one cell in world units (metres for ROS maps, 1 for Moving AI maps).
    pub resolution: f64,
    /// World position of the lower-left corner of cell (0, 0).
    pub origin: DVec2,
    pub cells: Vec<Occupancy>,
}

impl OccupancyGrid {
    pub fn at(&self, i: u32, j: u32) -> Occupancy {
        self.cells[j as usize * self.width as usize + i as usize]
    }

    /// The world rectangle the map covers.
    pub fn extent(&self) -> Bounds {
        Bounds {
            min: self.origin,
            max: self.origin + self.resolution * DVec2::new(self.width as f64, self.height as f64),
        }
    }

    /// The cell holding `q`, or `None` outside the map.
    pub fn cell_of(&self, q: DVec2) -> Option<(u32, u32)> {
        let c = ((q - self.origin) / self.resolution).floor();
        let inside =
            c.x >= 0.0 && c.y >= 0.0 && c.x < self.width as f64 && c.y < self.height as f64;
        inside.then_some((c.x as u32, c.y as u32))
    }

    /// The centre of cell (i, j).
    pub fn centre(&self, i: u32, j: u32) -> DVec2 {
        self.origin + self.resolution * DVec2::new(i as f64 + 0.5, j as f64 + 0.5)
    }
}

/// A map file that cannot be read as a map: one line naming the file and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct MapError {
    pub file: String,
    pub message: String,
}

impl MapError {
    pub fn new(file: &str, message: impl Into<String>) -> MapError {
        MapError {
            file: file.to_string(),
            message: message.into(),
        }
    }
}
