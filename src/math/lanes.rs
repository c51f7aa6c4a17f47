//! SIMD packets as plain arrays: [`F32x8`] (eight shading points, the packet
//! kernel's), [`F32x16`] (sixteen shadow rays walking a tree) and [`F64x4`]
//! (four ray–sphere solutions).
//!
//! Every operation is the same IEEE 754 operation lane by lane, written as a
//! loop over the array. The compiler turns those loops into the widest
//! vector instructions the function it is inlined into may use: SSE2 in a
//! portable x86-64 build, AVX2 or AVX-512 inside [`crate::math::simd::Level::run`]
//! (the packet kernel's rows), NEON on aarch64. Only the instruction width
//! changes with the level, never a result: there is no fused multiply-add
//! (Rust never contracts `a * b + c`), and `exp`, `ln` and `atan2` are this
//! crate's own, built from these operations ([`super::elementary`]).
//!
//! Everything is `#[inline(always)]` so that it is compiled at the level of
//! the kernel that uses it rather than once at the build's baseline.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// The lane-by-lane operations of a packet type of `$n` lanes of `$t`, with
/// its mask type `$mask`.
macro_rules! packet {
    ($(#[$doc:meta])* $name:ident, $mask:ident, $t:ty, $bits:ty, $n:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[repr(C, align(32))]
        pub struct $name(pub [$t; $n]);

        /// One flag per lane of a
        #[doc = concat!("[`", stringify!($name), "`]")]
        /// comparison: all bits set or none, as SIMD compares give them, so
        /// that a select is three bitwise operations.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $mask([$bits; $n]);

        impl $name {
            /// 0 in every lane.
            pub const ZERO: $name = $name([0.0; $n]);
            /// 1 in every lane.
            pub const ONE: $name = $name([1.0; $n]);

            /// The lanes `lanes`.
            #[inline(always)]
            pub fn new(lanes: [$t; $n]) -> $name {
                $name(lanes)
            }

            /// `x` in every lane.
            #[inline(always)]
            pub fn splat(x: $t) -> $name {
                $name([x; $n])
            }

            /// The lanes.
            #[inline(always)]
            pub fn to_array(self) -> [$t; $n] {
                self.0
            }

            /// `f` of every lane.
            #[inline(always)]
            pub fn map(self, f: impl Fn($t) -> $t) -> $name {
                let mut out = self.0;
                for lane in &mut out {
                    *lane = f(*lane);
                }
                $name(out)
            }

            /// `f` of every pair of lanes.
            #[inline(always)]
            pub fn zip(self, other: $name, f: impl Fn($t, $t) -> $t) -> $name {
                let mut out = self.0;
                for (lane, other) in out.iter_mut().zip(other.0) {
                    *lane = f(*lane, other);
                }
                $name(out)
            }

            /// `test` of every pair of lanes.
            #[inline(always)]
            pub fn compare(self, other: $name, test: impl Fn($t, $t) -> bool) -> $mask {
                let mut out = [0; $n];
                for i in 0..$n {
                    out[i] = <$mask>::flag(test(self.0[i], other.0[i]));
                }
                $mask(out)
            }

            /// `then` where `mask` is set, `otherwise` elsewhere.
            #[inline(always)]
            pub fn select(mask: $mask, then: $name, otherwise: $name) -> $name {
                let mut out = otherwise.0;
                for i in 0..$n {
                    let (then, otherwise) = (then.0[i].to_bits(), otherwise.0[i].to_bits());
                    out[i] = <$t>::from_bits((mask.0[i] & then) | (!mask.0[i] & otherwise));
                }
                $name(out)
            }
        }

        impl $mask {
            /// The lane of a flag.
            #[inline(always)]
            fn flag(set: bool) -> $bits {
                if set { <$bits>::MAX } else { 0 }
            }

            /// `test` of every lane of `x`.
            #[inline(always)]
            pub fn of(x: $name, test: impl Fn($t) -> bool) -> $mask {
                let mut out = [0; $n];
                for i in 0..$n {
                    out[i] = <$mask>::flag(test(x.0[i]));
                }
                $mask(out)
            }

            /// The flags.
            #[inline(always)]
            pub fn to_array(self) -> [bool; $n] {
                self.0.map(|lane| lane != 0)
            }

            /// Every lane is set.
            #[inline(always)]
            pub fn all(self) -> bool {
                self.0.iter().fold(true, |all, &lane| all & (lane != 0))
            }

            /// Some lane is set.
            #[inline(always)]
            pub fn any(self) -> bool {
                self.0.iter().fold(false, |any, &lane| any | (lane != 0))
            }

            /// The flags as bits, lane i in bit i.
            #[inline(always)]
            pub fn bits(self) -> u32 {
                let mut bits = 0;
                for i in 0..$n {
                    bits |= u32::from(self.0[i] != 0) << i;
                }
                bits
            }

            /// `f` of every pair of lanes.
            #[inline(always)]
            fn zip(self, other: $mask, f: impl Fn($bits, $bits) -> $bits) -> $mask {
                let mut out = self.0;
                for i in 0..$n {
                    out[i] = f(self.0[i], other.0[i]);
                }
                $mask(out)
            }
        }

        impl BitAnd for $mask {
            type Output = $mask;
            #[inline(always)]
            fn bitand(self, other: $mask) -> $mask {
                self.zip(other, |a, b| a & b)
            }
        }

        impl BitOr for $mask {
            type Output = $mask;
            #[inline(always)]
            fn bitor(self, other: $mask) -> $mask {
                self.zip(other, |a, b| a | b)
            }
        }

        impl Not for $mask {
            type Output = $mask;
            #[inline(always)]
            fn not(self) -> $mask {
                self.zip(self, |a, _| !a)
            }
        }

        packet!(@binary $name, Add, add, +);
        packet!(@binary $name, Sub, sub, -);
        packet!(@binary $name, Mul, mul, *);
        packet!(@binary $name, Div, div, /);

        impl Neg for $name {
            type Output = $name;
            #[inline(always)]
            fn neg(self) -> $name {
                self.map(|x| -x)
            }
        }
    };
    (@binary $name:ident, $trait:ident, $method:ident, $op:tt) => {
        impl $trait for $name {
            type Output = $name;
            #[inline(always)]
            fn $method(self, other: $name) -> $name {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}

packet!(
    /// Eight f32 lanes: eight shading points of the packet kernel.
    F32x8,
    M32x8,
    f32,
    u32,
    8
);

packet!(
    /// Sixteen f32 lanes: sixteen shadow rays walking a tree together.
    F32x16,
    M32x16,
    f32,
    u32,
    16
);

packet!(
    /// Four f64 lanes: four rays' sphere roots in the packet kernel.
    F64x4,
    M64x4,
    f64,
    u64,
    4
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_are_lane_by_lane() {
        let a = F32x8::new([1.0, -2.0, 3.5, 0.0, -0.0, 1e30, f32::NAN, 7.0]);
        let b = F32x8::splat(3.0);
        let sum = (a + b).to_array();
        let quotient = (a / b).to_array();
        for i in 0..8 {
            assert_eq!(sum[i].to_bits(), (a.0[i] + 3.0).to_bits());
            assert_eq!(quotient[i].to_bits(), (a.0[i] / 3.0).to_bits());
        }
        let positive = a.compare(F32x8::ZERO, |x, y| x > y);
        assert_eq!(
            positive.to_array(),
            [true, false, true, false, false, true, false, true]
        );
        assert!(positive.any() && !positive.all() && (!positive | positive).all());
        assert!(!(positive & !positive).any());
        assert_eq!(positive.bits(), 0b1010_0101);
        let picked = F32x8::select(positive, a, b).to_array();
        assert_eq!(picked, [1.0, 3.0, 3.5, 3.0, 3.0, 1e30, 3.0, 7.0]);
    }
}
