//! The number types the models are written over, so that each formula is
//! written once and serves three renderers: `f32` (one shading point: the
//! general kernel, `eval`, `lobe`), `f64` (the accuracy reference of `hilight
//! tradeoff`) and `f32x8` (eight shading points in SIMD lanes: the packet
//! kernel).
//!
//! A comparison gives a [`Real::Mask`] (`bool` for one point, a lane mask for
//! eight) and branches become [`Real::select`] or [`Real::when`], which runs
//! a branch only if some lane takes it.
//!
//! `f32` takes `exp`, `ln` and `atan2` from the `wide` crate's lanes (its
//! lane 0), as `f32x8` does: the two agree to the bit, so a pixel is the same
//! whichever kernel shaded it. `f64` uses the standard library throughout.

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};
use wide::{f32x8, f64x4};

/// A floating-point number, or a packet of them in SIMD lanes.
pub trait Real:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: one flag per lane.
    type Mask: Copy
        + Debug
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// `x` in every lane.
    fn splat(x: f32) -> Self;
    /// √x (correctly rounded, IEEE 754).
    fn sqrt(self) -> Self;
    /// eˣ.
    fn exp(self) -> Self;
    /// ln x.
    fn ln(self) -> Self;
    /// atan2(self, x): the angle of (x, self), in (−π, π].
    fn atan2(self, x: Self) -> Self;
    /// ±1 by the sign bit (so −1 for −0).
    fn signum(self) -> Self;
    /// The lesser of the two (the other where one is NaN).
    fn min(self, other: Self) -> Self;
    /// The greater of the two (the other where one is NaN).
    fn max(self, other: Self) -> Self;
    /// self < other.
    fn lt(self, other: Self) -> Self::Mask;
    /// self ≤ other.
    fn le(self, other: Self) -> Self::Mask;
    /// self > other.
    fn gt(self, other: Self) -> Self::Mask;
    /// self ≥ other.
    fn ge(self, other: Self) -> Self::Mask;
    /// self = other.
    fn eq(self, other: Self) -> Self::Mask;
    /// `then` where `mask` is set, `otherwise` elsewhere.
    fn select(mask: Self::Mask, then: Self, otherwise: Self) -> Self;
    /// Every lane of `mask` is set.
    fn all(mask: Self::Mask) -> bool;
    /// Some lane of `mask` is set.
    fn any(mask: Self::Mask) -> bool;

    /// [`Real::select`] of the two branches, running only the branches some
    /// lane takes (for one point: an `if`).
    #[inline]
    fn when(
        mask: Self::Mask,
        then: impl FnOnce() -> Self,
        otherwise: impl FnOnce() -> Self,
    ) -> Self {
        if Self::all(mask) {
            then()
        } else if !Self::any(mask) {
            otherwise()
        } else {
            Self::select(mask, then(), otherwise())
        }
    }

    /// ln(1 + x), exact for small x where 1 + x rounds: ln(u)·x/(u − 1)
    /// with u = 1 + x, whose rounding errors cancel (Goldberg 1991, thm. 4).
    #[inline]
    fn ln_1p(self) -> Self {
        let u = Self::splat(1.0) + self;
        let rounded = u - Self::splat(1.0);
        Self::when(
            rounded.eq(Self::splat(0.0)),
            || self,
            || u.ln() * (self / rounded),
        )
    }

    /// selfᵖ for self > 0, as exp(p·ln self).
    #[inline]
    fn powf(self, p: Self) -> Self {
        (p * self.ln()).exp()
    }
}

/// One number (not a packet): what a renderer converts back to f32 for its
/// framebuffers.
pub trait Scalar: Real<Mask = bool> {
    /// The nearest f32.
    fn to_f32(self) -> f32;
}

impl Scalar for f32 {
    #[inline]
    fn to_f32(self) -> f32 {
        self
    }
}

impl Scalar for f64 {
    #[inline]
    fn to_f32(self) -> f32 {
        self as f32
    }
}

