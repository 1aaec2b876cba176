//! vortex-apf: artificial potential field path planning with vortex fields.
//!
//! The model lives in [`field`] (f64, one position at a time); [`planner`] traces paths through
//! it; scenes come from TOML through [`scene`].

pub mod astar;
pub mod basins;
#[cfg(feature = "native")]
pub mod bench;
pub mod critical;
pub mod evaluator;
pub mod export;
pub mod field;
pub mod figure_file;
pub mod figures;
pub mod geometry;
pub mod gpu;
pub mod grid;
pub mod memory;
pub mod output;
pub mod overlays;
pub mod par;
pub mod planner;
pub mod random_scene;
pub mod render;
pub mod render_settings;
pub mod report;
pub mod rng;
pub mod scene;
pub mod sweep;
pub mod viewer;

pub use field::{evaluate, Sample};
pub use planner::{plan, Outcome, PlanResult};
pub use scene::{Direction, FieldMode, Scene, SceneError};
