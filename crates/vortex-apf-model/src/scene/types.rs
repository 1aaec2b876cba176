//! The typed parts a scene is built of: the attractive law, the field's mode and turning
//! direction, the gains, the planner's settings and the obstacles. (The `[render]` table's names
//! are [`crate::look`]'s.)

use std::fmt;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::Shape;

/// Smallest distance the repulsive law ever sees. Every evaluator clamps ρ to this, so the field is
/// finite at a point obstacle's centre and inside bodies. A point obstacle's body is the disc of
/// this radius.
pub const DEFAULT_RHO_MIN: f64 = 0.01;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AttractiveLaw {
    /// U_a = ½ k_a d² (the paper's eq. 1).
    Quadratic,
    /// U_a = k_a d: constant pull, whatever the distance.
    Conic,
    /// Quadratic within `d_star` of the goal, conic (with matching slope) beyond.
    Hybrid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldMode {
    /// F_t = F_a + Σ F_r.
    Conventional,
    /// F_t = F_a + Σ F_v (eq. 10): repulsion replaced by its 90° rotation.
    Vortex,
    /// F_t = F_a + Σ (F_r + F_v).
    Hybrid,
    /// U = −ln(1 − φ), φ the harmonic potential solved over a grid of the free space
    /// (the `harmonic` module); F = −∇U by bilinear interpolation.
    Harmonic,
    /// Ge & Cui's repulsion, scaled by the goal distance so the goal is the minimum even
    /// inside an obstacle's influence (`remedies::ge_cui_repulsion`).
    #[serde(rename = "ge-cui")]
    GeCui,
    /// Rimon & Koditschek's navigation function on a sphere world (`remedies::navigation`).
    Navigation,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// F_r turned by −90°: clockwise about the obstacle (y-up).
    Cw,
    /// F_r turned by +90° (eq. 10's "+" sign): counter-clockwise about the obstacle.
    Ccw,
    /// Per obstacle, toward the side of the obstacle–goal line the robot is on.
    Auto,
}

impl FieldMode {
    pub const ALL: [FieldMode; 6] = [
        FieldMode::Conventional,
        FieldMode::Vortex,
        FieldMode::Hybrid,
        FieldMode::GeCui,
        FieldMode::Navigation,
        FieldMode::Harmonic,
    ];

    pub fn parse(name: &str) -> Option<FieldMode> {
        FieldMode::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            FieldMode::Conventional => "conventional",
            FieldMode::Vortex => "vortex",
            FieldMode::Hybrid => "hybrid",
            FieldMode::Harmonic => "harmonic",
            FieldMode::GeCui => "ge-cui",
            FieldMode::Navigation => "navigation",
        }
    }

    /// Every mode's name, as an error message lists them: "a, b or c".
    pub fn names_listed() -> String {
        listed(&FieldMode::ALL.map(FieldMode::name))
    }

    /// Whether the mode uses the rotated (vortex) part of the repulsion.
    pub fn has_vortex(self) -> bool {
        matches!(self, FieldMode::Vortex | FieldMode::Hybrid)
    }

    /// Whether the mode uses the plain repulsive part.
    pub fn has_repulsion(self) -> bool {
        matches!(self, FieldMode::Conventional | FieldMode::Hybrid)
    }

    /// Whether the field is a solved grid rather than a closed form per position.
    pub fn is_solved(self) -> bool {
        self == FieldMode::Harmonic
    }
}

