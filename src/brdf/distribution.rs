//! The facet distributions D of the Torrance-Sparrow model (docs/models.md (8)–(10)).
//!
//! Each D is the fraction of facets whose normal lies along H, as a function
//! of α, the angle between N and H, and each has its peak value 1 at α = 0
//! (the paper's un-normalised form).
//!
//! | name | formula | parameter | range |
//! |---|---|---|---|
//! | `d1` | (8) cos(α)^c1 (Phong) | `c1` exponent | (0, ∞) |
//! | `d2` | (9) exp(−(c2·α)²) (Torrance-Sparrow's Gaussian, α in radians) | `c2` | (0, ∞) |
//! | `d3` | (10) (c3² / (cos²α·(c3² − 1) + 1))² (Trowbridge-Reitz) | `c3` eccentricity | [1e-4, 1]: 0 shiny, 1 dull |
//!
//! D3 is the paper's choice and the default; D3 = π·c3²·D_GGX with the GGX
//! roughness α_g = c3.

use super::shininess::{ParameterError, Shininess};
use super::{LobeTerms, Real, TermsUsed, alpha, ln_cos_alpha};
use std::fmt;

/// D1 = cos(α)^c1 (8), computed as exp(c1·ln cos α) with ln cos α by the
/// stable form (8a) ([`ln_cos_alpha`]), so that a large c1 does not amplify
/// the rounding of cos α near 1. 0 for α ≥ 90°.
#[inline(always)]
pub fn phong_distribution<R: Real>(n_dot_h: R, sin2_alpha: R, c1: R) -> R {
    phong_distribution_with(n_dot_h, ln_cos_alpha(n_dot_h, sin2_alpha), c1)
}

/// [`phong_distribution`] given its ln cos α ([`crate::brdf::LobeTerms`]).
#[inline(always)]
pub fn phong_distribution_with<R: Real>(n_dot_h: R, ln_cos_alpha: R, c1: R) -> R {
    let zero = R::splat(0.0);
    R::select(n_dot_h.le(zero), zero, (c1 * ln_cos_alpha).exp())
}

/// D2 = exp(−(c2·α)²) (9), with α = atan2(sin α, cos α) (9a), which unlike acos(N·H)
/// keeps its digits near α = 0. 0 for α ≥ 90°.
#[inline(always)]
pub fn gaussian<R: Real>(n_dot_h: R, sin2_alpha: R, c2: R) -> R {
    gaussian_with(n_dot_h, alpha(n_dot_h, sin2_alpha), c2)
}

/// [`gaussian`] given its α ([`crate::brdf::LobeTerms`]).
#[inline(always)]
pub fn gaussian_with<R: Real>(n_dot_h: R, alpha: R, c2: R) -> R {
    let zero = R::splat(0.0);
    let c2_alpha = c2 * alpha;
    R::select(n_dot_h.le(zero), zero, (-c2_alpha * c2_alpha).exp())
}

/// D3 = (c3² / (cos²α·(c3² − 1) + 1))² (10), computed with the equal denominator
/// sin²α + c3²·cos²α (10a), which has no cancellation at the peak of a shiny
/// surface (nor near c3 = 1), unlike the paper's K1/K2 form (17). 0 for α ≥ 90°.
#[inline(always)]
pub fn trowbridge_reitz<R: Real>(n_dot_h: R, sin2_alpha: R, c3: R) -> R {
    let zero = R::splat(0.0);
    let d = trowbridge_reitz_ratio(n_dot_h, sin2_alpha, c3, c3);
    R::select(n_dot_h.le(zero), zero, d)
}

/// Texture-mapped D3 (docs/models.md (22), Figure 8): the eccentricity c3 varies over
/// the surface but the normalisation uses its minimum `c_min`, constant over
/// the object: D3 = (c_min² / (sin²α + c3²·cos²α))², ≤ 1 for c3 ≥ c_min.
/// Both are raised to [`C3_FLOOR`] first (and c3 to at least c_min), so
/// that c3 = c_min = 0 at the peak is 1, not 0/0.
#[inline(always)]
pub fn trowbridge_reitz_textured<R: Real>(n_dot_h: R, sin2_alpha: R, c3: R, c_min: R) -> R {
    let zero = R::splat(0.0);
    let c_min = c_min.max(R::splat(C3_FLOOR));
    let d = trowbridge_reitz_ratio(n_dot_h, sin2_alpha, c3.max(c_min), c_min);
    R::select(n_dot_h.le(zero), zero, d)
}

/// (c_min² / (sin²α + c3²·cos²α))², the form both D3s share.
#[inline(always)]
fn trowbridge_reitz_ratio<R: Real>(n_dot_h: R, sin2_alpha: R, c3: R, c_min: R) -> R {
    let ratio = (c_min * c_min) / (sin2_alpha + c3 * c3 * (n_dot_h * n_dot_h));
    ratio * ratio
}