/// Lane 0 of `f` applied to `x` in every lane: see the module doc.
#[inline]
fn lane(x: f32, f: impl FnOnce(f32x8) -> f32x8) -> f32 {
    f(f32x8::splat(x)).to_array()[0]
}

/// The one-number trait methods: comparisons as `bool`, `sqrt`, `min`,
/// `max` and `signum` the standard library's, and the rest given.
macro_rules! scalar {
    ($t:ty, { $($functions:item)* }) => {
        impl Real for $t {
            type Mask = bool;
            #[inline]
            fn splat(x: f32) -> $t {
                <$t>::from(x)
            }
            #[inline]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline]
            fn signum(self) -> $t {
                <$t>::signum(self)
            }
            #[inline]
            fn min(self, other: $t) -> $t {
                <$t>::min(self, other)
            }
            #[inline]
            fn max(self, other: $t) -> $t {
                <$t>::max(self, other)
            }
            #[inline]
            fn lt(self, other: $t) -> bool {
                self < other
            }
            #[inline]
            fn le(self, other: $t) -> bool {
                self <= other
            }
            #[inline]
            fn gt(self, other: $t) -> bool {
                self > other
            }
            #[inline]
            fn ge(self, other: $t) -> bool {
                self >= other
            }
            #[inline]
            fn eq(self, other: $t) -> bool {
                self == other
            }
            #[inline]
            fn select(mask: bool, then: $t, otherwise: $t) -> $t {
                if mask { then } else { otherwise }
            }
            #[inline]
            fn all(mask: bool) -> bool {
                mask
            }
            #[inline]
            fn any(mask: bool) -> bool {
                mask
            }
            $($functions)*
        }
    };
}

scalar!(f32, {
    #[inline]
    fn exp(self) -> f32 {
        lane(self, f32x8::exp)
    }
    #[inline]
    fn ln(self) -> f32 {
        lane(self, f32x8::ln)
    }
    #[inline]
    fn atan2(self, x: f32) -> f32 {
        lane(self, |y| y.atan2(f32x8::splat(x)))
    }
});

scalar!(f64, {
    #[inline]
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    #[inline]
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
    /// The standard library's, correctly rounded to within an ulp.
    #[inline]
    fn ln_1p(self) -> f64 {
        f64::ln_1p(self)
    }
    /// The standard library's.
    #[inline]
    fn powf(self, p: f64) -> f64 {
        f64::powf(self, p)
    }
});

/// The SIMD packets' trait methods, which are `wide`'s own.
macro_rules! lanes {
    ($t:ty, $scalar:ty) => {
        impl Real for $t {
            type Mask = $t;
            #[inline]
            fn splat(x: f32) -> $t {
                <$t>::splat(<$scalar>::from(x))
            }
            #[inline]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline]
            fn exp(self) -> $t {
                <$t>::exp(self)
            }
            #[inline]
            fn ln(self) -> $t {
                <$t>::ln(self)
            }
            #[inline]
            fn atan2(self, x: $t) -> $t {
                <$t>::atan2(self, x)
            }
            #[inline]
            fn signum(self) -> $t {
                let one = <$t>::ONE;
                self.is_sign_negative().select(-one, one)
            }
            #[inline]
            fn min(self, other: $t) -> $t {
                <$t>::min(self, other)
            }
            #[inline]
            fn max(self, other: $t) -> $t {
                <$t>::max(self, other)
            }
            #[inline]
            fn lt(self, other: $t) -> $t {
                self.simd_lt(other)
            }
            #[inline]
            fn le(self, other: $t) -> $t {
                self.simd_le(other)
            }
            #[inline]
            fn gt(self, other: $t) -> $t {
                self.simd_gt(other)
            }
            #[inline]
            fn ge(self, other: $t) -> $t {
                self.simd_ge(other)
            }
            #[inline]
            fn eq(self, other: $t) -> $t {
                self.simd_eq(other)
            }
            #[inline]
            fn select(mask: $t, then: $t, otherwise: $t) -> $t {
                mask.select(then, otherwise)
            }
            #[inline]
            fn all(mask: $t) -> bool {
                mask.all()
            }
            #[inline]
            fn any(mask: $t) -> bool {
                mask.any()
            }
        }
    };
}

