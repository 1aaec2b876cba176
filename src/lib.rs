//! vortex-apf: artificial potential field path planning with vortex fields.
//!
//! This is the app: what a user asks for by name — the paper's figure set and report
//! ([`figures`], [`report`]), sweeps and the Moving AI study ([`sweep`], [`benchmark`]), exports,
//! animations, shards and the desktop window ([`window`]). The layers below it are crates of their
//! own, re-exported here under their old module names so that a script or test needs one
//! dependency:
//!
//! - `vortex_apf_model` (the f64 model: [`scene`], [`field`], [`planner`], [`critical`], [`basins`], …),
//! - `vortex_apf_gpu` ([`gpu`], [`evaluator`]),
//! - `vortex_apf_render` ([`render`], [`output`]),
//! - `vortex_apf_viewer` ([`viewer`], [`overlays`]).
//!
//! # Example
//!
//! ```
//! use vortex_apf::{plan, FieldMode, Outcome, Scene};
//!
//! let mut scene = Scene::default_scene();
//! scene.field.mode = FieldMode::Conventional;
//! assert_eq!(plan(&scene).outcome, Outcome::Trapped);
//! scene.field.mode = FieldMode::Vortex;
//! assert_eq!(plan(&scene).outcome, Outcome::Reached);
//! ```

pub mod animate;
#[cfg(feature = "native")]
pub mod bench;
pub mod bench_harmonic;
pub mod benchmark;
pub mod export;
pub mod figure_file;
pub mod figures;
pub mod report;
pub mod shard;
pub mod shard_file;
pub mod stats;
pub mod sweep;
pub mod traps;
#[cfg(feature = "native")]
pub mod window;

pub use vortex_apf_gpu as gpu;
pub use vortex_apf_gpu::evaluator;
pub use vortex_apf_model::{
    astar, basins, bins, critical, field, geometry, grid, harmonic, map, memory, obstacle_index,
    par, planner, random_scene, remedies, rng, scene,
};
pub use vortex_apf_model::{evaluate, plan, Direction, FieldMode, Outcome, PlanResult, Sample};
pub use vortex_apf_model::{Scene, SceneError};
pub use vortex_apf_render as render;
pub use vortex_apf_render::output;
pub use vortex_apf_viewer as viewer;
pub use vortex_apf_viewer::overlays;
