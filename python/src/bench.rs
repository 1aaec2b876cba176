//! The library's own field call timed in Rust, for the benchmark that compares `Scene.field`
//! with it (`python/benchmarks/field_speed.py`).

use pyo3::prelude::*;

use crate::device::{parse_backend, with_evaluator};
use crate::errors::{detached, gpu_error};
use crate::grid::grid_spec;

/// The library's own call, timed: `repetitions` runs of the evaluator's `field` on a
/// `width`×`height` grid, with nothing handed to Python, in seconds each. No warm-up: the
/// benchmark warms up once and then alternates this with `Scene.field`, so both see the same
/// load.
/// What `benchmarks/field_speed.py` compares `Scene.field` with.
#[pyfunction]
pub fn time_library_field(
    py: Python<'_>,
    scene: &crate::scene::Scene,
    width: u32,
    height: u32,
    backend: &str,
    repetitions: usize,
) -> PyResult<Vec<f64>> {
    let backend = parse_backend(backend)?;
    let spec = grid_spec(&scene.scene, width, height)?;
    detached(py, || {
        with_evaluator(backend, |evaluator| {
            let run = || evaluator.field(&scene.scene, spec).map_err(gpu_error);
            (0..repetitions)
                .map(|_| {
                    let started = std::time::Instant::now();
                    run()?;
                    Ok(started.elapsed().as_secs_f64())
                })
                .collect()
        })
    })
}