lanes!(f32x8, f32);
lanes!(f64x4, f64);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_point_and_eight_lanes_agree_to_the_bit() {
        let xs = [1e-30f32, 1e-8, 0.1, 0.5, 0.999_999, 1.0, 3.7, 80.0];
        let packet = f32x8::new(xs);
        let lanes = |f: fn(f32x8) -> f32x8| f(packet).to_array();
        for (i, &x) in xs.iter().enumerate() {
            assert_eq!(lanes(Real::exp)[i].to_bits(), Real::exp(x).to_bits());
            assert_eq!(lanes(Real::ln)[i].to_bits(), Real::ln(x).to_bits());
            let neg = |v: f32x8| Real::ln_1p(-v * f32x8::splat(0.5));
            assert_eq!(
                neg(packet).to_array()[i].to_bits(),
                Real::ln_1p(-0.5 * x).to_bits()
            );
        }
    }

    #[test]
    fn functions_match_f64_to_a_few_ulps() {
        for i in 1..2000 {
            let x = i as f32 / 1000.0 - 1.0; // (−1, 1)
            if x == 0.0 {
                continue; // ln_1p(0) = 0 exactly: tiny_arguments_keep_their_digits
            }
            let ulps = |a: f32, b: f64| ((f64::from(a) - b) / b).abs() / f64::from(f32::EPSILON);
            assert!(
                ulps(Real::ln_1p(x), f64::from(x).ln_1p()) <= 4.0,
                "ln_1p({x})"
            );
            assert!(
                ulps(Real::exp(4.0 * x), f64::from(4.0 * x).exp()) <= 2.0,
                "exp({x})"
            );
            if x > 0.0 {
                assert!(
                    ulps(Real::ln(1.0 + x), f64::from(1.0 + x).ln()) <= 2.0,
                    "ln({x})"
                );
                let expected = f64::from(x).powf(7.5);
                // exp(p·ln x) carries ln's rounding times |p·ln x|.
                let bound = 2.0 + 2.0 * expected.ln().abs();
                assert!(ulps(Real::powf(x, 7.5), expected) <= bound, "powf({x})");
            }
        }
    }

    #[test]
    fn signum_follows_the_sign_bit_in_every_type() {
        let xs = [-2.5f64, -0.0, 0.0, 1e-300];
        let lanes = f64x4::new(xs).signum().to_array();
        for (x, lane) in xs.into_iter().zip(lanes) {
            assert_eq!(lane, x.signum());
            assert_eq!(Real::signum(x as f32), (x as f32).signum());
        }
    }

    #[test]
    fn tiny_arguments_keep_their_digits() {
        assert_eq!(Real::ln_1p(-1e-30f32), -1e-30);
        assert_eq!(Real::ln_1p(0f32), 0.0);
        assert_eq!(Real::ln_1p(-1f32), f32::NEG_INFINITY);
    }

    #[test]
    fn when_runs_only_the_branches_taken() {
        let ran = std::cell::Cell::new(0);
        let count = |v: f32| {
            ran.set(ran.get() + 1);
            v
        };
        assert_eq!(f32::when(true, || count(1.0), || count(2.0)), 1.0);
        assert_eq!(ran.get(), 1);
        let mixed = f32x8::new([0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
        let mask = mixed.simd_gt(f32x8::splat(0.5));
        let picked = f32x8::when(mask, || f32x8::splat(7.0), || f32x8::splat(9.0));
        assert_eq!(picked.to_array(), [9.0, 7.0, 9.0, 7.0, 9.0, 7.0, 9.0, 7.0]);
    }
}
