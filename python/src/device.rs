//! The one GPU device of the process, opened on first use and shared by every call after it
//! (opening one costs tens of milliseconds to seconds), and the evaluator `backend=` asks for.

use std::sync::{Mutex, OnceLock};

use pyo3::prelude::*;
use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::GpuContext;

use crate::errors::{bad_input, collect_warning, detached, runtime};

/// The device, or why none could be opened (kept, so a machine without one is asked once).
static DEVICE: OnceLock<Result<GpuContext, String>> = OnceLock::new();

/// The shared device; call it with the GIL released, as the first call opens it.
pub fn device() -> Result<&'static GpuContext, String> {
    DEVICE
        .get_or_init(|| GpuContext::headless().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(Clone::clone)
}

/// The shared device for drawing, or a `RuntimeError` saying why there is none.
pub fn drawing_device() -> PyResult<&'static GpuContext> {
    device().map_err(|e| runtime(format!("figures are drawn on a GPU adapter: {e}")))
}

pub fn parse_backend(name: &str) -> PyResult<Backend> {
    name.parse::<Backend>().map_err(bad_input)
}

/// The evaluator for `backend` by the CLI's rule: `cpu` the f64 reference; `gpu` the kernels on
/// the shared device or a `RuntimeError`; `auto` the kernels on a hardware adapter, the CPU
/// beside a software one or without a device (warned about). Call it with the GIL released.
fn open_evaluator(backend: Backend) -> PyResult<Evaluator> {
    let cpu = || Evaluator::open_with(Backend::Cpu, collect_warning).map_err(runtime);
    match (backend, device()) {
        (Backend::Cpu, _) => cpu(),
        (_, Ok(ctx)) => Ok(Evaluator::on(ctx, backend).with_warnings(collect_warning)),
        (Backend::Auto, Err(e)) => {
            collect_warning(&format!("{e}; fields and basin maps on the CPU"));
            cpu()
        }
        (Backend::Gpu, Err(e)) => Err(runtime(e)),
    }
}

/// The evaluators of `gpu` and `auto`, made once: their kernels' pipelines are built with them,
/// and `auto`'s fallback after a GPU failure holds for the rest of the process, as it does for
/// the rest of a CLI command. One call uses them at a time (the device has one queue anyway).
static SHARED: Mutex<Vec<(Backend, Evaluator)>> = Mutex::new(Vec::new());

/// Runs `work` with the evaluator for `backend` (see [`open_evaluator`]). Call it with the GIL
/// released.
pub fn with_evaluator<T>(
    backend: Backend,
    work: impl FnOnce(&Evaluator) -> PyResult<T>,
) -> PyResult<T> {
    if backend == Backend::Cpu {
        return work(&open_evaluator(backend)?);
    }
    // A panic in an earlier call leaves the evaluators as they were: nothing is half-updated.
    let mut shared = SHARED
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let index = match shared.iter().position(|(b, _)| *b == backend) {
        Some(i) => i,
        None => {
            shared.push((backend, open_evaluator(backend)?));
            shared.len() - 1
        }
    };
    work(&shared[index].1)
}

/// Who computes with `evaluator`, in words: `the CPU` or the adapter's name and backend.
pub fn evaluated_on(evaluator: &Evaluator) -> String {
    match evaluator.gpu() {
        Some(gpu) => format!("{} ({})", gpu.ctx.info.name, gpu.ctx.info.backend),
        None => "the CPU".to_string(),
    }
}

/// The adapter the shared device is on, as `vortex-apf info` names it (`name (backend)`), or
/// `None` when no device can be opened. Opens the device if it is not open yet.
#[pyfunction]
pub fn adapter(py: Python<'_>) -> PyResult<Option<String>> {
    detached(py, || {
        Ok(device()
            .ok()
            .map(|ctx| format!("{} ({})", ctx.info.name, ctx.info.backend)))
    })
}
