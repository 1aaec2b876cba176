//! The remedy fields other than the vortex, in f64, beside their f32 twins in
//! `shaders/model.wgsl`:
//! - Ge & Cui's repulsion (S. S. Ge and Y. J. Cui, "New potential functions for mobile robot
//!   path planning", IEEE Trans. Robotics and Automation 16(5), 2000): the conventional
//!   repulsion times dⁿ, d the distance to the goal, so it vanishes at the goal and the goal
//!   stays the minimum however close an obstacle is;
//! - Rimon & Koditschek's navigation function (E. Rimon and D. E. Koditschek, "Exact robot
//!   navigation using artificial potential functions", IEEE Trans. Robotics and Automation 8(5),
//!   1992) on a sphere world: φ = γ / (γᵏ + β)^(1/k), γ = |q − q_g|², β = β₀ Π βᵢ, β₀ = r₀² −
//!   |q − c₀|² for the world disc and βᵢ = |q − cᵢ|² − rᵢ² for each disc (a point's radius is
//!   ρ_min). Its only minimum is the goal once k is large enough.

use glam::DVec2;

use crate::scene::{Gains, Scene, Shape};

/// Ge & Cui's U_r and F_r for one body at distance `distance` (clamped at ρ_min), `away` the unit
/// vector from the body to `q`: within ρ0, U_r = ½ k_r (1/ρ − 1/ρ0)² dⁿ and F_r = F1 n̂_OR +
/// F2 n̂_RG with F1 = k_r (1/ρ − 1/ρ0) dⁿ / ρ² (away from the obstacle) and F2 = (n/2) k_r
/// (1/ρ − 1/ρ0)² dⁿ⁻¹ (toward the goal); F_r = −∇U_r. At the goal itself F2 has no direction
/// and is zero.
pub fn ge_cui_repulsion(
    gains: &Gains,
    goal: DVec2,
    q: DVec2,
    body: (f64, DVec2),
    rho0: f64,
) -> (f64, DVec2) {
    ge_cui_term(gains, &GoalPowers::new(gains, goal, q), body, rho0)
}

/// What Ge & Cui's repulsion needs of the goal at one position, the same for every body: the
/// unit vector toward the goal, dⁿ and dⁿ⁻¹. Taken once per position, not once per body (the two
/// powers are the dearest part of the term).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GoalPowers {
    toward_goal: DVec2,
    dn: f64,
    /// dⁿ⁻¹; `None` at the goal itself, where F2 has no direction.
    dn1: Option<f64>,
}

impl GoalPowers {
    pub(crate) fn new(gains: &Gains, goal: DVec2, q: DVec2) -> GoalPowers {
        let n = gains.ge_cui_n;
        let to_goal = goal - q;
        let d = to_goal.length();
        GoalPowers {
            toward_goal: if d > 0.0 { to_goal / d } else { DVec2::ZERO },
            dn: d.powf(n),
            dn1: (d > 0.0).then(|| d.powf(n - 1.0)),
        }
    }
}

/// [`ge_cui_repulsion`] with the goal's powers at the position taken already.
#[inline]
pub(crate) fn ge_cui_term(
    gains: &Gains,
    goal: &GoalPowers,
    (distance, away): (f64, DVec2),
    rho0: f64,
) -> (f64, DVec2) {
    let rho = distance.max(gains.rho_min);
    if rho > rho0 {
        return (0.0, DVec2::ZERO);
    }
    let n = gains.ge_cui_n;
    let excess = 1.0 / rho - 1.0 / rho0;
    let dn = goal.dn;
    let u = 0.5 * gains.k_r * excess * excess * dn;
    let f1 = gains.k_r * excess * dn / (rho * rho);
    let f2 = goal
        .dn1
        .map_or(0.0, |dn1| 0.5 * n * gains.k_r * excess * excess * dn1);
    (u, f1 * away + f2 * goal.toward_goal)
}

/// One factor of β: its logarithm and the gradient of that logarithm, ∇βⱼ/βⱼ. The free
/// distance ρ to the boundary (clamped at ρ_min, so the log stays finite inside a body and on
/// the world's edge) gives βⱼ = ρ (ρ + 2r) for a disc of radius r, βⱼ = ρ (2r − ρ) for the world.
fn log_factor(rho: f64, other: f64, gradient: DVec2) -> (f64, DVec2) {
    let beta = rho * other;
    (beta.ln(), gradient / beta)
}

/// ln β and ∇β/β = Σ ∇βⱼ/βⱼ at `q`, over the world disc and every obstacle as a disc.
fn log_beta(scene: &Scene, q: DVec2) -> (f64, DVec2) {
    let rho_min = scene.gains.rho_min;
    let (c0, r0) = scene.navigation_world();
    let s = q.distance(c0);
    let rho = (r0 - s).max(rho_min);
    let (mut ln_beta, mut grad) = log_factor(rho, 2.0 * r0 - rho, -2.0 * (q - c0));
    for o in &scene.obstacles {
        let (centre, radius) = match o.shape {
            Shape::Point { center } => (center, rho_min),
            Shape::Circle { center, radius } => (center, radius),
            // Refused by Scene::check_mode; kept finite (a disc round its vertices) for a
            // caller that evaluates anyway.
            Shape::Polygon { .. } => (o.centroid(), o.extent()),
        };
        let rho = (q.distance(centre) - radius).max(rho_min);
        let (l, g) = log_factor(rho, rho + 2.0 * radius, 2.0 * (q - centre));
        ln_beta += l;
        grad += g;
    }
    (ln_beta, grad)
}

/// ln(eᵃ + eᵇ) without overflow.
fn log_add_exp(a: f64, b: f64) -> f64 {
    let m = a.max(b);
    m + (-(a - b).abs()).exp().ln_1p()
}

/// The navigation function at one position and its force, split in two: −∇φ = F_a + F_r.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Navigation {
    /// φ ∈ [0, 1]: 0 at the goal, 1 on every boundary.
    pub phi: f64,
    /// The goal's share of −∇φ (the γ term).
    pub f_a: DVec2,
    /// The obstacles' and the world's share (the β term).
    pub f_r: DVec2,
}

/// The navigation function at `q` in log form, so that neither γᵏ nor β is ever formed:
/// L = ln(γᵏ + β) = logaddexp(k ln γ, ln β), φ = exp(ln γ − L/k) ∈ [0, 1], and
/// −∇φ = −φ (1 − w) (∇γ/γ − ∇β/(kβ)) with 1 − w = β/(γᵏ + β) = exp(ln β − L). The first part
/// (toward the goal) is F_a, the second (away from the obstacles and the world's edge) F_r;
/// φ is U_a and U_t. φ/γ = exp(−L/k) is taken directly, so the goal divides nothing.
pub fn navigation(scene: &Scene, q: DVec2) -> Navigation {
    let k = scene.gains.nav_k;
    let offset = q - scene.goal;
    let gamma = offset.length_squared();
    if gamma == 0.0 {
        return Navigation::default();
    }
    let ln_gamma = gamma.ln();
    let (ln_beta, grad_ln_beta) = log_beta(scene, q);
    let l = log_add_exp(k * ln_gamma, ln_beta);
    let phi = (ln_gamma - l / k).exp();
    let one_minus_w = (ln_beta - l).exp();
    let f_a = -one_minus_w * (-l / k).exp() * 2.0 * offset;
    let f_r = one_minus_w * phi / k * grad_ln_beta;
    Navigation { phi, f_a, f_r }
}
