//! Specular footprint filtering: a lobe widened by the variance of the
//! normal over the part of the surface a pixel (or one of its samples)
//! sees, after Kaplanyan, Hill, Patney and Lefohn 2016 ("Filtering
//! distributions of normals for shading antialiasing") and Tokuyoshi and
//! Kaplanyan 2019 ("Improved geometric specular antialiasing").
//!
//! A highlight narrower than a pixel is sampled, not averaged: one sample
//! finds the peak or misses it. Over the footprint the normal varies with
//! a variance σ² (in the slope space of the half vector, which for the
//! light and the eye at infinity moves with the normal alone); the mean of
//! the lobe over the footprint is close to a lobe whose slope-space
//! roughness is α'² = α² + σ². Each lobe's parameter is mapped to that
//! roughness, widened, and mapped back:
//!
//! | lobe | parameter | α² | parameter from α² | source |
//! |---|---|---|---|---|
//! | D3 (and textured D3) | c3 | c3² | √α² | D3 = π·c3²·D_GGX with α_g = c3 (docs/models.md) |
//! | D1, Blinn-Phong | c1 | 2/(c1 + 2) | 2/α² − 2 | Walter, Marschner, Li and Torrance 2007, the Phong–Beckmann equivalence α_p = 2/α_b² − 2 |
//! | D2 | c2 | 1/c2² | 1/√α² | exp(−(c2·α)²) is Beckmann's exp(−tan²α/m²) with tan α ≈ α, m = 1/c2 |
//! | Phong (R·E) | c1 | 1/(2·c1 + 1) | (1/α² − 1)/2 | the angle of R off E is about 2α, so (R·E)^c1 ≈ (N·H)^(4·c1) ((25)), then the D1 row |
//!
//! Three clamps keep the widening finite where the normal's derivatives blow
//! up (the grazing rim): σ² is at most [`KERNEL_ROUGHNESS_MAX`] (Tokuyoshi
//! and Kaplanyan's κ), a NaN σ² counts as that maximum, and α'² is at most 1
//! (c3 = 1, the dull end, and the exponent 0), never below α².
//!
//! The paper's D has its peak at 1, so a wider lobe alone would add light.
//! The mean of a lobe over the footprint keeps its energy, and in slope
//! space a lobe's peak goes as 1/α²: the widened lobe is scaled by α²/α'²
//! (for D3 this is exactly the textured D3's normalisation by the narrower
//! c3, docs/models.md (22)).
//!
//! Where σ² = 0 the parameter and the scale are the lobe's own (the scale
//! exactly 1), so the filtered result is the unfiltered one to the bit.

use super::{
    Facets, Geometry, LobeTerms, Real, SpecularLobe, blinn_phong_with, gaussian,
    phong_distribution, phong_with, torrance_sparrow_with, trowbridge_reitz,
    trowbridge_reitz_textured,
};

/// The largest variance the footprint adds to α² (Tokuyoshi and Kaplanyan
/// 2019's κ = 0.18): past it the normal varies so much over the footprint
/// (the grazing rim) that its derivatives no longer describe it.
pub const KERNEL_ROUGHNESS_MAX: f32 = 0.18;

/// Which parameter a lobe has, for its mapping to α² (the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LobeParameter {
    /// Phong's exponent about R.
    PhongC1,
    /// The exponent of the N·H cosine power (Blinn-Phong, D1).
    CosinePowerC1,
    /// D2's inverse width.
    GaussianC2,
    /// D3's eccentricity.
    EccentricityC3,
}

impl LobeParameter {
    /// The slope-space roughness α² of the lobe with parameter `p`.
    #[inline(always)]
    pub fn roughness2<R: Real>(self, p: R) -> R {
        let (one, two) = (R::splat(1.0), R::splat(2.0));
        match self {
            LobeParameter::PhongC1 => one / (two * p + one),
            LobeParameter::CosinePowerC1 => two / (p + two),
            LobeParameter::GaussianC2 => one / (p * p),
            LobeParameter::EccentricityC3 => p * p,
        }
    }

    /// The parameter of the lobe with roughness α² (the inverse of
    /// [`LobeParameter::roughness2`]), for α² in (0, 1].
    #[inline(always)]
    pub fn from_roughness2<R: Real>(self, alpha2: R) -> R {
        let (one, two) = (R::splat(1.0), R::splat(2.0));
        match self {
            LobeParameter::PhongC1 => R::splat(0.5) * (one / alpha2 - one),
            LobeParameter::CosinePowerC1 => two / alpha2 - two,
            LobeParameter::GaussianC2 => one / alpha2.sqrt(),
            LobeParameter::EccentricityC3 => alpha2.sqrt(),
        }
    }
}

