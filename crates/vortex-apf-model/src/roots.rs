//! Comparisons of a rounded square root with a bound, decided by squares where the squares leave
//! no doubt, and by the root itself where they do. The planner asks several such questions every
//! step (has the robot arrived, has it stalled, has the force vanished), each a comparison of a
//! length; a square root costs as much as the rest of the comparison many times over. The answer
//! is always the one `x.sqrt() <= t` gives, bit for bit: squares only decide when x is farther
//! from t² than any rounding could move it.

/// How far (relatively) x must be from t² for the squares to decide: far beyond the few ulps of
/// rounding in t·t and in the root, far below any difference a planner threshold cares about.
const MARGIN: f64 = 1e-12;

/// Squares are used only for a positive t whose square is a normal number and finite: below,
/// t·t loses bits to underflow; above, it overflows (and a negative t's square says nothing).
fn squares_apply(t: f64, tt: f64) -> bool {
    t > 0.0 && tt.is_finite() && tt >= 1e-290
}

/// Whether x lies below tt (the square of the positive bound t), where the squares alone say
/// so: `Some(true)` below, `Some(false)` above, `None` within rounding of it or where squares do
/// not apply (NaN compares as neither, so it is left to the root).
#[inline]
fn below_by_squares(x: f64, t: f64, tt: f64) -> Option<bool> {
    if !squares_apply(t, tt) {
        return None;
    }
    if x < tt * (1.0 - MARGIN) {
        Some(true)
    } else if x > tt * (1.0 + MARGIN) {
        Some(false)
    } else {
        None
    }
}

/// `x.sqrt() <= t` for x ≥ 0 (NaN gives false, as the root does).
#[inline]
pub fn sqrt_le(x: f64, t: f64) -> bool {
    below_by_squares(x, t, t * t).unwrap_or_else(|| x.sqrt() <= t)
}

/// `x.sqrt() < t` for x ≥ 0 (NaN gives false, as the root does).
#[inline]
pub fn sqrt_lt(x: f64, t: f64) -> bool {
    below_by_squares(x, t, t * t).unwrap_or_else(|| x.sqrt() < t)
}

/// Whether `x.sqrt() > t` by far more than any rounding (a relative 5e-13 at least): true only
/// when the squares show it, false when they do not (not known, rather than no).
#[inline]
pub fn sqrt_well_above(x: f64, t: f64) -> bool {
    below_by_squares(x, t, t * t) == Some(false)
}

/// `x.sqrt() <= c * y.sqrt()` for x, y ≥ 0: a length against a multiple of another length.
#[inline]
pub fn sqrt_le_scaled(x: f64, c: f64, y: f64) -> bool {
    below_by_squares(x, c, c * c * y).unwrap_or_else(|| x.sqrt() <= c * y.sqrt())
}

/// Whether `x.sqrt() < best.sqrt()`, as the roots compare (equal roots are not nearer, so the
/// first of two points at the same rounded distance stays the nearest), by the squares where
/// they are far enough apart to decide.
#[inline]
pub fn nearer(x: f64, best: f64) -> bool {
    if x >= best {
        return false;
    }
    // Subnormal squares are too coarse for a relative margin: their roots decide.
    if best >= f64::MIN_POSITIVE && x < best * (1.0 - 1e-12) {
        return true;
    }
    x.sqrt() < best.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// Values at and next to t², where the squares must hand over to the root.
    fn near(tt: f64) -> [f64; 5] {
        let up = f64::from_bits(tt.to_bits() + 1);
        let down = f64::from_bits(tt.to_bits() - 1);
        [tt, up, down, tt * (1.0 + 2e-12), tt * (1.0 - 2e-12)]
    }

    #[test]
    fn squares_answer_what_the_root_answers() {
        let mut rng = Rng::new(7);
        let mut checked = 0;
        for _ in 0..20_000 {
            let t = 10f64.powf(rng.range(-160.0, 160.0));
            let x = (t * rng.range(0.5, 1.5)).powi(2);
            for x in near(t * t)
                .into_iter()
                .chain([x, 0.0, f64::INFINITY, f64::NAN])
            {
                assert_eq!(sqrt_le(x, t), x.sqrt() <= t, "{x} against {t}");
                assert_eq!(sqrt_lt(x, t), x.sqrt() < t, "{x} against {t}");
                checked += 1;
            }
        }
        for t in [
            0.0,
            -1.0,
            -1e-300,
            1e-300,
            f64::MIN_POSITIVE,
            1e200,
            f64::INFINITY,
            f64::NAN,
        ] {
            for x in [0.0, 1e-320, 1e-300, 1.0, 1e300, f64::INFINITY] {
                assert_eq!(sqrt_le(x, t), x.sqrt() <= t, "{x} against {t}");
                assert_eq!(sqrt_lt(x, t), x.sqrt() < t, "{x} against {t}");
            }
        }
        assert!(checked > 100_000);
        for _ in 0..20_000 {
            let t = 10f64.powf(rng.range(-140.0, 140.0));
            for x in near(t * t)
                .into_iter()
                .chain([(t * rng.range(0.9, 1.1)).powi(2)])
            {
                if sqrt_well_above(x, t) {
                    assert!(x.sqrt() > t * (1.0 + 4e-13), "{x} against {t}");
                }
            }
        }
        let c = 1e-9;
        for _ in 0..20_000 {
            let y = 10f64.powf(rng.range(-150.0, 150.0));
            let tt = c * c * y;
            for x in near(tt).into_iter().chain([0.0, tt * rng.range(0.0, 2.0)]) {
                let exact = x.sqrt() <= c * y.sqrt();
                assert_eq!(sqrt_le_scaled(x, c, y), exact, "{x} against {c}·√{y}");
            }
        }
    }

    #[test]
    fn nearer_orders_squares_as_their_roots() {
        let mut rng = Rng::new(3);
        for _ in 0..50_000 {
            let best = 10f64.powf(rng.range(-320.0, 300.0));
            let next = |x: f64, k: i64| f64::from_bits((x.to_bits() as i64 + k) as u64);
            let close = [next(best, -1), next(best, -3), best, best * (1.0 - 1.5e-12)];
            for x in close.into_iter().chain([best * rng.range(0.0, 2.0), 0.0]) {
                assert_eq!(
                    nearer(x, best),
                    x.sqrt() < best.sqrt(),
                    "{x} against {best}"
                );
            }
        }
        assert!(nearer(1.0, f64::INFINITY) && !nearer(f64::INFINITY, f64::INFINITY));
    }
}
