//! The number types the models are written over, so that each formula is
//! written once and serves three renderers: `f32` (one shading point: the
//! general kernel, `eval`, `lobe`), `f64` (the accuracy reference of `hilight
//! tradeoff`) and [`F32x8`] (eight shading points in SIMD lanes: the packet
//! kernel), and [`F64x4`] for the packet kernel's sphere roots.
//!
//! A comparison gives a [`Real::Mask`] (`bool` for one point, a lane mask for
//! eight) and branches become [`Real::select`] or [`Real::when`], which runs
//! a branch only if some lane takes it.
//!
//! `f32` and `F32x8` share one `exp`, `ln` and `atan2` ([`super::elementary`]),
//! which give the same bits in one point and in eight lanes, at every SIMD
//! level: a pixel is the same whichever kernel shaded it, on whichever CPU.
//! `f64` and `F64x4` use the standard library's.

use super::elementary;
use super::lanes::{F32x8, F64x4, M32x8, M64x4};
use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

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
    /// lane takes (for one point: an `if`). Each branch is called from one
    /// place, so that the compiler inlines it (into a SIMD level's clone of
    /// the packet kernel: see [`crate::math::simd::Level::run`]).
    #[inline(always)]
    fn when(
        mask: Self::Mask,
        then: impl FnOnce() -> Self,
        otherwise: impl FnOnce() -> Self,
    ) -> Self {
        let (all, any) = (Self::all(mask), Self::any(mask));
        // A branch no lane takes is not run; its value is never used.
        let then = if any { then() } else { Self::splat(0.0) };
        let otherwise = if all { Self::splat(0.0) } else { otherwise() };
        if all {
            then
        } else if any {
            Self::select(mask, then, otherwise)
        } else {
            otherwise
        }
    }

    /// ln(1 + x), exact for small x where 1 + x rounds: ln(u)·x/(u − 1)
    /// with u = 1 + x, whose rounding errors cancel (Goldberg 1991, thm. 4).
    #[inline(always)]
    fn ln_1p(self) -> Self {
        let u = Self::splat(1.0) + self;
        let rounded = u - Self::splat(1.0);
        Self::when(
            rounded.eq(Self::splat(0.0)),
            #[inline(always)]
            || self,
            #[inline(always)]
            || u.ln() * (self / rounded),
        )
    }

    /// selfᵖ for self > 0, as exp(p·ln self).
    #[inline(always)]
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
    #[inline(always)]
    fn to_f32(self) -> f32 {
        self
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn to_f32(self) -> f32 {
        self as f32
    }
}

