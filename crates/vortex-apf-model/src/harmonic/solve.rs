//! The f64 reference solve: red-black successive over-relaxation on v = ln(1 − φ), coarse to
//! fine.
//!
//! Each free cell's v becomes the log of the mean of its four neighbours' 1 − φ, computed without
//! leaving log space: v ← m + ln Σₙ exp(vₙ − m) − ln 4, m the largest neighbour (the log-sum-exp
//! form of Wray, Ruiken, Grupen & Zilberstein, IROS 2016, whose CUDA solver is red-black
//! Gauss–Seidel). Each update is over-relaxed ([`over_relax`]), by a per-cell ω that is near 1 in
//! narrow corridors and approaches the classical optimum in open regions ([`local_omega`]):
//! Gauss–Seidel's slowest error decays at 1 − O(1/W²) per sweep, W the width of the widest open
//! region, and over-relaxation at 1 − O(1/W). A sweep updates the red cells ((i + j) even) from the black ones, then the
//! black from the red; since no cell of one colour reads another of its colour, the order within a
//! colour does not matter, which is what lets the GPU update a colour in one pass and still
//! solve exactly these equations.
//!
//! Far from the goal the update behaves like a max, so news of the goal travels about a cell per
//! half-sweep: a solve from scratch needs sweeps in proportion to the longest path. So the grid is
//! solved first at the coarsest of a pyramid of 2 × 2 coarsenings ([`HarmonicGrid::coarser`]), each
//! solution (v is nearly resolution-independent: it is ln(1 − φ) at the same place) starting the
//! next finer level. Each level's ω is from its own size ([`omega`]). Every level stops when the
//! largest change of a sweep falls below the tolerance, or after the sweep budget; the finest
//! level's outcome is the solve's.
//!
//! [`log_mean`], [`local_omega`] and [`over_relax`] are the update's definition, which the WGSL
//! kernel and the NumPy script evaluate as written. The CPU sweeps evaluate it in u = exp(v)
//! held with a wide exponent ([`Wide`], [`Relaxation::update`]), where each exp(vₙ − v) is a
//! quotient and a level calls no exp or log but to convert v in and out; a test holds the two
//! equal within rounding.

use super::grid::{Cell, HarmonicGrid};
use super::wide::Wide;
use super::{HarmonicSettings, LN_4, OBSTACLE_LOG, UNREACHED_LOG};

/// A level's shorter side below which the pyramid stops coarsening.
pub const COARSEST_SIDE: u32 = 8;

/// A solved grid and how the solve went.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// v = ln(1 − φ) per cell, row-major from the bottom: 0 at the goal, [`OBSTACLE_LOG`] on
    /// blocked cells, below [`super::UNREACHED_LOG`] on free cells the goal never reached.
    pub v: Vec<f64>,
    /// Sweeps on the finest level.
    pub sweeps: u32,
    /// Sweeps over every level, coarse ones included.
    pub total_sweeps: u32,
    /// Largest change of v in the finest level's last sweep.
    pub last_change: f64,
    /// Whether the finest level stopped on the tolerance rather than on the budget.
    pub converged: bool,
    /// Levels solved, the finest included.
    pub levels: u32,
}

/// The pyramid of grids a solve visits, finest first.
pub fn pyramid(grid: &HarmonicGrid) -> Vec<HarmonicGrid> {
    let mut levels = vec![grid.clone()];
    loop {
        let last = levels.last().expect("the pyramid holds the grid itself");
        if last.width.min(last.height) < 2 * COARSEST_SIDE {
            return levels;
        }
        let next = last.coarser();
        levels.push(next);
    }
}

/// Solves `grid` under `settings`' stopping rule, coarse to fine, in f64.
pub fn solve(grid: &HarmonicGrid, settings: &HarmonicSettings) -> Solution {
    let relax_f64 = |level: &HarmonicGrid, v: &mut [f64], s: &HarmonicSettings| {
        Ok::<_, std::convert::Infallible>(relax(level, v, s))
    };
    match solve_levels(grid, settings, relax_f64) {
        Ok(solution) => solution,
        Err(never) => match never {},
    }
}