/// "a", "a or b", "a, b or c": how messages list the names a value may take.
pub fn listed(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => one.to_string(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

/// What the planner does when the robot is trapped, or how it steers throughout (`guided`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Escape {
    /// Stop where the field traps the robot.
    #[default]
    None,
    /// Barraquand & Latombe's random walk out of the trap, then descent again.
    RandomWalk,
    /// The attraction pulls toward a point `lookahead` ahead along an A* path.
    Guided,
}

impl Escape {
    pub const ALL: [Escape; 3] = [Escape::None, Escape::RandomWalk, Escape::Guided];

    pub fn parse(name: &str) -> Option<Escape> {
        Escape::ALL.into_iter().find(|e| e.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Escape::None => "none",
            Escape::RandomWalk => "random-walk",
            Escape::Guided => "guided",
        }
    }

    /// Every escape's name, as an error message lists them.
    pub fn names_listed() -> String {
        listed(&Escape::ALL.map(Escape::name))
    }
}

impl fmt::Display for Escape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A comma-separated list of modes, as `--modes` takes it; the error is a sentence.
pub fn parse_mode_list(list: &str) -> Result<Vec<FieldMode>, String> {
    let modes = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|name| {
            FieldMode::parse(name).ok_or_else(|| {
                format!(
                    "unknown mode `{name}` (expected {})",
                    FieldMode::names_listed()
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if modes.is_empty() {
        return Err("--modes needs at least one mode".into());
    }
    Ok(modes)
}

impl Direction {
    pub const ALL: [Direction; 3] = [Direction::Cw, Direction::Ccw, Direction::Auto];

    pub fn parse(name: &str) -> Option<Direction> {
        Direction::ALL.into_iter().find(|d| d.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Direction::Cw => "cw",
            Direction::Ccw => "ccw",
            Direction::Auto => "auto",
        }
    }
}

impl AttractiveLaw {
    pub fn name(self) -> &'static str {
        match self {
            AttractiveLaw::Quadratic => "quadratic",
            AttractiveLaw::Conic => "conic",
            AttractiveLaw::Hybrid => "hybrid",
        }
    }
}

impl fmt::Display for FieldMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub shape: Shape,
    /// Influence distance ρ0 of this obstacle (the scene's unless overridden).
    pub rho0: f64,
    /// Whether ρ0 was set on the obstacle itself (kept so a scene writes back as it was read).
    pub rho0_overridden: bool,
    /// How the body moves; `shape` is where it is at time 0 (or as written, for a path).
    pub motion: super::Motion,
}

impl Obstacle {
    /// A point that is representative of the obstacle: its centre or its vertices' mean.
    pub fn centroid(&self) -> DVec2 {
        match &self.shape {
            Shape::Point { center } | Shape::Circle { center, .. } => *center,
            Shape::Polygon { vertices, .. } => {
                vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64
            }
        }
    }

    /// Radius of the smallest disc about [`Obstacle::centroid`] that holds the body.
    pub fn extent(&self) -> f64 {
        match &self.shape {
            Shape::Point { .. } => 0.0,
            Shape::Circle { radius, .. } => *radius,
            Shape::Polygon { vertices, rounding } => {
                let c = self.centroid();
                let corners = vertices.iter().map(|v| v.distance(c)).fold(0.0, f64::max);
                corners + rounding
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub k_a: f64,
    pub k_r: f64,
    pub rho0: f64,
    pub attractive: AttractiveLaw,
    /// Where the hybrid attractive law switches from quadratic to conic.
    pub d_star: f64,
    pub rho_min: f64,
    /// Ge & Cui's exponent n of the goal-distance factor dⁿ (`ge-cui` mode), > 0.
    pub ge_cui_n: f64,
    /// The navigation function's exponent k (`navigation` mode), ≥ 1.
    pub nav_k: f64,
    /// The gain of the repulsion that grows with the robot's approach speed toward a body
    /// (`planner::velocity_repulsion`), ≥ 0; 0 leaves it out.
    pub k_v: f64,
    /// The gain of the attraction toward the goal's velocity (`planner::velocity_attraction`),
    /// ≥ 0; 0 leaves it out.
    pub k_av: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldConfig {
    pub mode: FieldMode,
    pub direction: Direction,
    /// The grid and stopping rule of the `harmonic` mode's solve.
    pub harmonic: super::harmonic_settings::HarmonicSettings,
    /// The navigation function's world disc [cx, cy, r], as the scene gave it; `None` means the
    /// bounds' circumscribed circle (`Scene::navigation_world`).
    pub world: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    pub step: f64,
    pub max_iterations: usize,
    pub goal_tolerance: f64,
    /// Steps over which the planner looks for net progress before it calls the robot stalled.
    pub stall_window: usize,
    /// What to do on a trap, or how to steer (`guided`).
    pub escape: Escape,
    /// Steps of one random walk (`random-walk`).
    pub walk_steps: usize,
    /// Random walks allowed in one plan before a trap is final (`random-walk`).
    pub walk_tries: usize,
    /// Seed of the random walks: a plan from a given start is the same on every run.
    pub seed: u64,
    /// How far ahead along the A* path the guided attraction pulls (`guided`).
    pub lookahead: f64,
    /// The robot's speed in world units a second: an iteration lasts `step / speed` seconds.
    pub speed: f64,
}

/// The robot's speed when `planner.speed` is not given: one world unit a second, so an
/// iteration of a unit step lasts a second.
pub const DEFAULT_SPEED: f64 = 1.0;

/// Steps of one random walk when `planner.walk_steps` is not given.
pub const DEFAULT_WALK_STEPS: usize = 100;
/// Random walks per plan when `planner.walk_tries` is not given.
pub const DEFAULT_WALK_TRIES: usize = 10;

impl PlannerConfig {
    /// The step settings given, no escape (the escape keys at their defaults; the lookahead,
    /// unused without `guided`, one influence distance `rho0`).
    pub fn plain(step: f64, max_iterations: usize, goal_tolerance: f64, rho0: f64) -> Self {
        PlannerConfig {
            step,
            max_iterations,
            goal_tolerance,
            stall_window: 12,
            escape: Escape::None,
            walk_steps: DEFAULT_WALK_STEPS,
            walk_tries: DEFAULT_WALK_TRIES,
            seed: 0,
            lookahead: rho0,
            speed: DEFAULT_SPEED,
        }
    }
}