/// The one-number trait methods: comparisons as `bool`, `sqrt`, `min`,
/// `max` and `signum` the standard library's, and the rest given.
macro_rules! scalar {
    ($t:ty, { $($functions:item)* }) => {
        impl Real for $t {
            type Mask = bool;
            #[inline(always)]
            fn splat(x: f32) -> $t {
                <$t>::from(x)
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn signum(self) -> $t {
                <$t>::signum(self)
            }
            #[inline(always)]
            fn min(self, other: $t) -> $t {
                <$t>::min(self, other)
            }
            #[inline(always)]
            fn max(self, other: $t) -> $t {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn lt(self, other: $t) -> bool {
                self < other
            }
            #[inline(always)]
            fn le(self, other: $t) -> bool {
                self <= other
            }
            #[inline(always)]
            fn gt(self, other: $t) -> bool {
                self > other
            }
            #[inline(always)]
            fn ge(self, other: $t) -> bool {
                self >= other
            }
            #[inline(always)]
            fn eq(self, other: $t) -> bool {
                self == other
            }
            #[inline(always)]
            fn select(mask: bool, then: $t, otherwise: $t) -> $t {
                if mask { then } else { otherwise }
            }
            #[inline(always)]
            fn all(mask: bool) -> bool {
                mask
            }
            #[inline(always)]
            fn any(mask: bool) -> bool {
                mask
            }
            $($functions)*
        }
    };
}

scalar!(f32, {
    #[inline(always)]
    fn exp(self) -> f32 {
        elementary::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> f32 {
        elementary::ln(self)
    }
    #[inline(always)]
    fn atan2(self, x: f32) -> f32 {
        elementary::atan2(self, x)
    }
});

scalar!(f64, {
    #[inline(always)]
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
    /// The standard library's, correctly rounded to within an ulp.
    #[inline(always)]
    fn ln_1p(self) -> f64 {
        f64::ln_1p(self)
    }
    /// The standard library's.
    #[inline(always)]
    fn powf(self, p: f64) -> f64 {
        f64::powf(self, p)
    }
});

/// The SIMD packets' trait methods, lane by lane; `exp`, `ln` and `atan2`
/// given.
macro_rules! lanes {
    ($t:ty, $mask:ty, $scalar:ty, { $($functions:item)* }) => {
        impl Real for $t {
            type Mask = $mask;
            #[inline(always)]
            fn splat(x: f32) -> $t {
                <$t>::splat(<$scalar>::from(x))
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                self.map(<$scalar>::sqrt)
            }
            #[inline(always)]
            fn signum(self) -> $t {
                self.map(|x| if x.is_sign_negative() { -1.0 } else { 1.0 })
            }
            #[inline(always)]
            fn min(self, other: $t) -> $t {
                self.zip(other, <$scalar>::min)
            }
            #[inline(always)]
            fn max(self, other: $t) -> $t {
                self.zip(other, <$scalar>::max)
            }
            #[inline(always)]
            fn lt(self, other: $t) -> $mask {
                self.compare(other, |a, b| a < b)
            }
            #[inline(always)]
            fn le(self, other: $t) -> $mask {
                self.compare(other, |a, b| a <= b)
            }
            #[inline(always)]
            fn gt(self, other: $t) -> $mask {
                self.compare(other, |a, b| a > b)
            }
            #[inline(always)]
            fn ge(self, other: $t) -> $mask {
                self.compare(other, |a, b| a >= b)
            }
            #[inline(always)]
            fn eq(self, other: $t) -> $mask {
                self.compare(other, |a, b| a == b)
            }
            #[inline(always)]
            fn select(mask: $mask, then: $t, otherwise: $t) -> $t {
                <$t>::select(mask, then, otherwise)
            }
            #[inline(always)]
            fn all(mask: $mask) -> bool {
                mask.all()
            }
            #[inline(always)]
            fn any(mask: $mask) -> bool {
                mask.any()
            }
            $($functions)*
        }
    };
}

lanes!(F32x8, M32x8, f32, {
    #[inline(always)]
    fn exp(self) -> F32x8 {
        elementary::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> F32x8 {
        elementary::ln(self)
    }
    #[inline(always)]
    fn atan2(self, x: F32x8) -> F32x8 {
        elementary::atan2(self, x)
    }
});

lanes!(F64x4, M64x4, f64, {
    #[inline(always)]
    fn exp(self) -> F64x4 {
        self.map(f64::exp)
    }
    #[inline(always)]
    fn ln(self) -> F64x4 {
        self.map(f64::ln)
    }
    #[inline(always)]
    fn atan2(self, x: F64x4) -> F64x4 {
        self.zip(x, f64::atan2)
    }
});

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_point_and_eight_lanes_agree_to_the_bit() {
        let xs = [1e-30f32, 1e-8, 0.1, 0.5, 0.999_999, 1.0, 3.7, 80.0];
        let packet = F32x8::new(xs);
        let lanes = |f: fn(F32x8) -> F32x8| f(packet).to_array();
        for (i, &x) in xs.iter().enumerate() {
            assert_eq!(lanes(Real::exp)[i].to_bits(), Real::exp(x).to_bits());
            assert_eq!(lanes(Real::ln)[i].to_bits(), Real::ln(x).to_bits());
            let neg = |v: F32x8| Real::ln_1p(-v * F32x8::splat(0.5));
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
        let lanes = Real::signum(F64x4::new(xs)).to_array();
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
        let mixed = F32x8::new([0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
        let mask = Real::gt(mixed, F32x8::splat(0.5));
        let picked = F32x8::when(mask, || F32x8::splat(7.0), || F32x8::splat(9.0));
        assert_eq!(picked.to_array(), [9.0, 7.0, 9.0, 7.0, 9.0, 7.0, 9.0, 7.0]);
    }
}