/// The coarse-to-fine solve with each level relaxed by `relax_level` (given the level's grid and
/// its padded starting v, which it relaxes in place): [`relax`] here, the WGSL kernel on the GPU.
/// The pyramid, the starting values and the prolongation are this one function's, so both
/// solvers start every level from the same values.
pub fn solve_levels<E>(
    grid: &HarmonicGrid,
    settings: &HarmonicSettings,
    mut relax_level: impl FnMut(&HarmonicGrid, &mut [f64], &HarmonicSettings) -> Result<Relaxed, E>,
) -> Result<Solution, E> {
    let levels = pyramid(grid);
    let mut v = initial(levels.last().expect("at least one level"));
    let mut total_sweeps = 0;
    for k in (1..levels.len()).rev() {
        total_sweeps += relax_level(&levels[k], &mut v, settings)?.sweeps;
        v = prolong(&levels[k], &v, &levels[k - 1]);
    }
    let finest = relax_level(grid, &mut v, settings)?;
    Ok(Solution {
        v: unpad(grid, &v),
        sweeps: finest.sweeps,
        total_sweeps: total_sweeps + finest.sweeps,
        last_change: finest.change,
        converged: finest.converged,
        levels: levels.len() as u32,
    })
}

/// How one level's relaxation ended.
pub struct Relaxed {
    pub sweeps: u32,
    pub change: f64,
    pub converged: bool,
}

/// Red-black sweeps over a padded `v` until the stopping rule holds, in u = exp(v) with a wide
/// exponent ([`Wide`]): v is converted once on the way in and once on the way out.
pub fn relax(grid: &HarmonicGrid, v: &mut [f64], settings: &HarmonicSettings) -> Relaxed {
    let kinds = padded_kinds(grid);
    let width = grid.width as usize + 2;
    let relaxation = Relaxation::new(omega(grid));
    let mut u: Vec<Wide> = v.iter().map(|&x| Wide::from_log(x)).collect();
    let mut next = u.clone();
    let mut relaxed = Relaxed {
        sweeps: 0,
        change: f64::INFINITY,
        converged: false,
    };
    while relaxed.sweeps < settings.max_sweeps {
        let red = half_sweep(width, &kinds, &u, &mut next, 0, &relaxation);
        std::mem::swap(&mut u, &mut next);
        let black = half_sweep(width, &kinds, &u, &mut next, 1, &relaxation);
        std::mem::swap(&mut u, &mut next);
        relaxed.sweeps += 1;
        relaxed.change = red.max(black);
        if relaxed.change < settings.tolerance {
            relaxed.converged = true;
            break;
        }
    }
    for (x, w) in v.iter_mut().zip(&u) {
        *x = w.log();
    }
    relaxed
}

/// Writes into `next` every cell of `u`, the free cells of one colour (`parity` = (i + j) mod 2,
/// in padded coordinates) updated; returns the largest change of v.
fn half_sweep(
    width: usize,
    kinds: &[Cell],
    u: &[Wide],
    next: &mut [Wide],
    parity: usize,
    relaxation: &Relaxation,
) -> f64 {
    crate::par::max_over_rows(width, next, |j, row| {
        let here = &u[j * width..(j + 1) * width];
        row.copy_from_slice(here);
        if j == 0 || (j + 1) * width >= u.len() {
            return 0.0;
        }
        let (below, above) = (
            &u[(j - 1) * width..j * width],
            &u[(j + 1) * width..(j + 2) * width],
        );
        let kinds = &kinds[j * width..(j + 1) * width];
        let mut largest = LargestChange::default();
        let first = 1 + (j + 1 + parity) % 2;
        for i in (first..width - 1).step_by(2) {
            if kinds[i] != Cell::Free {
                continue;
            }
            let around = [here[i - 1], here[i + 1], below[i], above[i]];
            let step = relaxation.update(here[i], around);
            largest.add(&step);
            row[i] = step.value;
        }
        largest.value()
    })
}

/// The largest |Δv| of a row, kept as the largest and smallest quotient of new u to old so that
/// no cell takes a logarithm.
struct LargestChange {
    most: f64,
    least: f64,
    other: f64,
}

impl Default for LargestChange {
    fn default() -> LargestChange {
        LargestChange {
            most: 1.0,
            least: 1.0,
            other: 0.0,
        }
    }
}

impl LargestChange {
    fn add(&mut self, step: &Step) {
        self.most = self.most.max(step.ratio);
        self.least = self.least.min(step.ratio);
        self.other = self.other.max(step.change);
    }

    fn value(&self) -> f64 {
        self.other.max(self.most.ln()).max(-self.least.ln())
    }
}

