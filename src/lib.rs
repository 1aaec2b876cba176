//! vortex-apf: artificial potential field path planning with vortex fields.
//!
//! The model lives in [`field`] (f64, one position at a time); [`planner`] traces paths through
//! it; scenes come from TOML through [`scene`].
//!
//! # Example
//!
//! The built-in default scene is the paper's: start, the middle obstacle and goal on one line.
//! Plain repulsion stalls the robot in front of that obstacle, where attraction and repulsion
//! cancel; the vortex field turns the repulsion sideways and the robot goes round to the goal.
//!
//! ```
//! use vortex_apf::{plan, FieldMode, Outcome, Scene};
//!
//! let mut scene = Scene::default_scene();
//!
//! scene.field.mode = FieldMode::Conventional;
//! let conventional = plan(&scene);
//! assert_eq!(conventional.outcome, Outcome::Trapped);
//! let trap = conventional.trap.expect("a trapped run says where it stopped");
//! let middle = scene.obstacles[1].centroid();
//! assert!(trap.position.distance(middle) < scene.obstacles[1].rho0);
//!
//! scene.field.mode = FieldMode::Vortex;
//! let vortex = plan(&scene);
//! assert_eq!(vortex.outcome, Outcome::Reached);
//! assert!(vortex.distance_to_goal <= scene.planner.goal_tolerance);
//! assert!(vortex.iterations < scene.planner.max_iterations);
//! ```

pub mod animate;
pub mod astar;
pub mod basins;
#[cfg(feature = "native")]
pub mod bench;
pub mod benchmark;
pub mod bins;
pub mod critical;
pub mod evaluator;
pub mod export;
pub mod field;
pub mod figure_file;
pub mod figures;
pub mod geometry;
pub mod gpu;
pub mod grid;
pub mod map;
pub mod memory;
pub mod obstacle_index;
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
pub mod shard;
pub mod shard_file;
pub mod sweep;
pub mod viewer;

pub use field::{evaluate, Sample};
pub use planner::{plan, Outcome, PlanResult};
pub use scene::{Direction, FieldMode, Scene, SceneError};
