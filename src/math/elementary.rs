//! `exp`, `ln` and `atan2` in f32, written once over [`Real`] so that one
//! point (`f32`) and eight lanes ([`F32x8`]) give the same bits, at every
//! SIMD level and on every architecture: they use only +, −, ×, ÷,
//! comparisons, selects and exact bit operations, each correctly rounded by
//! IEEE 754, and never a fused multiply-add (which would round once where
//! a separate multiply and add round twice, and exists only on some CPUs).
//!
//! The range reductions, polynomials and constants are Cephes' (S. L.
//! Moshier), as Agner Fog's vector class library and the `wide` crate use
//! them; `real.rs` tests the accuracy against f64 (within 2 ulps).

use super::Real;
use super::lanes::{F32x8, M32x8};
use std::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, LOG2_E, PI, SQRT_2};

/// What the functions need of a number beyond [`Real`]: its IEEE 754 fields.
pub trait Ieee: Real {
    /// |self|: the sign bit cleared.
    fn abs(self) -> Self;
    /// The sign bit is set (also for −0 and a NaN with it).
    fn is_sign_negative(self) -> Self::Mask;
    /// (m, e) with self = m·2ᵉ and m in [½, 1), for a normal self > 0.
    fn frexp(self) -> (Self, Self);
    /// 2ⁿ for an integral n in [−126, 127].
    fn exp2i(self) -> Self;
}

/// 2²³: where f32's unit in the last place becomes 1.
const TWO_TO_23: f32 = 8_388_608.0;

impl Ieee for f32 {
    #[inline(always)]
    fn abs(self) -> f32 {
        f32::abs(self)
    }

    #[inline(always)]
    fn is_sign_negative(self) -> bool {
        f32::is_sign_negative(self)
    }

    #[inline(always)]
    fn frexp(self) -> (f32, f32) {
        let bits = self.to_bits();
        let fraction = f32::from_bits((bits & 0x007F_FFFF) | 0x3F00_0000);
        // The biased exponent as the low bits of 2²³ + it, then unbiased: exact.
        let biased = f32::from_bits(((bits >> 23) & 0xFF) | TWO_TO_23.to_bits());
        (fraction, biased - (TWO_TO_23 + 126.0))
    }

    #[inline(always)]
    fn exp2i(self) -> f32 {
        // n + 127 as the low bits of 2²³ + n + 127 (exact), moved into the exponent field.
        f32::from_bits((self + (TWO_TO_23 + 127.0)).to_bits() << 23)
    }
}

impl Ieee for F32x8 {
    #[inline(always)]
    fn abs(self) -> F32x8 {
        self.map(f32::abs)
    }

    #[inline(always)]
    fn is_sign_negative(self) -> M32x8 {
        M32x8::of(self, f32::is_sign_negative)
    }

    #[inline(always)]
    fn frexp(self) -> (F32x8, F32x8) {
        (self.map(|x| x.frexp().0), self.map(|x| x.frexp().1))
    }

    #[inline(always)]
    fn exp2i(self) -> F32x8 {
        self.map(Ieee::exp2i)
    }
}

/// c₀ + c₁x + c₂x² + … (N ≥ 1 coefficients, constants at every call), by
/// Horner's rule.
#[inline(always)]
fn polynomial<R: Real, const N: usize>(x: R, c: [f32; N]) -> R {
    (c.iter().rev().skip(1)).fold(R::splat(c[N - 1]), |sum, &c| sum * x + R::splat(c))
}

/// ln 2 = LN2_HI + LN2_LO, LN2_HI with 9 significant bits, so that n·LN2_HI
/// is exact for the n of the range reductions (|n| ≤ 150).
const LN2_HI: f32 = 0.693_359_4;
const LN2_LO: f32 = -2.121_944_4e-4;