/// A cell's update: its new u, and how far it moved.
#[derive(Debug, Clone, Copy)]
pub struct Step {
    pub value: Wide,
    /// New u over old u, where both are reached and the quotient is an f64; 1 otherwise.
    pub ratio: f64,
    /// |Δv| of a move `ratio` does not hold (a cell reached or lost, or a rise past 2¹⁰⁰⁰);
    /// 0 otherwise.
    pub change: f64,
}

impl Step {
    /// A move measured in v, for the rare cells `ratio` cannot describe.
    fn measured(old: Wide, value: Wide) -> Step {
        let change = if value == old {
            0.0
        } else {
            (value.log() - old.log()).abs()
        };
        Step {
            value,
            ratio: 1.0,
            change,
        }
    }
}

/// The most powers of two a neighbour may stand above a cell for the update to take their
/// quotient as an f64; a rise that large (v up by 690 and more) takes the mean anyway.
const WIDEST_RISE: i32 = 1000;

/// The least q in which the quotients [`Wide::over`] drops (each below 2⁻¹⁰²²) make no
/// difference in f64.
const DROPPED_QUOTIENTS_NEGLIGIBLE: f64 = 1e-280;

/// One level's over-relaxation limits, and the update of a cell under them.
#[derive(Debug, Clone, Copy)]
pub struct Relaxation {
    /// The local Jacobi radius the level's largest ω ([`omega`]) stands for.
    rho_max: f64,
    /// exp([`MAX_RELAXED_RISE`]): the largest ratio of mean u to own u that is over-relaxed.
    rise_ratio: f64,
}

impl Relaxation {
    pub fn new(omega_max: f64) -> Relaxation {
        let s = 2.0 / omega_max - 1.0;
        Relaxation {
            rho_max: (1.0 - s * s).max(0.0).sqrt(),
            rise_ratio: MAX_RELAXED_RISE.exp(),
        }
    }

    /// A free cell's update from its old u and its neighbours' `[left, right, down, up]`:
    /// `over_relax(old, log_mean(..), local_omega(..))` in v, or the plain mean for a cell the
    /// goal has not reached, evaluated in u, where each weight exp(vₙ − v) is the quotient
    /// uₙ / u; equal to that composition within rounding, as a test checks.
    #[inline]
    pub fn update(&self, old: Wide, around: [Wide; 4]) -> Step {
        let rise = around
            .iter()
            .fold(i32::MIN, |most, n| most.max(n.exponent_above(old)));
        if old.is_zero() || rise > WIDEST_RISE {
            return Step::measured(old, Wide::mean(around));
        }
        let inverse = old.inverse_mantissa();
        let [l, r, d, u] = around.map(|n| n.over(old, inverse));
        // q, the neighbours' mean u over the cell's own.
        let q = 0.25 * (l + r + d + u);
        let rho = 0.5 * ((l * r).sqrt() + (d * u).sqrt());
        let omega = 2.0 / (1.0 + (1.0 - rho.min(self.rho_max).powi(2)).sqrt());
        let omega = if q > 1.0 {
            rising_omega(omega, q)
        } else {
            omega
        };
        let shrink = 1.0 + omega * (q - 1.0);
        if q > self.rise_ratio || omega <= 1.0 || shrink < MIN_SHRINK {
            let value = Wide::mean(around);
            // Quotients below 2⁻¹⁰²² were dropped: q itself is then no measure of the move.
            if q < DROPPED_QUOTIENTS_NEGLIGIBLE {
                return Step::measured(old, value);
            }
            return Step {
                value,
                ratio: q,
                change: 0.0,
            };
        }
        let value = old.scaled(shrink);
        // v stays ≤ 0: u at most 1.
        if value.exponent_above(Wide::ONE) >= 0 {
            return Step {
                value: Wide::ONE,
                ratio: Wide::ONE.over(old, inverse),
                change: 0.0,
            };
        }
        Step {
            value,
            ratio: shrink,
            change: 0.0,
        }
    }
}

// The update's definition: log_mean, local_omega and over_relax, composed as Relaxation::update
// describes. WGSL and NumPy evaluate exactly this composition; the CPU evaluates it in u
// (Relaxation::update), tested equal to it.

