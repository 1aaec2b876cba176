//! vortex-apf: artificial potential field path planning with vortex fields.
//!
//! This package is the command-line program (`src/main.rs`, `src/cmd/`) and the desktop window
//! ([`window`]); what they do lives in the library crates under `crates/`, which a script or a
//! test can use alone. For one dependency, they are re-exported here under their module names:
//!
//! - `vortex_apf_model` — the f64 model: [`scene`], [`field`], [`planner`], [`critical`],
//!   [`basins`], maps, …
//! - `vortex_apf_gpu` — [`gpu`], [`evaluator`];
//! - `vortex_apf_render` — [`render`], [`output`];
//! - `vortex_apf_viewer` — [`viewer`], [`overlays`];
//! - `vortex_apf_study` — [`sweep`], [`moving`], [`crowd`], [`benchmark`], [`traps`], [`shard`],
//!   [`shard_file`], [`stats`], [`study_robot`];
//! - `vortex_apf_figures` — [`figures`] (the figure set), [`report`], [`figure_file`],
//!   [`animate`], [`export`];
//! - `vortex_apf_bench` — [`bench`] (native builds only).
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

#[cfg(feature = "native")]
pub mod window;

#[cfg(feature = "native")]
pub use vortex_apf_bench as bench;
pub use vortex_apf_figures as figures;
pub use vortex_apf_figures::{animate, export, figure_file, report};
pub use vortex_apf_gpu as gpu;
pub use vortex_apf_gpu::evaluator;
pub use vortex_apf_model::{
    astar, basins, bins, critical, field, geometry, grid, harmonic, map, memory, obstacle_index,
    par, planner, random_scene, remedies, rng, scene, swarm,
};
pub use vortex_apf_model::{evaluate, plan, Direction, FieldMode, Outcome, PlanResult, Sample};
pub use vortex_apf_model::{Scene, SceneError};
pub use vortex_apf_render as render;
pub use vortex_apf_render::output;
pub use vortex_apf_study::{
    benchmark, crowd, moving, shard, shard_file, stats, study_robot, sweep, traps,
};
pub use vortex_apf_viewer as viewer;
pub use vortex_apf_viewer::overlays;