/// eˣ: x = n ln 2 + r with |r| ≤ ½ ln 2, eʳ by its Taylor series to r⁷, and
/// 2ⁿ as two powers of two so that neither overflows nor is subnormal. 0
/// below −104, +∞ above 88.73, NaN for NaN.
#[inline(always)]
pub fn exp<R: Ieee>(x: R) -> R {
    let splat = R::splat;
    // Clamped where eˣ is 0 or +∞ in f32 anyway (a NaN becomes −104, restored below).
    let clamped = x.max(splat(-104.0)).min(splat(89.0));
    // n = round(x / ln 2), ties to even: adding 1.5·2²³ rounds to an integer.
    let magic = splat(1.5 * TWO_TO_23);
    let n = (clamped * splat(LOG2_E) + magic) - magic;
    let r = (clamped - n * splat(LN2_HI)) - n * splat(LN2_LO);
    let taylor = polynomial(
        r,
        [
            1.0 / 2.0,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
            1.0 / 5040.0,
        ],
    );
    let exp_m1 = taylor * (r * r) + r;
    // 2ⁿ = 2^inner · 2^outer with inner in [−126, 127].
    let zero = splat(0.0);
    let outer = R::select(
        n.gt(splat(127.0)),
        n - splat(127.0),
        R::select(n.lt(splat(-126.0)), n + splat(126.0), zero),
    );
    let inner = n - outer;
    let y = ((exp_m1 + splat(1.0)) * inner.exp2i()) * outer.exp2i();
    R::select(x.eq(x), y, x)
}

/// ln x: x = m·2ᵉ with m in [√½, √2), ln m by Cephes' polynomial in m − 1,
/// e ln 2 added in two parts. −∞ for ±0, NaN below 0 and for NaN, +∞ for
/// +∞; subnormal x is scaled into the normal range first.
#[inline(always)]
pub fn ln<R: Ieee>(x: R) -> R {
    let splat = R::splat;
    let subnormal = x.lt(splat(f32::MIN_POSITIVE));
    let scaled = R::select(subnormal, x * splat(33_554_432.0), x); // 2²⁵
    let (m, e) = scaled.frexp();
    let e = R::select(subnormal, e - splat(25.0), e);
    let upper = m.gt(splat(FRAC_1_SQRT_2));
    let f = R::select(upper, m, m + m) - splat(1.0);
    let e = R::select(upper, e, e - splat(1.0));
    let f2 = f * f;
    let tail = f2
        * f
        * polynomial(
            f,
            [
                0.333_333_3,
                -0.249_999_94,
                0.200_007_14,
                -0.166_680_57,
                0.142_493_23,
                -0.124_201_41,
                0.116_769_984,
                -0.115_146_1,
                0.070_376_836,
            ],
        );
    let y = ((tail + e * splat(LN2_LO)) + (f - f2 * splat(0.5))) + e * splat(LN2_HI);
    let zero = splat(0.0);
    let special = R::select(
        x.eq(zero),
        splat(f32::NEG_INFINITY),
        R::select(x.lt(zero), splat(f32::NAN), x),
    );
    R::select(x.gt(zero) & x.lt(splat(f32::INFINITY)), y, special)
}

