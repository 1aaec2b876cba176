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
    pub const ALL: [FieldMode; 4] = [
        FieldMode::Conventional,
        FieldMode::Vortex,
        FieldMode::Hybrid,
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
        }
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

/// A comma-separated list of modes, as `--modes` takes it; the error is a sentence.
pub fn parse_mode_list(list: &str) -> Result<Vec<FieldMode>, String> {
    let modes = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|name| {
            FieldMode::parse(name).ok_or_else(|| {
                let known: Vec<&str> = FieldMode::ALL.iter().map(|m| m.name()).collect();
                format!(
                    "unknown mode `{name}` (expected one of {})",
                    known.join(", ")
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
}

impl Obstacle {
    /// A point that is representative of the obstacle: its centre or its vertices' mean.
    pub fn centroid(&self) -> DVec2 {
        match &self.shape {
            Shape::Point { center } | Shape::Circle { center, .. } => *center,
            Shape::Polygon { vertices } => {
                vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64
            }
        }
    }

    /// Radius of the smallest disc about [`Obstacle::centroid`] that holds the body.
    pub fn extent(&self) -> f64 {
        match &self.shape {
            Shape::Point { .. } => 0.0,
            Shape::Circle { radius, .. } => *radius,
            Shape::Polygon { vertices } => {
                let c = self.centroid();
                vertices.iter().map(|v| v.distance(c)).fold(0.0, f64::max)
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
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldConfig {
    pub mode: FieldMode,
    pub direction: Direction,
    /// The grid and stopping rule of the `harmonic` mode's solve.
    pub harmonic: super::harmonic_settings::HarmonicSettings,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    pub step: f64,
    pub max_iterations: usize,
    pub goal_tolerance: f64,
    /// Steps over which the planner looks for net progress before it calls the robot stalled.
    pub stall_window: usize,
}
