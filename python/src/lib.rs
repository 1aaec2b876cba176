//! `vortex_apf._core`: the compiled half of the Python package `vortex_apf`.
//!
//! A shell over the layer crates, as the CLI is: it parses what Python hands it (names, sizes,
//! TOML), calls the library, and hands back NumPy arrays, JSON text and PNG bytes. The Pythonic
//! API (the `Scene`, `Field`, `Plan`, `Basins` and `Figure` classes) is the pure-Python package
//! around it, in `python/vortex_apf/`; `_core.pyi` there describes this module.
//!
//! Every call that does real work releases the GIL ([`errors::detached`]), turns the library's
//! errors into `ValueError` (bad input) or `RuntimeError` (the GPU, a failed write), and catches
//! panics, so none reaches Python as `PanicException`. The GPU device is opened once per process
//! ([`device`]).

use pyo3::prelude::*;

mod basins;
mod bench;
mod device;
mod errors;
mod field;
mod figure;
mod grid;
mod names;
mod scene;
mod study;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<basins::BasinSet>()?;
    m.add_function(wrap_pyfunction!(scene::toml_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(names::mode_names, m)?)?;
    m.add_function(wrap_pyfunction!(names::direction_names, m)?)?;
    m.add_function(wrap_pyfunction!(names::outcome_names, m)?)?;
    m.add_function(wrap_pyfunction!(names::builtin_scene_names, m)?)?;
    m.add_function(wrap_pyfunction!(device::adapter, m)?)?;
    m.add_function(wrap_pyfunction!(figure::decode_png, m)?)?;
    m.add_function(wrap_pyfunction!(study::movingai, m)?)?;
    m.add_function(wrap_pyfunction!(bench::time_library_field, m)?)?;
    m.add_function(wrap_pyfunction!(errors::panic_inside, m)?)?;
    Ok(())
}
