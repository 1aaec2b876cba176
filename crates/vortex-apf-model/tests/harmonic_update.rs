//! The harmonic solve's update for one cell: the log-space mean, the over-relaxation and its
//! local ω, and the fused update in u = exp(v) checked against their composition.

use glam::DVec2;
use vortex_apf_model::harmonic::solve::{
    local_omega, log_mean, omega, over_relax, Relaxation, MAX_RELAXED_RISE, MIN_SHRINK,
};
use vortex_apf_model::harmonic::wide::Wide;
use vortex_apf_model::harmonic::*;
use vortex_apf_model::rng::Rng;

#[test]
fn the_log_mean_is_the_log_of_the_mean_and_never_infinite() {
    let (a, b, c, d): (f64, f64, f64, f64) = (-1.0, -2.0, -3.0, -0.5);
    let mean = (a.exp() + b.exp() + c.exp() + d.exp()) / 4.0;
    assert!((log_mean(a, b, c, d) - mean.ln()).abs() < 1e-14);
    // All four neighbours blocked: the cell stays blocked, finite.
    let blocked = log_mean(OBSTACLE_LOG, OBSTACLE_LOG, OBSTACLE_LOG, OBSTACLE_LOG);
    assert_eq!(blocked, OBSTACLE_LOG);
    // One open neighbour among walls: a quarter of its 1 − φ.
    let one = log_mean(-7.0, OBSTACLE_LOG, OBSTACLE_LOG, OBSTACLE_LOG);
    assert!((one - (-7.0 - LN_4)).abs() < 1e-12);
}

#[test]
fn over_relaxation_stays_finite_non_positive_and_leaves_unreached_cells_to_the_mean() {
    let w = 1.95;
    // A cell the goal has not reached, or whose neighbours it has not, takes the plain mean.
    assert_eq!(over_relax(OBSTACLE_LOG, -7.0, w), -7.0);
    assert_eq!(over_relax(-3.0, OBSTACLE_LOG, w), OBSTACLE_LOG);
    // ω = 1 is Gauss–Seidel.
    assert_eq!(over_relax(-3.0, -2.0, 1.0), -2.0);
    // A small rise overshoots the mean, by at most (ω − 1) times the gap; a rise past
    // MAX_RELAXED_RISE, the goal's news arriving, takes the mean itself.
    for gap in [0.001, 0.01, 0.95 * MAX_RELAXED_RISE] {
        let up = over_relax(-2.0 - gap, -2.0, w);
        assert!(up > -2.0 && up <= -2.0 + (w - 1.0) * gap, "{gap}: {up}");
    }
    for gap in [1.05 * MAX_RELAXED_RISE, 1.0, 30.0, 700.0, 1e6] {
        assert_eq!(over_relax(-2.0 - gap, -2.0, w), -2.0, "{gap}");
    }
    // And continuously so: just below the limit the overshoot is all but gone.
    let below = over_relax(-2.0 - 0.999 * MAX_RELAXED_RISE, -2.0, w);
    assert!(below > -2.0 && below < -2.0 + 1e-4, "{below}");
    // Near the goal the overshoot is held at v = 0 (φ = 0).
    assert_eq!(over_relax(-0.005, -0.001, w), 0.0);
    // Small steps are SOR of u = exp(v): u moves ω times as far as Gauss–Seidel would take it.
    let (old, mean) = (-5.0_f64, -5.001_f64);
    let u = old.exp() + w * (mean.exp() - old.exp());
    assert!((over_relax(old, mean, w) - u.ln()).abs() < 1e-12);
    // Where the over-relaxed u would shrink below MIN_SHRINK of itself (or go negative), the mean.
    let mean = old + 0.4_f64.ln();
    assert!(1.0 + w * ((mean - old).exp() - 1.0) < MIN_SHRINK);
    assert_eq!(over_relax(old, mean, w), mean);
}

/// A neighbourhood like the ones a solve meets: values near the cell's, far above or below it,
/// blocked or unreached neighbours, and now and then an unreached cell.
fn random_neighbourhood(rng: &mut Rng) -> (f64, [f64; 4]) {
    let depth = rng.range(-2000.0, 0.0);
    let near = |rng: &mut Rng| match rng.below(8) {
        0 => OBSTACLE_LOG,
        1 => depth + rng.range(-800.0, 800.0),
        2 => depth + rng.range(-0.05, 0.05),
        _ => depth + rng.range(-3.0, 3.0),
    };
    let old = if rng.below(20) == 0 {
        OBSTACLE_LOG
    } else {
        near(rng)
    };
    let around = [near(rng), near(rng), near(rng), near(rng)];
    (old.min(0.0), around.map(|x| x.min(0.0)))
}

#[test]
fn the_update_in_u_is_the_composition_of_mean_omega_and_over_relaxation() {
    let mut rng = Rng::new(26);
    for omega_max in [1.0, 1.5, 1.9, 1.99] {
        let relaxation = Relaxation::new(omega_max);
        for _ in 0..200_000 {
            let (old, around) = random_neighbourhood(&mut rng);
            let [l, r, d, u] = around;
            let mean = log_mean(l, r, d, u);
            let expected = if old > UNREACHED_LOG {
                over_relax(old, mean, local_omega(old, around, omega_max))
            } else {
                mean
            };
            let step = relaxation.update(Wide::from_log(old), around.map(Wide::from_log));
            let got = step.value.log();
            assert!(got.is_finite(), "{old} {around:?}: {got}");
            let change = step.change.max(step.ratio.ln().abs());
            let moved = (got - old).abs();
            assert!(
                (change - moved).abs() <= 1e-9 * moved.max(1.0),
                "{old} {around:?}: change {change} against {moved}"
            );
            // Within rounding of the two evaluations (the one in u takes exp(mean − old)
            // without first rounding mean to |v|'s precision).
            let slack = 1e-12 * expected.abs().max(1.0);
            assert!(
                (got - expected).abs() <= slack,
                "ω {omega_max}, old {old}, around {around:?}: {got} against {expected}"
            );
        }
    }
}

#[test]
fn the_local_omega_is_one_in_a_dead_end_and_the_levels_own_in_open_space() {
    let level = HarmonicGrid {
        width: 256,
        height: 100,
        origin: DVec2::ZERO,
        cell: 1.0,
        cells: vec![Cell::Free; 256 * 100],
    };
    let most = omega(&level);
    assert!((most - 2.0 / (1.0 + (std::f64::consts::PI / 256.0).sin())).abs() < 1e-15);
    // Three walls round it: nothing to over-relax.
    let dead_end = [-4.0, OBSTACLE_LOG, OBSTACLE_LOG, OBSTACLE_LOG];
    assert_eq!(local_omega(-5.4, dead_end, most), 1.0);
    // A one-cell corridor whose u falls by 2 − √3 a cell (its exact solution): ρ = 1/2.
    let r = (2.0 - 3.0_f64.sqrt()).ln();
    let corridor = [-10.0 - r, -10.0 + r, OBSTACLE_LOG, OBSTACLE_LOG];
    let expected = 2.0 / (1.0 + 0.75_f64.sqrt());
    assert!((local_omega(-10.0, corridor, most) - expected).abs() < 1e-12);
    // Open space with v linear in x and y: ρ = 1, held to the level's ω.
    let open = [-9.0, -11.0, -10.5, -9.5];
    assert!((local_omega(-10.0, open, most) - most).abs() < 1e-12);
}
