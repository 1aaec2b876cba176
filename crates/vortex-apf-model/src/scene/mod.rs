//! Scenes: the world, the robot's start and goal, the obstacles and every gain.
//!
//! A scene is read from TOML in two steps: serde fills the `raw` structs (which reject unknown
//! keys and wrong types), then `Scene::validate` checks what serde cannot (finite numbers,
//! positive gains, convex polygons, start and goal in free space) and builds the typed model.

use glam::DVec2;

mod body_space;
mod builtin;
mod check;
mod check_crowd;
mod check_motion;
mod check_robot;
mod check_swarm;
mod crowd;
mod file;
pub mod harmonic_settings;
mod maps;
mod motion;
mod overrides;
mod raw;
mod remedies;
#[cfg(test)]
mod render_tests;
mod robot;
mod swarm_spec;
mod swarm_table;
mod syntax;
mod types;
mod variant;

use crate::geometry;
pub use crate::geometry::{Bounds, Shape};
use crate::look::Look;
pub use builtin::{builtin_text, names_builtin, source_name, BUILTIN_SCENES, DEFAULT_SCENE};
pub use check_swarm::{swarm_field_problem, SceneSwarm};
pub use crowd::{Crowd, CrowdRobot, OnArrival};
pub use maps::{is_map_file, load_grid, Folder, MapFiles, NoFiles, SceneMap};
pub use motion::{Motion, Repeat, TimedPath};
pub use robot::{DriveLimits, Robot, RobotModel};
pub use swarm_spec::{GoalRule, SwarmSpec};
pub use swarm_table::{GoalValue, SwarmTable};
pub use types::{
    listed, parse_mode_list, AttractiveLaw, Direction, Escape, FieldConfig, FieldMode, Gains,
    Obstacle, PlannerConfig, DEFAULT_RHO_MIN, DEFAULT_SPEED,
};
pub use variant::{parse_variant_list, Variant};

/// A validated scene: every number finite, every constraint of the model met.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub bounds: Bounds,
    pub start: DVec2,
    /// The goal at time 0 (or as written, for a path); see [`Scene::goal_at`].
    pub goal: DVec2,
    /// How the goal moves.
    pub goal_motion: Motion,
    /// The scene's start time in seconds: where a plan starts, and the instant a field figure
    /// shows ([`Scene::snapshot`]).
    pub time: f64,
    pub gains: Gains,
    pub field: FieldConfig,
    pub planner: PlannerConfig,
    pub obstacles: Vec<Obstacle>,
    /// How figures of this scene look unless the command line says otherwise: the `[render]`
    /// table, checked.
    pub render: Look,
    /// An occupancy grid whose blocked components are obstacles too, after `obstacles`.
    pub map: Option<SceneMap>,
    /// How the robot moves: `[robot]`, or the point robot.
    pub robot: Robot,
    /// The robots of `[[robots]]`, for a scene with several; `start` and `goal` are then the
    /// first robot's.
    pub crowd: Option<Crowd>,
    /// The swarm of `[swarm]`, for a scene of many robots generated from a few keys; `start`
    /// and `goal` are then its first robot's.
    pub swarm: Option<SceneSwarm>,
}

/// What went wrong while reading a scene. `Display` gives the one-line message users see.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{source_name}: cannot read the scene file: {message}")]
    Io {
        source_name: String,
        message: String,
    },
    #[error("{source_name}:{line}:{column}: {message}")]
    Syntax {
        source_name: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{source_name}: key `{key}`: {message}")]
    Invalid {
        source_name: String,
        key: String,
        message: String,
    },
    #[error("unknown scene `{name}`: not a file, and not a built-in scene (built-in: {known})")]
    UnknownBuiltin { name: String, known: String },
    #[error("--set {assignment}: {message}")]
    Override { assignment: String, message: String },
    /// A map given as `--scene` by itself that cannot be read.
    #[error(transparent)]
    Map(#[from] crate::map::MapError),
}

/// Default switch distance of the hybrid attractive law, as a multiple of ρ0.
const D_STAR_PER_RHO0: f64 = 2.0;
/// Ge & Cui's exponent of the goal-distance factor when `gains.ge_cui_n` is not given: their
/// paper's examples use n = 2.
pub const DEFAULT_GE_CUI_N: f64 = 2.0;
pub use remedies::DEFAULT_NAV_K;

impl Scene {
    /// The index of the first obstacle whose body holds `p` (a point obstacle's body being the
    /// disc of radius ρ_min).
    /// Map obstacles count after the geometric ones: obstacle `obstacles.len() + c` is the
    /// map's component c, whose body is its blocked cells' squares.
    pub fn obstacle_containing(&self, p: DVec2) -> Option<usize> {
        self.obstacles
            .iter()
            .position(|o| geometry::signed_distance(&o.shape, p) < self.body_margin(o))
            .or_else(|| {
                let map = self.map.as_ref()?;
                Some(self.obstacles.len() + map.bodies.component_at(p)?)
            })
    }

    /// Geometric obstacles and map components together: the bodies the field sums over.
    pub fn body_count(&self) -> usize {
        self.obstacles.len() + self.map.as_ref().map_or(0, |m| m.bodies.components.len())
    }

    /// Distance from an obstacle's boundary below which a position counts as inside its body.
    pub fn body_margin(&self, o: &Obstacle) -> f64 {
        match o.shape {
            Shape::Point { .. } => self.gains.rho_min,
            _ => 0.0,
        }
    }

    /// The same scene moved rigidly: rotated by `angle` (radians, about the origin), then shifted.
    /// Bounds become the axis-aligned box around the moved corners.
    pub fn transformed(&self, angle: f64, shift: DVec2) -> Scene {
        let rot = DVec2::from_angle(angle);
        let map = |p: DVec2| rot.rotate(p) + shift;
        let corners = [
            self.bounds.min,
            self.bounds.max,
            DVec2::new(self.bounds.min.x, self.bounds.max.y),
            DVec2::new(self.bounds.max.x, self.bounds.min.y),
        ]
        .map(map);
        let min = corners
            .iter()
            .copied()
            .fold(DVec2::splat(f64::INFINITY), DVec2::min);
        let max = corners
            .iter()
            .copied()
            .fold(DVec2::splat(f64::NEG_INFINITY), DVec2::max);
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| Obstacle {
                shape: match &o.shape {
                    Shape::Point { center } => Shape::Point {
                        center: map(*center),
                    },
                    Shape::Circle { center, radius } => Shape::Circle {
                        center: map(*center),
                        radius: *radius,
                    },
                    Shape::Polygon { vertices, rounding } => Shape::Polygon {
                        vertices: vertices.iter().copied().map(map).collect(),
                        rounding: *rounding,
                    },
                },
                ..o.clone()
            })
            .collect();
        Scene {
            bounds: Bounds { min, max },
            start: map(self.start),
            goal: map(self.goal),
            obstacles,
            ..self.clone()
        }
    }
}
