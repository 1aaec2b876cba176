//! The GPU side of vortex-apf: one device ([`context`]), the model every kernel shares
//! ([`model`]: the f32 twin of `vortex_apf_model::field`, prepended to every kernel), the field
//! compute pipeline ([`field`]), the basin map ([`basins`]), the obstacle bins they read
//! (`bins`, inside the crate) and the one switch between these kernels and the f64 CPU reference
//! ([`evaluator`]); beside them, a swarm of robots stepped together ([`swarm`]). The WGSL sources
//! live in the repository's top-level `shaders/`; the crate's `mirror` module and the naga tests
//! ([`shader_check`]) tie every number both sides must agree on.
//!
//! It depends on the model crate and on wgpu; it knows nothing of drawing or of the app.
//! Main types: [`GpuContext`], [`FieldPipeline`], [`BasinPipeline`], [`GpuSwarm`],
//! [`Evaluator`](evaluator::Evaluator), [`GpuError`].

pub mod basins;
pub(crate) mod bins;
pub mod context;
pub mod evaluator;
pub mod field;
pub mod harmonic;
pub(crate) mod kernel;
#[cfg(target_arch = "wasm32")]
pub(crate) mod mapping;
pub(crate) mod mirror;
pub mod model;
// The naga checks run in native tests only; wgpu has no naga in a WebGPU-only browser build.
#[cfg(not(target_arch = "wasm32"))]
pub mod shader_check;
pub(crate) mod shaders;
pub mod solved_grid;
pub mod swarm;

pub use basins::{basins_gpu, BasinPipeline, GpuBasins, LatchStore};
pub use context::{AdapterSummary, GpuContext, Needs};
pub use field::{FieldPipeline, Kernel};
pub use swarm::{GpuSwarm, SwarmPipeline};

/// Where to get a software adapter on a machine without a GPU.
const MESA_HINT: &str =
    "install Mesa's software drivers (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers` \
     for Vulkan, `libegl-mesa0 libgl1-mesa-dri` for GL), or use `--backend cpu`";

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter found ({message}); {MESA_HINT}")]
    NoAdapter { message: String },
    #[error("WGPU_ADAPTER_NAME={wanted:?} matches none of the adapters found ({}); unset it or pick one of those", found.join(", "))]
    NoMatchingAdapter { wanted: String, found: Vec<String> },
    #[error("the adapter `{adapter}` cannot run compute shaders; {MESA_HINT}")]
    NoComputeShaders { adapter: String },
    #[error("cannot open a device on `{adapter}`: {message}")]
    Device { adapter: String, message: String },
    #[error("{0}; use `--backend cpu` for this scene")]
    OutOfF32Range(String),
    #[error("the grid does not fit the adapter: {0}")]
    TooLarge(String),
    #[error("{0}; use `--backend cpu` for this scene")]
    Unsupported(String),
    #[error("reading the field back from the GPU failed: {0}")]
    Readback(String),
}
