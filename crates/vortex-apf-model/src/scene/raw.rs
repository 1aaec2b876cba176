//! The file format exactly as written: what serde reads and writes.

use serde::{Deserialize, Serialize};

use super::{AttractiveLaw, Direction, Escape, FieldMode, OnArrival, Repeat, RobotModel};
use crate::look::LookText;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    #[serde(default = "default_name")]
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_velocity: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_path: Option<Vec<[f64; 3]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_repeat: Option<Repeat>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    pub gains: Gains,
    #[serde(default)]
    pub field: Field,
    #[serde(default)]
    pub planner: Planner,
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub render: LookText,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<Map>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<Robot>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub robots: Vec<CrowdRobot>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swarm: Option<super::SwarmTable>,
}

/// One `[[robots]]` entry: a robot of a scene with several.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrowdRobot {
    pub start: [f64; 2],
    pub goal: [f64; 2],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<FieldMode>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on_arrival: Option<OnArrival>,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default)]
    pub model: RobotModel,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Map {
    pub file: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknown: Option<String>,
}

fn is_default(r: &LookText) -> bool {
    *r == LookText::default()
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub k_a: f64,
    pub k_r: f64,
    pub rho0: f64,
    #[serde(default = "default_attractive")]
    pub attractive: AttractiveLaw,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_star: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho_min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ge_cui_n: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nav_k: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_v: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_av: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Field {
    #[serde(default = "default_mode")]
    pub mode: FieldMode,
    #[serde(default = "default_direction")]
    pub direction: Direction,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonic_cells: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonic_tolerance: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonic_max_sweeps: Option<i64>,
    pub world: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planner {
    #[serde(default = "default_step")]
    pub step: f64,
    #[serde(default = "default_max_iterations")]
    pub max_iterations: i64,
    #[serde(default = "default_goal_tolerance")]
    pub goal_tolerance: f64,
    #[serde(default = "default_stall_window")]
    pub stall_window: i64,
    #[serde(default, skip_serializing_if = "is_no_escape")]
    pub escape: Escape,
    #[serde(default = "default_walk_steps")]
    pub walk_steps: i64,
    #[serde(default = "default_walk_tries")]
    pub walk_tries: i64,
    #[serde(default)]
    pub seed: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lookahead: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
}

fn is_no_escape(e: &Escape) -> bool {
    *e == Escape::None
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho0: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<Vec<[f64; 3]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat: Option<Repeat>,
}

impl Default for Field {
    fn default() -> Self {
        Field {
            mode: default_mode(),
            direction: default_direction(),
            harmonic_cells: None,
            harmonic_tolerance: None,
            harmonic_max_sweeps: None,
            world: None,
        }
    }
}

impl Default for Planner {
    fn default() -> Self {
        Planner {
            step: default_step(),
            max_iterations: default_max_iterations(),
            goal_tolerance: default_goal_tolerance(),
            stall_window: default_stall_window(),
            escape: Escape::None,
            walk_steps: default_walk_steps(),
            walk_tries: default_walk_tries(),
            seed: 0,
            lookahead: None,
            speed: None,
        }
    }
}

fn default_name() -> String {
    "unnamed".to_string()
}
fn default_attractive() -> AttractiveLaw {
    AttractiveLaw::Quadratic
}
fn default_mode() -> FieldMode {
    FieldMode::Vortex
}
fn default_direction() -> Direction {
    Direction::Auto
}
fn default_step() -> f64 {
    1.0
}
fn default_max_iterations() -> i64 {
    1000
}
fn default_goal_tolerance() -> f64 {
    1.0
}
pub fn default_stall_window() -> i64 {
    12
}
fn default_walk_steps() -> i64 {
    super::types::DEFAULT_WALK_STEPS as i64
}
fn default_walk_tries() -> i64 {
    super::types::DEFAULT_WALK_TRIES as i64
}
