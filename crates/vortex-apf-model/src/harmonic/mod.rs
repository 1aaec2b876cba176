//! The `harmonic` field mode: a potential with no local minimum in the free space, solved over a
//! grid instead of evaluated in closed form.
//!
//! φ solves Laplace's equation over the free cells, held at 1 on obstacles and on the ring
//! outside the grid and at 0 on the goal's cell (Connolly, Burns & Weiss, "Path planning using
//! Laplace's equation", ICRA 1990). A harmonic function has no interior minimum, so descent from
//! any cell connected to the goal reaches it. Far from the goal φ comes exponentially close to 1,
//! which f32 (the GPU's only float) rounds to a flat 1 a few dozen cells away; so the solve is for
//! v = ln(1 − φ) with a log-sum-exp form of the 5-point update, as in Wray, Ruiken, Grupen &
//! Zilberstein, "Log-Space Harmonic Function Path Planning" (IROS 2016):
//! v ← m + ln Σₙ exp(vₙ − m) − ln 4, m the largest of the four neighbours.
//!
//! - [`grid`]: the discretisation (which cells are free, blocked, the goal), from any scene;
//! - `solve`: the f64 reference solve (red-black Gauss–Seidel, started coarse-to-fine), the
//!   oracle of the GPU kernel, with the same discrete equations and stopping rule;
//! - [`wide`]: u = exp(v) with a 32-bit exponent, in which the CPU sweeps without calling exp;
//! - [`sample`]: U = −v and F = −∇U at any position by bilinear interpolation;
//! - [`cache`]: solved fields kept per (bounds, obstacles, map, goal, grid, stopping rule), so
//!   moving the start, a basin map or a study's scenarios sharing a goal never solve again.

pub mod cache;
pub mod grid;
pub mod sample;
pub mod solve;
pub mod wide;

pub use cache::{field_for, field_with, forget, take_warnings};
pub use grid::{Cell, HarmonicGrid};
pub use sample::HarmonicField;
pub use solve::{solve, solve_levels, Relaxed, Solution};

/// v = ln(1 − φ) of an obstacle cell (φ = 1 would be −∞): finite in f32 and f64 alike, and so far
/// below every value a solve reaches that exp(obstacle − m) is exactly 0 beside any reached
/// neighbour (mirrored in `shaders/harmonic.wgsl`).
pub const OBSTACLE_LOG: f64 = -1.0e30;

/// A free cell whose v is still below this was never reached from the goal: its region is not
/// connected to it (or the sweep budget ran out before the solve got there).
pub const UNREACHED_LOG: f64 = 0.5 * OBSTACLE_LOG;

/// ln 4: the log of the 5-point stencil's neighbour count.
pub const LN_4: f64 = std::f64::consts::LN_2 * 2.0;

pub use crate::scene::harmonic_settings::{
    HarmonicSettings, DEFAULT_CELLS, DEFAULT_MAX_SWEEPS, DEFAULT_TOLERANCE, MAX_CELLS,
};