/// The largest over-relaxation factor of a level: the classical optimum 2 / (1 + sin(π / L)) of
/// the 5-point Laplacian on a square L cells across, L the level's longer side (no region of the
/// level relaxes more slowly than that square). Each cell's own ω is [`local_omega`], at most this.
pub fn omega(level: &HarmonicGrid) -> f64 {
    let across = level.width.max(level.height).max(2) as f64;
    2.0 / (1.0 + (std::f64::consts::PI / across).sin())
}

/// A cell's ω from its neighbourhood (local SOR, after Botta & Veldman): the optimum
/// 2 / (1 + √(1 − ρ²)) for the local Jacobi spectral radius ρ of the linearised update, which
/// weighs neighbour n by exp(vₙ − v)/4: ρ = ½ (exp((v_left + v_right)/2 − v) + exp((v_down +
/// v_up)/2 − v)), at most 1, and at most the ρ of `omega_max`. Along a narrow corridor, beside a
/// wall or in a dead end the weights are lopsided and ρ is well below 1, so ω stays near 1 there:
/// one ω for the whole level, measured on the bench's maze, oscillates without end in its
/// one-cell corridors at ω = 1.5 and above, in log space and in u = exp(v) alike.
pub fn local_omega(v: f64, [l, r, d, u]: [f64; 4], omega_max: f64) -> f64 {
    let s = 2.0 / omega_max - 1.0;
    let rho_max = (1.0 - s * s).max(0.0).sqrt();
    let rho = 0.5 * (((l + r) * 0.5 - v).exp() + ((d + u) * 0.5 - v).exp());
    let rho = rho.min(rho_max);
    2.0 / (1.0 + (1.0 - rho * rho).sqrt())
}

/// A cell's new v from its old one and the log-mean of its neighbours: successive
/// over-relaxation of u = 1 − φ = exp(v), the linear unknown, in log space: u ← u + ω (ū − u),
/// ū = exp(mean).
///
/// With d = mean − old, that is v ← old + ln(1 + ω (eᵈ − 1)), written as
/// mean + ln(ω + (1 − ω) e⁻ᵈ) when d ≥ 0. A rise is over-relaxed less the larger it is
/// ([`rising_omega`]), and one past [`MAX_RELAXED_RISE`] takes the mean. Guards: a cell or a mean
/// the goal has not reached takes the mean, as Gauss–Seidel would; so does a cell whose
/// over-relaxed u would shrink below [`MIN_SHRINK`] of its old u (it goes negative once
/// ū < (1 − 1/ω) u); and v stays ≤ 0 (φ ≥ 0). ω = 1 is Gauss–Seidel exactly.
pub fn over_relax(old: f64, mean: f64, omega: f64) -> f64 {
    if omega <= 1.0 || old <= UNREACHED_LOG || mean <= UNREACHED_LOG {
        return mean;
    }
    let d = mean - old;
    let updated = if d >= 0.0 {
        if d > MAX_RELAXED_RISE {
            return mean;
        }
        let omega = rising_omega(omega, d.exp());
        mean + (omega + (1.0 - omega) * (-d).exp()).ln()
    } else {
        let shrink = 1.0 + omega * (d.exp() - 1.0);
        if shrink < MIN_SHRINK {
            return mean;
        }
        old + shrink.ln()
    };
    updated.min(0.0)
}

/// The largest rise of v an update over-relaxes; a cell whose neighbours' mean is further above
/// it takes the mean. A large rise is the goal's news arriving at a cell, and over-relaxing it
/// overshoots by up to ln ω: cheap for u, whose error there is tiny in absolute terms, but in v a
/// relative error that the far field then drains by a few hundredths a sweep. Measured on the
/// bench's maze, the first thousand finest-level sweeps at 256² pushed v up to 114 above where
/// the solve ended, and draining it took most of the 3,320 sweeps; with this guard there is no
/// overshoot and the level takes 1,940 (1,939 with [`rising_omega`]'s taper; 2% chosen from
/// 0.3%–100%: the real maps take fewest).
pub const MAX_RELAXED_RISE: f64 = 0.02;

