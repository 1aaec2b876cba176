//! A solved (harmonic) field as the basin kernel descends it: the model's padded planes of
//! [`HarmonicField`] in f32, and where its grid lies relative to the kernel's local origin.
//!
//! The kernel interpolates exactly the values the f64 planner does
//! ([`HarmonicField::padded_descent`]), so a GPU basin map and a CPU one descend the same solve:
//! whichever evaluator solved it, the model's cache holds it.

use glam::DVec2;
use vortex_apf_model::harmonic::{self, HarmonicField};
use vortex_apf_model::planner;
use vortex_apf_model::scene::Scene;

/// A solved grid, ready for binding 7 of `shaders/basins.wgsl`.
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedGrid {
    /// Per padded cell: the value descended, and 1 where the solve reached the cell, else 0.
    pub cells: Vec<[f32; 2]>,
    /// The lower-left corner of the grid's cell (0, 0), relative to the local origin.
    pub origin: [f32; 2],
    /// The side of a cell.
    pub cell: f32,
    /// Cells across and up, without the blocked ring.
    pub width: u32,
    pub height: u32,
    /// Parts each of the planner's steps is taken in ([`planner::sub_steps`]).
    pub sub_steps: u32,
}

impl SolvedGrid {
    /// `scene`'s solved field relative to `origin`, from the model's cache (the Evaluator solves
    /// it on its backend first; anyone else gets the f64 reference's solve); `None` for a
    /// closed-form mode.
    pub fn of(scene: &Scene, origin: DVec2) -> Option<SolvedGrid> {
        scene.field.mode.is_solved().then(|| {
            let field = harmonic::field_for(scene);
            SolvedGrid::from_field(&field, origin, scene.planner.step)
        })
    }

    /// `field`'s planes in f32 (every value is finite there: blocked and unreached cells hold
    /// the wall rule's values, far above f32's lowest), for a planner of steps `step`.
    fn from_field(field: &HarmonicField, origin: DVec2, step: f64) -> SolvedGrid {
        let cells = field
            .padded_descent()
            .iter()
            .zip(field.padded_reached())
            .map(|(&v, &reached)| [v as f32, if reached { 1.0 } else { 0.0 }])
            .collect();
        let grid = &field.grid;
        SolvedGrid {
            cells,
            origin: (grid.origin - origin).as_vec2().to_array(),
            cell: grid.cell as f32,
            width: grid.width,
            height: grid.height,
            sub_steps: planner::sub_steps(step, Some(field)) as u32,
        }
    }

    /// Bytes of the binding.
    pub fn bytes(&self) -> u64 {
        std::mem::size_of_val(self.cells.as_slice()) as u64
    }
}