/// The least c3 D3 is evaluated with (the lower end of its range): with
/// c3 = 1e-4 the denominator sin²α + c3²·cos²α stays ≥ 1e-8, far from f32's
/// underflow, and the highlight is already narrower than any pixel.
pub const C3_FLOOR: f32 = 1e-4;

/// The texture-mapped eccentricity c3 = c_min + (1 − c_min)·t (docs/models.md
/// (21), Figure 8) for a texel t, clamped into [0, 1], and c3 kept ≥ [`C3_FLOOR`].
#[inline(always)]
pub fn textured_c3(c_min: f32, t: f32) -> f32 {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    (c_min + (1.0 - c_min) * t).max(C3_FLOOR)
}

/// Which facet distribution a Torrance-Sparrow model uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Distribution {
    /// D1, the cosine power.
    D1,
    /// D2, the Gaussian.
    D2,
    /// D3, Trowbridge-Reitz: the paper's choice.
    #[default]
    D3,
}

impl Distribution {
    /// All distributions, in the paper's order.
    pub const ALL: [Distribution; 3] = [Distribution::D1, Distribution::D2, Distribution::D3];

    /// The name used on the command line and in timelines.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::D1 => "d1",
            Distribution::D2 => "d2",
            Distribution::D3 => "d3",
        }
    }

    /// Parse `d1`, `d2` or `d3`.
    pub fn from_name(name: &str) -> Option<Distribution> {
        Distribution::ALL.into_iter().find(|d| d.name() == name)
    }

    /// This distribution with its parameter converted from `shininess`.
    pub fn facets(self, shininess: Shininess) -> Result<Facets, ParameterError> {
        Ok(match self {
            Distribution::D1 => Facets::D1 {
                c1: shininess.c1()?,
            },
            Distribution::D2 => Facets::D2 {
                c2: shininess.c2()?,
            },
            Distribution::D3 => Facets::D3 {
                c3: shininess.c3()?,
            },
        })
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A facet distribution with its parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Facets {
    /// D1 = cos(α)^c1.
    D1 {
        /// The exponent.
        c1: f32,
    },
    /// D2 = exp(−(c2·α)²).
    D2 {
        /// The Gaussian's inverse width, per radian.
        c2: f32,
    },
    /// D3 = (c3² / (cos²α·(c3² − 1) + 1))².
    D3 {
        /// The facets' eccentricity.
        c3: f32,
    },
    /// Texture-mapped D3 = (c_min² / (cos²α·(c3² − 1) + 1))² (Figure 8).
    D3Textured {
        /// The eccentricity at this point.
        c3: f32,
        /// The least eccentricity over the object (the normalisation).
        c_min: f32,
    },
}

impl Facets {
    /// D at the angle α given by cos α = N·H and sin²α.
    #[inline(always)]
    pub fn eval<R: Real>(self, n_dot_h: R, sin2_alpha: R) -> R {
        match self {
            Facets::D1 { c1 } => phong_distribution(n_dot_h, sin2_alpha, R::splat(c1)),
            Facets::D2 { c2 } => gaussian(n_dot_h, sin2_alpha, R::splat(c2)),
            Facets::D3 { c3 } => trowbridge_reitz(n_dot_h, sin2_alpha, R::splat(c3)),
            Facets::D3Textured { c3, c_min } => {
                trowbridge_reitz_textured(n_dot_h, sin2_alpha, R::splat(c3), R::splat(c_min))
            }
        }
    }

    /// [`Facets::eval`] with the ln cos α of D1 and the α of D2 given
    /// ([`LobeTerms`]).
    #[inline(always)]
    pub fn eval_with<R: Real>(self, n_dot_h: R, sin2_alpha: R, terms: &LobeTerms<R>) -> R {
        match self {
            Facets::D1 { c1 } => phong_distribution_with(n_dot_h, terms.ln_cos_alpha, R::splat(c1)),
            Facets::D2 { c2 } => gaussian_with(n_dot_h, terms.alpha, R::splat(c2)),
            Facets::D3 { .. } | Facets::D3Textured { .. } => self.eval(n_dot_h, sin2_alpha),
        }
    }

    /// The [`LobeTerms`] a Torrance-Sparrow lobe with this D uses: G/(N·E),
    /// and ln cos α for D1 or α for D2.
    pub fn terms_used(self) -> TermsUsed {
        TermsUsed {
            ln_cos_alpha: matches!(self, Facets::D1 { .. }),
            alpha: matches!(self, Facets::D2 { .. }),
            attenuation: true,
            ..TermsUsed::default()
        }
    }

    /// Which distribution this is.
    pub fn distribution(self) -> Distribution {
        match self {
            Facets::D1 { .. } => Distribution::D1,
            Facets::D2 { .. } => Distribution::D2,
            Facets::D3 { .. } | Facets::D3Textured { .. } => Distribution::D3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(alpha_deg: f64) -> (f32, f32) {
        let a = alpha_deg.to_radians();
        (a.cos() as f32, (a.sin() * a.sin()) as f32)
    }

    #[test]
    fn peak_is_one() {
        for (c1, c2, c3) in [(1.0, 0.1, 1.0), (50.0, 5.0, 0.35), (1e6, 1e3, 1e-4)] {
            assert_eq!(phong_distribution(1.0, 0.0, c1), 1.0);
            assert_eq!(gaussian(1.0, 0.0, c2), 1.0);
            assert_eq!(trowbridge_reitz(1.0, 0.0, c3), 1.0);
        }
    }

    #[test]
    fn hand_worked_values_at_30_degrees() {
        let (cos, sin2) = at(30.0);
        // cos(30°)^2 = 3/4.
        assert!((phong_distribution(cos, sin2, 2.0) - 0.75).abs() < 1e-6);
        // exp(−(c2·π/6)²) with c2 = 6/π is exp(−1).
        let c2 = 6.0 / std::f32::consts::PI;
        assert!((gaussian(cos, sin2, c2) - (-1f32).exp()).abs() < 1e-6);
        // c3 = 0.5: (0.25 / (0.75·(0.25 − 1) + 1))² = (0.25/0.4375)² = 16/49.
        assert!((trowbridge_reitz(cos, sin2, 0.5) - 16.0 / 49.0).abs() < 1e-6);
    }

    #[test]
    fn dull_d3_is_flat_and_floors_at_c3_to_the_fourth() {
        let (cos, sin2) = at(70.0);
        assert!((trowbridge_reitz(cos, sin2, 1.0) - 1.0).abs() < 1e-6);
        let (cos, sin2) = at(90.0 - 1e-4);
        assert!((trowbridge_reitz(cos, sin2, 0.5) - 0.0625).abs() < 1e-5);
    }

    #[test]
    fn beyond_90_degrees_is_zero() {
        for d in [
            phong_distribution(-0.1, 0.99, 5.0),
            gaussian(-0.1, 0.99, 1.0),
            trowbridge_reitz(-0.1, 0.99, 0.5),
        ] {
            assert_eq!(d, 0.0);
        }
    }

    #[test]
    fn textured_d3_is_plain_d3_when_c3_is_the_minimum_and_never_above_one() {
        let (cos, sin2) = at(12.0);
        assert_eq!(
            trowbridge_reitz_textured(cos, sin2, 0.3, 0.3),
            trowbridge_reitz(cos, sin2, 0.3)
        );
        for c3 in [0.3, 0.5, 0.9, 1.0] {
            for alpha in [0.0, 1.0, 10.0, 45.0, 89.0] {
                let (cos, sin2) = at(alpha);
                assert!(trowbridge_reitz_textured(cos, sin2, c3, 0.3) <= 1.0);
            }
        }
    }

    #[test]
    fn textured_d3_with_a_zero_minimum_and_a_zero_texel_is_finite() {
        // c_min = 0 and t = 0: c3 = 0 would make the peak 0/0.
        let c3 = textured_c3(0.0, 0.0);
        assert_eq!(c3, C3_FLOOR);
        for alpha in [0.0, 1e-6, 0.01, 1.0, 45.0, 89.9] {
            let (cos, sin2) = at(alpha);
            for (c3, c_min) in [(c3, 0.0), (0.0, 0.0), (0.5, 0.0)] {
                let d = trowbridge_reitz_textured(cos, sin2, c3, c_min);
                assert!(d.is_finite() && (0.0..=1.0).contains(&d), "α {alpha}: {d}");
            }
        }
        assert_eq!(trowbridge_reitz_textured(1.0, 0.0, 0.0, 0.0), 1.0);
        assert_eq!(textured_c3(0.3, f32::NAN), 0.3);
        assert_eq!(textured_c3(0.3, 2.0), 1.0);
    }

    #[test]
    fn textured_d3_with_t_zero_everywhere_is_plain_d3() {
        for c3 in [1e-4, 0.05, 0.35, 0.8, 1.0] {
            for alpha in [0.0, 0.5, 5.0, 20.0, 60.0, 89.0] {
                let (cos, sin2) = at(alpha);
                let textured = Facets::D3Textured {
                    c3: textured_c3(c3, 0.0),
                    c_min: c3,
                };
                assert_eq!(textured.eval(cos, sin2), trowbridge_reitz(cos, sin2, c3));
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for d in Distribution::ALL {
            assert_eq!(Distribution::from_name(d.name()), Some(d));
        }
        assert_eq!(Distribution::from_name("d4"), None);
    }
}