/// A lobe's parameter widened over a footprint, and the scale that keeps
/// its energy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Widened<R: Real> {
    /// The parameter of the lobe with roughness α'².
    pub parameter: R,
    /// α²/α'² (exactly 1 where σ² = 0).
    pub scale: R,
}

/// The lobe of parameter `p` (of kind `kind`) widened by the footprint's
/// variance `sigma2` (clamped as the module says).
#[inline(always)]
pub fn widen<R: Real>(kind: LobeParameter, p: f32, sigma2: R) -> Widened<R> {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    let kappa = R::splat(KERNEL_ROUGHNESS_MAX);
    // NaN compares false: a NaN variance takes the maximum.
    let sigma2 = R::select(sigma2.ge(zero), sigma2.min(kappa), kappa);
    let p = R::splat(p);
    let alpha2 = kind.roughness2(p);
    let widened2 = (alpha2 + sigma2).min(one).max(alpha2);
    let filtered = sigma2.gt(zero) & widened2.gt(alpha2);
    Widened {
        parameter: R::select(filtered, kind.from_roughness2(widened2), p),
        scale: R::select(filtered, alpha2 / widened2, one),
    }
}

/// The facet distribution `facets` widened by `sigma2` at the angle α
/// given by cos α = N·H and sin²α: α²/α'² times D with the widened
/// parameter. A textured D3 widens the texel's c3.
#[inline(always)]
pub fn widened_distribution<R: Real>(facets: Facets, n_dot_h: R, sin2_alpha: R, sigma2: R) -> R {
    let (kind, p) = match facets {
        Facets::D1 { c1 } => (LobeParameter::CosinePowerC1, c1),
        Facets::D2 { c2 } => (LobeParameter::GaussianC2, c2),
        Facets::D3 { c3 } | Facets::D3Textured { c3, .. } => (LobeParameter::EccentricityC3, c3),
    };
    let w = widen(kind, p, sigma2);
    match facets {
        Facets::D1 { .. } => w.scale * phong_distribution(n_dot_h, sin2_alpha, w.parameter),
        Facets::D2 { .. } => w.scale * gaussian(n_dot_h, sin2_alpha, w.parameter),
        Facets::D3 { .. } => w.scale * trowbridge_reitz(n_dot_h, sin2_alpha, w.parameter),
        // The texel's lobe is D3(c3)·(c_min/c3)⁴ (22); widened, D3(c3')
        // keeps that factor and takes α²/α'², which is the textured form at
        // c3' times α'²/α².
        Facets::D3Textured { c_min, .. } => {
            trowbridge_reitz_textured(n_dot_h, sin2_alpha, w.parameter, R::splat(c_min)) / w.scale
        }
    }
}

