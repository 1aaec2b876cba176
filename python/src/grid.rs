//! Grids over a scene's bounds, checked as the CLI checks `--size`.

use pyo3::prelude::*;
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::scene::Scene;

use crate::errors::bad_input;

/// A grid of `width`×`height` cells over the scene's bounds, refused with the CLI's message
/// when a side is out of range or the grid would not fit in memory.
pub fn grid_spec(scene: &Scene, width: u32, height: u32) -> PyResult<GridSpec> {
    let spec = GridSpec::new(scene.bounds, width, height).map_err(bad_input)?;
    spec.check_memory().map_err(bad_input)?;
    Ok(spec)
}