/// The ω of a cell whose neighbours' mean u is `ratio` times its own (1 ≤ ratio ≤
/// exp([`MAX_RELAXED_RISE`])): `omega` for no rise, falling linearly in u's relative rise
/// ratio − 1 to 1 at the largest, so the update is continuous in the rise.
/// Cut off at once instead, a cell near ω = 2 can rise by just under the limit, overshoot, fall
/// back and rise again for ever: the 1024² maze held a change of 0.039 (2 × 0.02 × ω) for
/// thousands of sweeps and took 10,740 on its finest level; tapered, 7,754 (twice 512²'s).
pub fn rising_omega(omega: f64, ratio: f64) -> f64 {
    let most = MAX_RELAXED_RISE.exp() - 1.0;
    1.0 + (omega - 1.0) * (1.0 - (ratio - 1.0) / most)
}

/// The least factor one over-relaxed update may shrink u = 1 − φ by before the cell takes the
/// plain mean instead.
pub const MIN_SHRINK: f64 = 1.0 / 64.0;

/// ln of the mean of exp(a), exp(b), exp(c), exp(d), without overflow or underflow: the largest
/// is factored out, so the sum is at least 1 and its log finite.
pub fn log_mean(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let m = a.max(b).max(c).max(d);
    let sum = (a - m).exp() + (b - m).exp() + (c - m).exp() + (d - m).exp();
    m + sum.ln() - LN_4
}

/// Cell kinds with the blocked ring around them, (width + 2) × (height + 2).
pub fn padded_kinds(grid: &HarmonicGrid) -> Vec<Cell> {
    let (w, h) = (grid.width as usize, grid.height as usize);
    let mut kinds = vec![Cell::Obstacle; (w + 2) * (h + 2)];
    for j in 0..h {
        kinds[(j + 1) * (w + 2) + 1..(j + 1) * (w + 2) + 1 + w]
            .copy_from_slice(&grid.cells[j * w..(j + 1) * w]);
    }
    kinds
}

/// The starting v of a level solved from nothing: 0 at the goal, φ = 1 everywhere else.
fn initial(grid: &HarmonicGrid) -> Vec<f64> {
    padded_kinds(grid)
        .into_iter()
        .map(|c| if c == Cell::Goal { 0.0 } else { OBSTACLE_LOG })
        .collect()
}

/// A fine level's starting v from the coarser level's solution (both padded): each free cell
/// the goal reaches at the fine level takes its coarse parent's value, and every other cell
/// φ = 1. The coarse goal cell keeps its blocked children open, so a region it reached may lie
/// behind a wall of the goal's at the fine level; started from its parents' values there, such
/// a region has nothing to hold it up and sinks by a fixed amount every sweep, for ever (on
/// 16room_000 two levels ran out their 100,000 sweeps so).
fn prolong(coarse: &HarmonicGrid, coarse_v: &[f64], fine: &HarmonicGrid) -> Vec<f64> {
    let cw = coarse.width as usize + 2;
    let fw = fine.width as usize + 2;
    let kinds = padded_kinds(fine);
    let reached = reached_from_goal(&kinds, fw);
    kinds
        .iter()
        .enumerate()
        .map(|(k, kind)| {
            let (i, j) = (k % fw, k / fw);
            match kind {
                Cell::Goal => 0.0,
                Cell::Free if reached[k] => coarse_v[((j - 1) / 2 + 1) * cw + (i - 1) / 2 + 1],
                _ => OBSTACLE_LOG,
            }
        })
        .collect()
}

/// Which cells of the padded `kinds` (rows of `width`) the goal reaches through free cells,
/// moving between edge neighbours as the 5-point update does.
fn reached_from_goal(kinds: &[Cell], width: usize) -> Vec<bool> {
    let mut reached: Vec<bool> = kinds.iter().map(|&c| c == Cell::Goal).collect();
    let mut frontier: Vec<usize> = (0..kinds.len()).filter(|&k| reached[k]).collect();
    // The padding ring is blocked, so a free cell's four neighbours are all inside the plane.
    while let Some(k) = frontier.pop() {
        for n in [k - 1, k + 1, k - width, k + width] {
            if !reached[n] && kinds[n] == Cell::Free {
                reached[n] = true;
                frontier.push(n);
            }
        }
    }
    reached
}

/// The grid's own cells of a padded plane.
fn unpad(grid: &HarmonicGrid, padded: &[f64]) -> Vec<f64> {
    let (w, h) = (grid.width as usize, grid.height as usize);
    (0..h)
        .flat_map(|j| {
            padded[(j + 1) * (w + 2) + 1..(j + 1) * (w + 2) + 1 + w]
                .iter()
                .copied()
        })
        .collect()
}
