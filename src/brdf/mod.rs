//! The reflection models of Blinn 1977, as small pure functions.
//!
//! Everything here works on the cosines and sines of the angles between the
//! unit vectors N (surface normal), L (towards the light), E (towards the eye)
//! and H = normalize(L + E), collected once per shading point in
//! [`Geometry`]. Nothing in this module knows about scenes, rays or files.
//!
//! The renderer works in f32. Where a textbook formula loses its digits in
//! f32 (near the peak of a very shiny highlight, cos α is within one rounding
//! step of 1), the functions use an equivalent stable form, named in their
//! doc comments: sin²α is taken from |N×H|², 1 − R·E from |R − E|²/2, and
//! powers near 1 as exp(c·ln_1p(−x)).
//!
//! The paper numbers no equations; the numbers cited here, as "(10a)", are
//! those of `docs/models.md`, which gives each formula with the section and
//! figure of the paper it comes from.

mod blinn_phong;
mod combine;
mod distribution;
mod dot_products;
mod footprint;
mod fresnel;
mod geometrical_attenuation;
mod lambert;
pub mod lobe;
mod lobe_terms;
mod material;
mod model;
mod phong;
mod shininess;
mod torrance_sparrow;

pub use blinn_phong::{blinn_phong, blinn_phong_with};
pub use combine::{Shader, intensity};
pub use distribution::{
    C3_FLOOR, Distribution, Facets, gaussian, gaussian_with, phong_distribution,
    phong_distribution_with, textured_c3, trowbridge_reitz, trowbridge_reitz_textured,
};
pub use dot_products::{Geometry, GeometryError, HalfVector};
pub use footprint::{
    KERNEL_ROUGHNESS_MAX, LobeParameter, Widened, filtered_specular, widen, widened_distribution,
};
pub use fresnel::{
    Fresnel, FresnelKind, fresnel_dielectric, fresnel_schlick, normal_incidence_reflectance,
};
pub use geometrical_attenuation::{attenuation, attenuation_over_n_dot_e};
pub use lambert::lambert;
pub use lobe_terms::{LobeTerms, TermsUsed, alpha, ln_cos_alpha, ln_r_dot_e};
pub use material::{Material, PRESETS};
pub use model::{ModelKind, ModelSpec, SpecularLobe, SpecularTerms};
pub use phong::{phong, phong_with};
pub use shininess::{
    C3_WITH_HALF_FALLOFF, ParameterError, Shininess, beta_from_c1, beta_from_c2, beta_from_c3,
    c1_from_beta, c2_from_beta, c3_from_beta,
};
pub use torrance_sparrow::{facet_fresnel, torrance_sparrow, torrance_sparrow_with};
// The models' signatures are written over these; they live in `math`.
pub use crate::math::{F32x8, F64x4, M32x8, M64x4, Real, Scalar, Vector3};
