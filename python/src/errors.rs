//! The library's errors as Python exceptions, and the one way heavy work is run: without the
//! GIL, with a panic turned into `RuntimeError` instead of reaching Python.
//!
//! The rule is the CLI's exit statuses: what the CLI calls bad input (exit 2) is `ValueError`
//! with the CLI's own one-line message; what it calls a runtime failure (exit 1: the GPU, a
//! write) is `RuntimeError` (or `OSError` for the file system).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyType;
use vortex_apf_gpu::GpuError;
use vortex_apf_model::map::MapError;
use vortex_apf_model::SceneError;
use vortex_apf_render::RenderError;

pub fn bad_input(message: impl ToString) -> PyErr {
    PyValueError::new_err(message.to_string())
}

pub fn runtime(message: impl ToString) -> PyErr {
    PyRuntimeError::new_err(message.to_string())
}

pub fn scene_error(e: SceneError) -> PyErr {
    match e {
        SceneError::Io { .. } => PyOSError::new_err(e.to_string()),
        other => bad_input(other),
    }
}

pub fn map_error(e: MapError) -> PyErr {
    bad_input(e)
}

pub fn gpu_error(e: GpuError) -> PyErr {
    runtime(e)
}

pub fn render_error(e: RenderError) -> PyErr {
    match e {
        RenderError::BadInput(_) => bad_input(e),
        RenderError::Io { .. } => PyOSError::new_err(e.to_string()),
        other => runtime(other),
    }
}

/// Runs `work` with the GIL released, so other Python threads go on meanwhile. A panic inside
/// is a bug of ours: it becomes a `RuntimeError` naming it. Warnings the work collected (see
/// [`collect_warning`]) are then issued as Python `RuntimeWarning`s.
pub fn detached<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    F: FnOnce() -> PyResult<T> + Send,
    T: Send,
{
    let result = py
        .detach(|| catch_unwind(AssertUnwindSafe(work)))
        .unwrap_or_else(|panic| {
            let text = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(runtime(format!("internal error in vortex_apf: {text}")))
        });
    emit_warnings(py)?;
    result
}

/// Warnings said while the GIL is released, waiting to be issued in Python.
static WARNINGS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// The evaluator's warning sink ([`vortex_apf_gpu::evaluator::Warn`]): keeps the line for
/// [`detached`] to issue once the GIL is back.
pub fn collect_warning(message: &str) {
    if let Ok(mut w) = WARNINGS.lock() {
        w.push(message.to_string());
    }
}

fn emit_warnings(py: Python<'_>) -> PyResult<()> {
    let pending = WARNINGS.lock().map(|mut w| std::mem::take(&mut *w));
    let warnings = py.import("warnings")?;
    let category: Bound<'_, PyType> = py.get_type::<PyRuntimeWarning>();
    for message in pending.unwrap_or_default() {
        warnings.call_method1("warn", (message, &category, 3))?;
    }
    Ok(())
}

/// Panics inside [`detached`] on purpose, so the tests can check that a panic in the library
/// reaches Python as `RuntimeError`, never as `pyo3_runtime.PanicException`.
#[pyfunction]
pub fn panic_inside(py: Python<'_>, message: String) -> PyResult<()> {
    detached(py, move || -> PyResult<()> { panic!("{message}") })
}
