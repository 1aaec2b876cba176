//! The model of vortex-apf: everything that is exact and needs no GPU.
//!
//! Scenes ([`scene`]: TOML, built-ins, `[map]` tables, the `[render]` table as a [`look::Look`]) hold geometric bodies or the components of
//! an occupancy grid ([`map`]: ROS map_server and Moving AI readers). [`field`] evaluates the
//! total potential U_t and force F_t in f64 at one position; [`planner`] traces a path through it.
//! Around them: the obstacle index and bins that skip far obstacles ([`obstacle_index`],
//! [`bins`]), grids of the field ([`grid`]), stationary points ([`critical`]), CPU basin maps
//! ([`basins`]), both A*s ([`astar`], [`map::astar`]) and random scenes ([`random_scene`]).
//!
//! It may depend on plain-data crates only (glam, serde, toml, image's map codecs, pathfinding):
//! no wgpu, winit, clap or indicatif, so it builds for `wasm32-unknown-unknown`. Threads (rayon)
//! come with the default `native` feature; without it [`par`] runs the same work in order.
//! Main types: [`Scene`], [`look::Look`], [`Sample`], [`PlanResult`], [`grid::FieldGrid`],
//! [`basins::BasinMap`], [`critical::CriticalPoint`].
//!
//! # Example
//!
//! The built-in default scene is the paper's: start, the middle obstacle and goal on one line.
//! Plain repulsion stalls the robot in front of that obstacle, where attraction and repulsion
//! cancel; the vortex field turns the repulsion sideways and the robot goes round to the goal.
//!
//! ```
//! use vortex_apf_model::{plan, FieldMode, Outcome, Scene};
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

pub mod astar;
pub mod basins;
pub mod bins;
pub mod critical;
pub mod field;
pub mod geometry;
pub mod grid;
pub mod harmonic;
pub mod look;
pub mod map;
pub mod memory;
pub mod obstacle_index;
pub mod par;
pub mod planner;
pub mod random_scene;
pub mod remedies;
#[cfg(test)]
mod remedies_tests;
pub mod rng;
pub mod roots;
pub mod scene;
pub mod swarm;

pub use field::{evaluate, Sample};
pub use planner::{plan, Outcome, PlanResult};
pub use scene::{Direction, FieldMode, Scene, SceneError};
