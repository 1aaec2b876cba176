//! u = 1 − φ = exp(v) held as a mantissa and a 32-bit exponent of two, for the CPU solve.
//!
//! Far from the goal u is far below f64's smallest number (v reaches −400 on the bench's 256²
//! maze, and u underflows at v ≈ −708), which is why the solve is written in log space. A wider
//! exponent holds the same values in u itself, where the 5-point mean and its over-relaxation are
//! sums and products: a neighbour's weight exp(vₙ − v) becomes the quotient uₙ / u, found with a
//! multiplication and a shift of exponents instead of a call to exp. [`Wide::from_log`] and
//! [`Wide::log`] convert from and to v, so a level is converted once in and once out; u here
//! carries about 16 significant digits at any depth, where v's f64 carries fewer the deeper it is.

use super::{OBSTACLE_LOG, UNREACHED_LOG};
use std::f64::consts::LN_2;

/// The exponent of u = 0 (an obstacle, or a cell the goal has not reached): so far below any
/// reached cell's that the quotient of the two is 0, and far enough from i32's limits that the
/// difference of two exponents never overflows.
const ZERO_EXPONENT: i32 = i32::MIN / 4;

/// The least exponent a reached cell's u is given: far enough above [`ZERO_EXPONENT`] that u = 0
/// stays 0 against it.
const DEEPEST_EXPONENT: i32 = ZERO_EXPONENT / 2;

/// u = mantissa × 2^exponent, the mantissa in [1, 2), or 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wide {
    mantissa: f64,
    exponent: i32,
}

impl Wide {
    /// u = 0: φ = 1.
    pub const ZERO: Wide = Wide {
        mantissa: 0.0,
        exponent: ZERO_EXPONENT,
    };

    /// u = 1: φ = 0, the goal's value and the largest any cell takes.
    pub const ONE: Wide = Wide {
        mantissa: 1.0,
        exponent: 0,
    };

    /// u = exp(v); 0 for a v at or below [`UNREACHED_LOG`]. A u below 2^[`DEEPEST_EXPONENT`]
    /// (v below about −1.9 × 10⁸; a one-cell corridor loses 1.3 of v a cell, so no grid within
    /// the solve's limits gets near it) is held there.
    pub fn from_log(v: f64) -> Wide {
        if v <= UNREACHED_LOG {
            return Wide::ZERO;
        }
        let whole = (v / LN_2).floor().max(f64::from(DEEPEST_EXPONENT));
        Wide::normalised((v - whole * LN_2).exp(), whole as i32)
    }

    /// v = ln u; [`OBSTACLE_LOG`] for u = 0.
    pub fn log(self) -> f64 {
        if self.is_zero() {
            return OBSTACLE_LOG;
        }
        self.mantissa.ln() + f64::from(self.exponent) * LN_2
    }

    pub fn is_zero(self) -> bool {
        self.mantissa == 0.0
    }

    /// `mantissa` × 2^`exponent` with the mantissa brought into [1, 2); `mantissa` positive and
    /// normal.
    fn normalised(mantissa: f64, exponent: i32) -> Wide {
        const EXPONENT_BITS: u64 = 0x7ff << 52;
        let bits = mantissa.to_bits();
        let own = ((bits & EXPONENT_BITS) >> 52) as i32 - 1023;
        Wide {
            mantissa: f64::from_bits(bits & !EXPONENT_BITS | 1023 << 52),
            exponent: exponent + own,
        }
    }

    /// u × `factor`, `factor` positive and normal.
    pub fn scaled(self, factor: f64) -> Wide {
        Wide::normalised(self.mantissa * factor, self.exponent)
    }

    /// u / `below`'s u as an f64, given 1 / `below`'s mantissa: 0 where the quotient would be
    /// below 2⁻¹⁰²², as it is whenever u is 0. `below` is not 0, and u is at most 2¹⁰²² times
    /// it.
    pub fn over(self, below: Wide, below_inverse: f64) -> f64 {
        self.mantissa * below_inverse * power_of_two(self.exponent - below.exponent)
    }

    /// How many powers of two u's exponent is above `other`'s.
    pub fn exponent_above(self, other: Wide) -> i32 {
        self.exponent - other.exponent
    }

    /// 1 / the mantissa, for [`Wide::over`].
    pub fn inverse_mantissa(self) -> f64 {
        1.0 / self.mantissa
    }

    /// The mean of four values, factored by the largest's power of two so nothing overflows or
    /// underflows but terms below 2⁻¹⁰²² of the largest.
    pub fn mean(values: [Wide; 4]) -> Wide {
        let top = values.iter().map(|w| w.exponent).max().unwrap_or(0);
        if values.iter().all(|w| w.is_zero()) {
            return Wide::ZERO;
        }
        let sum: f64 = values
            .iter()
            .map(|w| w.mantissa * power_of_two(w.exponent - top))
            .sum();
        Wide::normalised(0.25 * sum, top)
    }
}

/// 2^`n` for `n` ≤ 1023; 0 below −1022, where it would be subnormal.
fn power_of_two(n: i32) -> f64 {
    if n < -1022 {
        0.0
    } else {
        f64::from_bits(((n + 1023) as u64) << 52)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_log_comes_back_within_rounding_at_any_depth() {
        for v in [
            0.0, -1e-300, -0.3, -LN_2, -1.0, -707.9, -709.0, -5000.5, -1e7,
        ] {
            let back = Wide::from_log(v).log();
            assert!(
                (back - v).abs() <= 4.0 * f64::EPSILON * v.abs().max(1.0),
                "{v} {back}"
            );
        }
        assert_eq!(Wide::from_log(OBSTACLE_LOG), Wide::ZERO);
        assert_eq!(Wide::ZERO.log(), OBSTACLE_LOG);
        assert_eq!(Wide::from_log(0.0), Wide::ONE);
        assert_eq!(Wide::ONE.log(), 0.0);
        let deepest = Wide::from_log(0.25 * UNREACHED_LOG);
        assert!(!deepest.is_zero() && deepest.log().is_finite());
        assert_eq!(deepest.over(deepest, deepest.inverse_mantissa()), 1.0);
    }

    #[test]
    fn quotients_and_means_match_their_logs() {
        let (a, b) = (Wide::from_log(-1000.0), Wide::from_log(-1001.5));
        let quotient = b.over(a, a.inverse_mantissa());
        assert!((quotient.ln() + 1.5).abs() < 1e-12, "{quotient}");
        assert_eq!(Wide::ZERO.over(a, a.inverse_mantissa()), 0.0);
        let far = Wide::from_log(-1000.0 - 720.0);
        assert_eq!(far.over(a, a.inverse_mantissa()), 0.0);
        let mean = Wide::mean([a, b, Wide::ZERO, far]).log();
        let expected = -1000.0 + ((1.0 + (-1.5f64).exp()) / 4.0).ln();
        assert!((mean - expected).abs() < 1e-12, "{mean} {expected}");
        assert_eq!(Wide::mean([Wide::ZERO; 4]), Wide::ZERO);
    }
}
