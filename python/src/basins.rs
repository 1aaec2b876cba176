//! `_core.BasinSet`: basin maps of one scene and grid, one per mode, as `basins` makes them,
//! kept in Rust so their picture can be drawn without tracing the robots again.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use vortex_apf_figures::basins::{basin_maps, basins_image};
use vortex_apf_model::basins::{outcome_index, BasinMap};
use vortex_apf_model::scene::{parse_mode_list, Scene};
use vortex_apf_model::Outcome;
use vortex_apf_render::check_size;

use crate::device::{drawing_device, parse_backend, with_evaluator};
use crate::errors::{bad_input, detached, render_error, runtime};
use crate::figure::encode_png;
use crate::grid::grid_spec;

/// The code a blocked start (on a map's blocked cell) gets: one past the outcomes' codes.
const BLOCKED_CODE: u8 = Outcome::ALL.len() as u8;

#[pyclass(frozen, module = "vortex_apf._core")]
pub struct BasinSet {
    maps: Vec<(Scene, BasinMap)>,
}

pub fn compute(
    py: Python<'_>,
    scene: &Scene,
    (width, height): (u32, u32),
    modes: &str,
    backend: &str,
) -> PyResult<BasinSet> {
    let backend = parse_backend(backend)?;
    let modes = parse_mode_list(modes).map_err(bad_input)?;
    let spec = grid_spec(scene, width, height)?;
    let maps = detached(py, || {
        with_evaluator(backend, |e| {
            basin_maps(e, scene, spec, &modes).map_err(render_error)
        })
    })?;
    Ok(BasinSet { maps })
}

impl BasinSet {
    fn map(&self, i: usize) -> PyResult<&BasinMap> {
        self.maps
            .get(i)
            .map(|(_, m)| m)
            .ok_or_else(|| bad_input(format!("no basin map {i} (there are {})", self.maps.len())))
    }
}

fn plane<'py, T: numpy::Element>(
    py: Python<'py>,
    map: &BasinMap,
    data: Vec<T>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let shape = (map.spec.height as usize, map.spec.width as usize);
    Ok(Array2::from_shape_vec(shape, data)
        .map_err(runtime)?
        .into_pyarray(py))
}

#[pymethods]
impl BasinSet {
    /// The modes mapped, in order.
    fn modes(&self) -> Vec<&'static str> {
        self.maps.iter().map(|(s, _)| s.field.mode.name()).collect()
    }

    /// Map `i`'s outcome codes, `(H, W)`: the index in `outcome_names()`, or one past the last
    /// for a blocked start.
    fn codes<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let map = self.map(i)?;
        let codes = map
            .outcomes
            .iter()
            .zip(&map.blocked)
            .map(|(&o, &blocked)| {
                if blocked {
                    BLOCKED_CODE
                } else {
                    outcome_index(o) as u8
                }
            })
            .collect();
        plane(py, map, codes)
    }

    /// Map `i`'s steps per start, `(H, W)`.
    fn iterations<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<u32>>> {
        let map = self.map(i)?;
        plane(py, map, map.iterations.clone())
    }

    /// Map `i`'s share of each outcome among the free starts, in `outcome_names()` order.
    fn shares(&self, i: usize) -> PyResult<Vec<f64>> {
        Ok(self.map(i)?.shares().to_vec())
    }

    /// The share of all starts that lie on blocked cells (0 without a map).
    fn blocked_share(&self) -> f64 {
        self.maps.first().map_or(0.0, |(_, m)| m.blocked_share())
    }

    /// The maps side by side as `basins --out` draws them, `panel` pixels square each, as PNG.
    fn to_png<'py>(&self, py: Python<'py>, panel: u32) -> PyResult<Bound<'py, PyBytes>> {
        let count = self.maps.len() as u32;
        let bytes = detached(py, || {
            check_size(panel * count, panel).map_err(render_error)?;
            let image = basins_image(drawing_device()?, &self.maps, panel).map_err(render_error)?;
            encode_png(&image)
        })?;
        Ok(PyBytes::new(py, &bytes))
    }
}
