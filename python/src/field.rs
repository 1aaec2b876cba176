//! Field grids as NumPy arrays. The evaluator's own `Vec<f32>` planes become the arrays' buffers
//! (`into_pyarray` moves them), so a 2048² grid costs the library's call and nothing more.

use glam::DVec2;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use vortex_apf_gpu::Kernel;
use vortex_apf_model::field;
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::par;
use vortex_apf_model::scene::Scene;

use crate::device::{evaluated_on, parse_backend, with_evaluator};
use crate::errors::{detached, gpu_error, runtime};
use crate::grid::grid_spec;

/// U_t, F_x, F_y as `(H, W)` arrays (row = y index, row 0 at ymin), the cell centres' x (W) and
/// y (H), and who computed them.
pub type FieldArrays<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    String,
);

/// One `(H, W)` array over `data`, which it takes as its buffer.
fn plane(py: Python<'_>, spec: GridSpec, data: Vec<f32>) -> PyResult<Bound<'_, PyArray2<f32>>> {
    let shape = (spec.height as usize, spec.width as usize);
    Ok(Array2::from_shape_vec(shape, data)
        .map_err(runtime)?
        .into_pyarray(py))
}

pub fn compute<'py>(
    py: Python<'py>,
    scene: Scene,
    width: u32,
    height: u32,
    backend: &str,
) -> PyResult<FieldArrays<'py>> {
    let backend = parse_backend(backend)?;
    let spec = grid_spec(&scene, width, height)?;
    let (grid, on) = detached(py, || {
        with_evaluator(backend, |evaluator| {
            let grid = evaluator
                .field_by(&scene, spec, Kernel::Binned)
                .map_err(gpu_error)?;
            Ok((grid, evaluated_on(evaluator)))
        })
    })?;
    let xs: Vec<f64> = (0..spec.width).map(|i| spec.x(i)).collect();
    let ys: Vec<f64> = (0..spec.height).map(|j| spec.y(j)).collect();
    Ok((
        plane(py, spec, grid.potential)?,
        plane(py, spec, grid.force_x)?,
        plane(py, spec, grid.force_y)?,
        xs.into_pyarray(py),
        ys.into_pyarray(py),
        on,
    ))
}

/// U_a (eqs. 1–2, the scene's attractive law) at every (x, y) of the grid `xs` × `ys`, as an
/// `(H, W)` array. The field grid holds only U_t; U_a is closed-form, and U_r = U_t − U_a.
pub fn attractive_potential<'py>(
    py: Python<'py>,
    scene: &Scene,
    xs: Vec<f64>,
    ys: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let shape = (ys.len(), xs.len());
    // The goal where it is at the scene's time.
    let goal = scene.goal_at(scene.time);
    let values = detached(py, || {
        let rows = par::map_slice(&ys, |&y| {
            xs.iter()
                .map(|&x| field::attractive(&scene.gains, goal, DVec2::new(x, y)).0 as f32)
                .collect::<Vec<f32>>()
        });
        Ok(rows.concat())
    })?;
    Ok(Array2::from_shape_vec(shape, values)
        .map_err(runtime)?
        .into_pyarray(py))
}
