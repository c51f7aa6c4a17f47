//! F, the Fresnel reflection of a facet (docs/models.md (15)).
//!
//! | parameter | meaning | range |
//! |---|---|---|
//! | `ior` n | index of refraction | [1, 1e6]; metals: 200 (F ≈ 1), MgO: 1.8 |
//!
//! n = 1 is no interface (F = 0); n < 1 is rejected by the materials.

use super::Real;
use std::fmt;

/// The exact dielectric Fresnel reflectance for unpolarised light:
///
/// F = ½·(g − c)²/(g + c)²·(1 + (c(g + c) − 1)²/(c(g − c) + 1)²), g² = n² + c² − 1,
///
/// with c = E·H (15). g − c is computed as (n² − 1)/(g + c) (15a), which keeps its digits
/// for n near 1, and n² − 1 as (n − 1)(n + 1).
#[inline(always)]
pub fn fresnel_dielectric<R: Real>(e_dot_h: R, ior: R) -> R {
    let one = R::splat(1.0);
    let c = e_dot_h.max(R::splat(0.0)).min(one);
    let n2_minus_1 = (ior - one) * (ior + one);
    let g_plus_c = (n2_minus_1 + c * c).sqrt() + c;
    let g_minus_c = n2_minus_1 / g_plus_c;
    let ratio = g_minus_c / g_plus_c;
    let polarised = (c * g_plus_c - one) / (c * g_minus_c + one);
    let f = R::splat(0.5) * ratio * ratio * (one + polarised * polarised);
    // n = 1: no interface, nothing is reflected.
    R::select(n2_minus_1.le(R::splat(0.0)), R::splat(0.0), f)
}

/// F₀ = ((n − 1)/(n + 1))², the reflectance at normal incidence (docs/models.md (23)).
#[inline(always)]
pub fn normal_incidence_reflectance(ior: f32) -> f32 {
    let r = (ior - 1.0) / (ior + 1.0);
    r * r
}

/// Schlick's approximation F = F₀ + (1 − F₀)(1 − c)⁵ (docs/models.md (24)).
#[inline(always)]
pub fn fresnel_schlick<R: Real>(e_dot_h: R, f0: R) -> R {
    let one = R::splat(1.0);
    let m = one - e_dot_h.max(R::splat(0.0)).min(one);
    let m2 = m * m;
    f0 + (one - f0) * (m2 * m2 * m)
}

/// Which Fresnel term a Torrance-Sparrow model uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FresnelKind {
    /// The exact dielectric formula (the paper's).
    #[default]
    Exact,
    /// Schlick's approximation.
    Schlick,
    /// F = 1: a perfect mirror facet.
    One,
}

impl FresnelKind {
    /// All choices.
    pub const ALL: [FresnelKind; 3] = [FresnelKind::Exact, FresnelKind::Schlick, FresnelKind::One];

    /// The name used on the command line and in timelines.
    pub fn name(self) -> &'static str {
        match self {
            FresnelKind::Exact => "exact",
            FresnelKind::Schlick => "schlick",
            FresnelKind::One => "one",
        }
    }

    /// Parse `exact`, `schlick` or `one`.
    pub fn from_name(name: &str) -> Option<FresnelKind> {
        FresnelKind::ALL.into_iter().find(|f| f.name() == name)
    }

    /// This choice for a material of index `ior`.
    pub fn with_ior(self, ior: f32) -> Fresnel {
        match self {
            FresnelKind::Exact => Fresnel::Exact { ior },
            FresnelKind::Schlick => Fresnel::Schlick {
                f0: normal_incidence_reflectance(ior),
            },
            FresnelKind::One => Fresnel::One,
        }
    }
}

impl fmt::Display for FresnelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A Fresnel term with its parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// Exact, of index `ior`.
    Exact {
        /// Index of refraction.
        ior: f32,
    },
    /// Schlick's approximation from F₀.
    Schlick {
        /// Reflectance at normal incidence.
        f0: f32,
    },
    /// F = 1.
    One,
}

impl Fresnel {
    /// F at c = E·H.
    #[inline(always)]
    pub fn eval<R: Real>(self, e_dot_h: R) -> R {
        match self {
            Fresnel::Exact { ior } => fresnel_dielectric(e_dot_h, R::splat(ior)),
            Fresnel::Schlick { f0 } => fresnel_schlick(e_dot_h, R::splat(f0)),
            Fresnel::One => R::splat(1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_is_the_textbook_value() {
        for ior in [1.0f32, 1.33, 1.5, 1.8, 200.0] {
            let f0 = normal_incidence_reflectance(ior);
            assert!(
                (fresnel_dielectric(1.0, ior) - f0).abs() < 1e-6,
                "n = {ior}"
            );
            assert_eq!(fresnel_schlick(1.0, f0), f0);
        }
        // Glass: 4 %.
        assert!((fresnel_dielectric(1.0f32, 1.5) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn grazing_incidence_reflects_everything() {
        for ior in [1.01f32, 1.5, 1.8, 200.0, 1e6] {
            assert!(
                (fresnel_dielectric(0.0, ior) - 1.0).abs() < 1e-6,
                "n = {ior}"
            );
            assert!(
                (fresnel_dielectric(1e-4, ior) - 1.0).abs() < 0.05,
                "n = {ior}"
            );
        }
        assert_eq!(fresnel_schlick(0.0, 0.04), 1.0);
    }

    #[test]
    fn no_interface_reflects_nothing() {
        for c in [0.0f32, 0.3, 1.0] {
            assert_eq!(fresnel_dielectric(c, 1.0), 0.0);
        }
    }

    #[test]
    fn metals_are_nearly_one_except_near_grazing() {
        for c in [0.5f32, 0.8, 1.0] {
            assert!(fresnel_dielectric(c, 200.0) > 0.97);
        }
        // Near grazing the p-polarised part dips (at c = 0.05, (9.0025/10.9975)² = 0.67)
        // before both rise to 1 at c = 0: F ≈ ½·0.999·1.670 = 0.834.
        assert!((fresnel_dielectric(0.05f32, 200.0) - 0.834).abs() < 2e-3);
    }

    #[test]
    fn hand_worked_value_at_60_degrees() {
        // n = 1.5, c = cos 60° = 0.5: g = √(2.25 + 0.25 − 1) = √1.5.
        let (c, g) = (0.5f64, 1.5f64.sqrt());
        let expected = 0.5
            * ((g - c) / (g + c)).powi(2)
            * (1.0 + ((c * (g + c) - 1.0) / (c * (g - c) + 1.0)).powi(2));
        assert!((f64::from(fresnel_dielectric(0.5f32, 1.5)) - expected).abs() < 1e-7);
        // Known value: ≈ 0.0892 for glass at 60°.
        assert!((expected - 0.0892).abs() < 1e-3);
    }

    #[test]
    fn names_round_trip() {
        for f in FresnelKind::ALL {
            assert_eq!(FresnelKind::from_name(f.name()), Some(f));
        }
    }
}