/// The specular term s of `lobe` widened by the footprint's variance
/// `sigma2`, given the geometry's [`LobeTerms`] and F
/// ([`SpecularLobe::fresnel`]).
#[inline(always)]
pub fn filtered_specular<R: Real>(
    lobe: &SpecularLobe,
    geometry: &Geometry<R>,
    terms: &LobeTerms<R>,
    fresnel: R,
    sigma2: R,
) -> R {
    let g = geometry;
    match *lobe {
        SpecularLobe::None => R::splat(0.0),
        SpecularLobe::Phong { c1 } => {
            let w = widen(LobeParameter::PhongC1, c1, sigma2);
            w.scale * phong_with(g, terms.ln_r_dot_e, w.parameter)
        }
        SpecularLobe::BlinnPhong { c1 } => {
            let w = widen(LobeParameter::CosinePowerC1, c1, sigma2);
            w.scale * blinn_phong_with(g, terms.ln_cos_alpha, w.parameter)
        }
        SpecularLobe::TorranceSparrow { facets, .. } => torrance_sparrow_with(
            g,
            terms.attenuation,
            #[inline(always)]
            || widened_distribution(facets, g.n_dot_h, g.sin2_alpha, sigma2),
            fresnel,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{F32x8, Fresnel};
    use glam::Vec3;

    const KINDS: [LobeParameter; 4] = [
        LobeParameter::PhongC1,
        LobeParameter::CosinePowerC1,
        LobeParameter::GaussianC2,
        LobeParameter::EccentricityC3,
    ];

    #[test]
    fn hand_worked_roughness() {
        // c1 = 50: 2/52; Phong c1 = 10: 1/21; c2 = 10: 1/100; c3 = 0.35: 0.1225.
        let cases = [
            (LobeParameter::CosinePowerC1, 50.0, 2.0 / 52.0),
            (LobeParameter::PhongC1, 10.0, 1.0 / 21.0),
            (LobeParameter::GaussianC2, 10.0, 0.01),
            (LobeParameter::EccentricityC3, 0.35, 0.1225),
        ];
        for (kind, p, alpha2) in cases {
            let got: f64 = kind.roughness2(p);
            assert!((got - alpha2).abs() < 1e-15, "{kind:?}: {got}");
            let back: f64 = kind.from_roughness2(alpha2);
            assert!((back - p).abs() < 1e-12 * p, "{kind:?}: {back}");
        }
        // Widened by 0.05: c3 = √0.1725, c1 = 2/(2/52 + 0.05) − 2.
        let w: Widened<f64> = widen(LobeParameter::EccentricityC3, 0.35, 0.05);
        assert!((w.parameter - 0.1725f64.sqrt()).abs() < 1e-7);
        assert!((w.scale - 0.1225 / 0.1725).abs() < 1e-7);
        let w: Widened<f64> = widen(LobeParameter::CosinePowerC1, 50.0, 0.05);
        assert!((w.parameter - (2.0 / (2.0 / 52.0 + 0.05) - 2.0)).abs() < 1e-6);
    }

    #[test]
    fn phong_mapping_is_the_n_dot_h_mapping_at_four_times_the_exponent() {
        // (R·E)^c1 ≈ (N·H)^(4·c1) for small angles.
        for c1 in [0.5f64, 10.0, 1000.0] {
            let phong = LobeParameter::PhongC1.roughness2(c1);
            let cosine = LobeParameter::CosinePowerC1.roughness2(4.0 * c1);
            assert!((phong - cosine).abs() < 1e-12, "{c1}");
        }
    }

    #[test]
    fn zero_variance_is_the_identity_to_the_bit() {
        for kind in KINDS {
            for p in [1e-4f32, 0.35, 1.0, 3.0, 50.0, 1e6] {
                let w: Widened<f32> = widen(kind, p, 0.0);
                assert_eq!((w.parameter, w.scale), (p, 1.0), "{kind:?} {p}");
            }
        }
    }

    fn lobes() -> Vec<SpecularLobe> {
        let fresnel = Fresnel::Exact { ior: 1.8 };
        let mut lobes = vec![
            SpecularLobe::Phong { c1: 12.0 },
            SpecularLobe::BlinnPhong { c1: 50.0 },
        ];
        for facets in [
            Facets::D1 { c1: 50.0 },
            Facets::D2 { c2: 8.0 },
            Facets::D3 { c3: 0.35 },
            Facets::D3Textured {
                c3: 0.5,
                c_min: 0.2,
            },
        ] {
            lobes.push(SpecularLobe::TorranceSparrow { facets, fresnel });
        }
        lobes
    }

    /// The terms `lobe` uses at `g`.
    fn terms<R: Real>(lobe: &SpecularLobe, g: &Geometry<R>) -> LobeTerms<R> {
        LobeTerms::new(g, lobe.terms_used())
    }

    fn geometry(alpha_deg: f32, incidence_deg: f32) -> Geometry {
        let dir = |deg: f32| Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        let n = dir(alpha_deg);
        Geometry::new(n, dir(-incidence_deg), dir(incidence_deg)).unwrap()
    }

    #[test]
    fn filtered_with_zero_variance_is_the_unfiltered_specular_to_the_bit() {
        for lobe in lobes() {
            for (alpha, incidence) in [(0.0, 10.0), (3.0, 45.0), (20.0, 80.0), (60.0, 89.0)] {
                let g = geometry(alpha, incidence);
                let f = lobe.fresnel(&g);
                let plain = lobe.specular(&g, f);
                let filtered = filtered_specular(&lobe, &g, &terms(&lobe, &g), f, 0.0);
                assert_eq!(plain.to_bits(), filtered.to_bits(), "{lobe:?} {alpha}");
            }
        }
    }

    /// The roughness α² of a lobe (the module's table).
    fn roughness2(lobe: &SpecularLobe) -> f32 {
        match *lobe {
            SpecularLobe::Phong { c1 } => LobeParameter::PhongC1.roughness2(c1),
            SpecularLobe::BlinnPhong { c1 } => LobeParameter::CosinePowerC1.roughness2(c1),
            SpecularLobe::TorranceSparrow { facets, .. } => match facets {
                Facets::D1 { c1 } => LobeParameter::CosinePowerC1.roughness2(c1),
                Facets::D2 { c2 } => LobeParameter::GaussianC2.roughness2(c2),
                Facets::D3 { c3 } | Facets::D3Textured { c3, .. } => {
                    LobeParameter::EccentricityC3.roughness2(c3)
                }
            },
            SpecularLobe::None => unreachable!(),
        }
    }

    /// A lobe of slope-space roughness α², scaled by α²/α'² as it widens,
    /// goes as (1/α²)·f(tan²α/α²): it falls where tan²α < α² and rises
    /// where tan²α > α² (for D3 (c3²/(sin²α + c3²·cos²α))², the derivative
    /// in c3² has the sign of tan²α − c3²). So the peak (α = 0) and the
    /// tail at tan α = 2·√α² (past every lobe's width: at 25° the textured
    /// D3 with c3 = 0.5 is still inside its core, and its value there falls)
    /// move in opposite directions, strictly, for every σ² > 0.
    #[test]
    fn widening_lowers_the_peak_and_raises_the_tail_finitely() {
        for lobe in lobes() {
            let tail_deg = (2.0 * roughness2(&lobe).sqrt()).atan().to_degrees();
            let (peak, tail) = (geometry(0.0, 30.0), geometry(tail_deg, 30.0));
            let at = |g: &Geometry, s2: f32| {
                filtered_specular(&lobe, g, &terms(&lobe, g), lobe.fresnel(g), s2)
            };
            assert!(
                at(&tail, 0.0) > 0.0,
                "{lobe:?}: the tail at {tail_deg}° is lit"
            );
            for sigma2 in [1e-3, 0.05, 0.18, 10.0, f32::INFINITY, f32::NAN] {
                let (p, t) = (at(&peak, sigma2), at(&tail, sigma2));
                assert!(p < at(&peak, 0.0), "{lobe:?} σ² {sigma2}: the peak {p}");
                assert!(t > at(&tail, 0.0), "{lobe:?} σ² {sigma2}: the tail {t}");
                assert!(p.is_finite() && t.is_finite());
            }
            // Past κ the widening stops growing.
            assert_eq!(at(&tail, 10.0), at(&tail, KERNEL_ROUGHNESS_MAX));
            assert_eq!(at(&tail, f32::NAN), at(&tail, KERNEL_ROUGHNESS_MAX));
        }
    }

    #[test]
    fn widened_d3_keeps_the_slope_space_energy() {
        // D3 widened to c3' = √(c3² + σ²): (c3²/c3'²)·D3(c3'); a texel's
        // D3(c3)·(c_min/c3)⁴ keeps its factor (c_min/c3)⁴.
        let (c3, c_min, sigma2) = (0.2f32, 0.1f32, 0.08f64);
        let (c3_64, c_min_64) = (f64::from(c3), f64::from(c_min));
        let wide = (c3_64 * c3_64 + sigma2).sqrt();
        for alpha in [0.0f64, 5.0, 30.0] {
            let (cos, sin2) = (alpha.to_radians().cos(), alpha.to_radians().sin().powi(2));
            let expected = (c3_64 * c3_64 / (wide * wide)) * trowbridge_reitz(cos, sin2, wide);
            let got = widened_distribution(Facets::D3 { c3 }, cos, sin2, sigma2);
            assert!(
                (got - expected).abs() < 1e-6 * expected,
                "{alpha}: {got} {expected}"
            );
            let textured = Facets::D3Textured { c3, c_min };
            let got = widened_distribution(textured, cos, sin2, sigma2);
            let expected = expected * (c_min_64 / c3_64).powi(4);
            assert!(
                (got - expected).abs() < 1e-6 * expected,
                "{alpha}: {got} {expected}"
            );
        }
    }

    #[test]
    fn lanes_agree_with_one_point_to_the_bit() {
        let sigma2 = [0.0f32, 1e-4, 0.01, 0.05, 0.18, 1.0, f32::NAN, 3e-3];
        for lobe in lobes() {
            let points: Vec<Geometry> = (0..8).map(|i| geometry(i as f32 * 4.0, 40.0)).collect();
            let g = Geometry::lanes(points.as_slice().try_into().unwrap());
            let f = F32x8::new(std::array::from_fn(|i| points[i].e_dot_h));
            let lanes = filtered_specular(&lobe, &g, &terms(&lobe, &g), f, F32x8::new(sigma2));
            for (i, point) in points.iter().enumerate() {
                let one =
                    filtered_specular(&lobe, point, &terms(&lobe, point), point.e_dot_h, sigma2[i]);
                assert_eq!(one.to_bits(), lanes.0[i].to_bits(), "{lobe:?} lane {i}");
            }
        }
    }
}
