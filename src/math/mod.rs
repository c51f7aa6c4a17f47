//! The numbers everything else is written over, a leaf of the crate: the
//! [`Real`] trait the reflection models are generic over (`f32`, `f64` and
//! the SIMD packets [`F32x8`], [`F64x4`]), the packet [`F32x16`] of shadow
//! rays, 3-vectors, the elementary functions the packets share bit for bit
//! with the scalars, the SIMD level chosen at run time ([`simd`]), unit
//! vectors of vectors of any length, the polynomial root finder, the affine
//! transforms of objects ([`transform`]) and the repeatable hash [`mix`].

mod direction;
mod elementary;
mod hash;
mod lanes;
mod real;
pub(crate) mod roots;
pub mod simd;
pub mod transform;
mod vector;

pub use direction::{length_any_size, normalize_any_length};
pub use hash::mix;
pub use lanes::{F32x8, F32x16, F64x4, M32x8, M64x4};
pub use real::{Real, Scalar};
pub use vector::Vector3;