/// atan2(y, x), the angle of (x, y) in [−π, π]: reduced to t = min/max of
/// |x|, |y| in [0, 1], then to [−(√2 − 1), √2 − 1] by atan t = π/4 +
/// atan((t − 1)/(t + 1)), and Cephes' polynomial; the octant restored from
/// the signs and the swap. atan2(±0, ±0) follows IEEE 754 (±0 or ±π).
#[inline(always)]
pub fn atan2<R: Ieee>(y: R, x: R) -> R {
    let splat = R::splat;
    let (x1, y1) = (x.abs(), y.abs());
    let swap = y1.gt(x1);
    let infinite = splat(f32::INFINITY);
    // Both infinite: the angle of (±1, ±1).
    let both_infinite = x1.eq(infinite) & y1.eq(infinite);
    let one = splat(1.0);
    let numerator = R::select(both_infinite, one, R::select(swap, x1, y1));
    let denominator = R::select(both_infinite, one, R::select(swap, y1, x1));
    // 0/0 for x = y = 0 gives NaN, replaced below.
    let t = numerator / denominator;
    let upper = t.ge(splat(SQRT_2 - 1.0));
    let z = R::select(upper, t - one, t) / R::select(upper, t + one, one);
    let z2 = z * z;
    let series = polynomial(
        z2,
        [-0.333_329_5, 0.199_777_11, -0.138_776_85, 0.080_537_446],
    );
    let zero = splat(0.0);
    let first_octant = (series * (z2 * z) + z) + R::select(upper, splat(FRAC_PI_4), zero);
    let angle = R::select(swap, splat(FRAC_PI_2) - first_octant, first_octant);
    let angle = R::select(x.eq(zero) & y.eq(zero), zero, angle);
    let angle = R::select(x.is_sign_negative(), splat(PI) - angle, angle);
    R::select(y.is_sign_negative(), -angle, angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |a − b| in units of f32's spacing at b (at least the smallest
    /// subnormal, so that results near 0 are compared absolutely).
    fn ulps(a: f32, b: f64) -> f64 {
        let spacing = (b.abs() * f64::from(f32::EPSILON)).max(f64::from(f32::from_bits(1)));
        (f64::from(a) - b).abs() / spacing
    }

    #[test]
    fn exp_is_within_2_ulps_over_its_whole_range() {
        for i in 0..=20_000 {
            let x = -104.0 + i as f32 * (193.0 / 20_000.0); // [−104, 89]
            let expected = f64::from(x).exp();
            if expected > f64::from(f32::MAX) {
                assert_eq!(exp(x), f32::INFINITY, "exp({x})");
            } else {
                assert!(ulps(exp(x), expected) <= 2.0, "exp({x}) = {}", exp(x));
            }
        }
        assert_eq!(exp(0f32), 1.0);
        assert_eq!(exp(-200f32), 0.0);
        assert_eq!(exp(f32::NEG_INFINITY), 0.0);
        assert_eq!(exp(f32::INFINITY), f32::INFINITY);
        assert!(exp(f32::NAN).is_nan());
    }

    #[test]
    fn ln_is_within_2_ulps_from_subnormals_to_the_largest_float() {
        // 1.07 apart (in f64, so that the smallest subnormals move on too).
        let mut x = f64::from(f32::from_bits(1));
        while x < f64::from(f32::MAX) {
            let x32 = x as f32;
            assert!(
                ulps(ln(x32), f64::from(x32).ln()) <= 2.0,
                "ln({x32}) = {}",
                ln(x32)
            );
            x *= 1.07;
        }
        assert_eq!(ln(1f32), 0.0);
        assert_eq!(ln(0f32), f32::NEG_INFINITY);
        assert_eq!(ln(-0f32), f32::NEG_INFINITY);
        assert_eq!(ln(f32::INFINITY), f32::INFINITY);
        assert!(ln(-1f32).is_nan() && ln(f32::NEG_INFINITY).is_nan() && ln(f32::NAN).is_nan());
    }

    #[test]
    fn atan2_is_within_2_ulps_in_every_octant_and_exact_at_the_axes() {
        for i in 0..720 {
            let angle = (f64::from(i) + 0.3) * std::f64::consts::PI / 360.0 - std::f64::consts::PI;
            for radius in [1e-30, 0.7, 3e20] {
                let (y, x) = ((radius * angle.sin()) as f32, (radius * angle.cos()) as f32);
                let expected = f64::from(y).atan2(f64::from(x));
                assert!(ulps(atan2(y, x), expected) <= 2.0, "atan2({y}, {x})");
            }
        }
        for (y, x) in [
            (0f32, 1f32),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (f32::INFINITY, f32::INFINITY),
            (f32::NEG_INFINITY, f32::NEG_INFINITY),
            (1.0, f32::NEG_INFINITY),
        ] {
            assert_eq!(
                atan2(y, x).to_bits(),
                y.atan2(x).to_bits(),
                "atan2({y}, {x})"
            );
        }
        assert!(atan2(f32::NAN, 1.0).is_nan() && atan2(1.0, f32::NAN).is_nan());
    }

    #[test]
    fn lanes_give_the_bits_of_one_point() {
        let xs = [-103.9f32, -0.0, 1e-40, 0.3, 1.0, 7.7, 88.7, f32::NAN];
        let ys = [2.0f32, -0.0, 1e-40, -0.3, 0.0, -7.7, 1e30, 1.0];
        let (lanes, other) = (F32x8::new(xs), F32x8::new(ys));
        let (e, l, a) = (exp(lanes).0, ln(lanes).0, atan2(lanes, other).0);
        for i in 0..8 {
            assert_eq!(e[i].to_bits(), exp(xs[i]).to_bits());
            assert_eq!(l[i].to_bits(), ln(xs[i]).to_bits());
            assert_eq!(a[i].to_bits(), atan2(xs[i], ys[i]).to_bits());
        }
    }
}
