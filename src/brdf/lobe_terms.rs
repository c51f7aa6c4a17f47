//! The terms of the lobes that depend on the geometry alone, not on a
//! model's parameter: ln cos α (D1 and Blinn-Phong), ln R·E (Phong), α (D2)
//! and G/(N·E) (Torrance-Sparrow).
//!
//! A renderer shading several models at one point computes each term once
//! for all of them, and only the terms its models use ([`TermsUsed`], which
//! the plan decides per object). Computed inside each model instead, every
//! lobe's terms were hoisted by the compiler out of the loop over the
//! models, so that a packet computed all of them whatever the models: a
//! Lambert-only render took 0.59 of a four-model one (docs/speed.md).
//!
//! Each term is computed only where some lane can use it (where its model's
//! lobe is nonzero), as the models computed it.

use super::{Geometry, Real, SpecularLobe, attenuation_over_n_dot_e};
use std::hint::black_box;
use std::ops::BitOr;

/// ln cos α, by the stable form of D1 (8a): ½·ln(1 − sin²α) near the peak,
/// where cos α = N·H is within a rounding of 1 for a shiny surface, and
/// ln N·H past α = 45°, where 1 − sin²α cancels (at α = 89.999°, sin²α
/// rounds to 1) while N·H keeps its digits. N·H ≤ 0 gives the log of the
/// least normal f32 (the models return 0 there).
#[inline(always)]
pub fn ln_cos_alpha<R: Real>(n_dot_h: R, sin2_alpha: R) -> R {
    R::when(
        sin2_alpha.gt(R::splat(0.5)),
        #[inline(always)]
        || n_dot_h.max(R::splat(f32::MIN_POSITIVE)).ln(),
        #[inline(always)]
        || R::splat(0.5) * ln_one_minus(sin2_alpha),
    )
}

/// ln R·E as ln(1 − (1 − R·E)), with 1 − R·E = |R − E|²/2 (4c), so that a
/// shiny Phong peak keeps its digits.
#[inline(always)]
pub fn ln_r_dot_e<R: Real>(one_minus_r_dot_e: R) -> R {
    ln_one_minus(one_minus_r_dot_e)
}

/// α = atan2(sin α, cos α) (9a), which unlike acos(N·H) keeps its digits
/// near α = 0.
#[inline(always)]
pub fn alpha<R: Real>(n_dot_h: R, sin2_alpha: R) -> R {
    sin2_alpha.sqrt().atan2(n_dot_h)
}

/// ln(1 − x) for x in [0, 1) as ln_1p(−x), exact where 1 − x rounds to 1,
/// which ln(1 − x) is not.
#[inline(always)]
fn ln_one_minus<R: Real>(x: R) -> R {
    (-x.max(R::splat(0.0))).ln_1p()
}

/// Which of the [`LobeTerms`] a set of models uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TermsUsed {
    /// ln cos α: Blinn-Phong and Torrance-Sparrow with D1.
    pub ln_cos_alpha: bool,
    /// ln R·E: Phong.
    pub ln_r_dot_e: bool,
    /// α: Torrance-Sparrow with D2.
    pub alpha: bool,
    /// G/(N·E): Torrance-Sparrow.
    pub attenuation: bool,
}

impl TermsUsed {
    /// The terms of `lobes` together.
    pub fn of<'a>(lobes: impl IntoIterator<Item = &'a SpecularLobe>) -> TermsUsed {
        (lobes.into_iter()).fold(TermsUsed::default(), |used, lobe| used | lobe.terms_used())
    }

    /// The names of the terms used, in the order of the fields.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.ln_cos_alpha, "ln cos α"),
            (self.ln_r_dot_e, "ln R·E"),
            (self.alpha, "α"),
            (self.attenuation, "G/(N·E)"),
        ]
        .into_iter()
        .filter_map(|(used, name)| used.then_some(name))
        .collect()
    }
}

impl BitOr for TermsUsed {
    type Output = TermsUsed;
    fn bitor(self, other: TermsUsed) -> TermsUsed {
        TermsUsed {
            ln_cos_alpha: self.ln_cos_alpha | other.ln_cos_alpha,
            ln_r_dot_e: self.ln_r_dot_e | other.ln_r_dot_e,
            alpha: self.alpha | other.alpha,
            attenuation: self.attenuation | other.attenuation,
        }
    }
}

/// The terms of [`TermsUsed`] at one geometry; a term not used, or at a
/// geometry where no lane's lobe that uses it is nonzero, is 0 (and never
/// read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeTerms<R: Real = f32> {
    /// [`ln_cos_alpha`].
    pub ln_cos_alpha: R,
    /// [`ln_r_dot_e`].
    pub ln_r_dot_e: R,
    /// [`alpha`].
    pub alpha: R,
    /// G/(N·E), [`attenuation_over_n_dot_e`].
    pub attenuation: R,
}

impl<R: Real> LobeTerms<R> {
    /// The terms `used` at `geometry`.
    #[inline(always)]
    pub fn new(geometry: &Geometry<R>, used: TermsUsed) -> LobeTerms<R> {
        let g = geometry;
        // The N·H models' lobes are 0 unless the light and the eye are above
        // the surface and H is defined; Phong's also where R·E ≤ 0.
        let seen = R::any(g.lit_and_seen());
        let mirrored = R::any(g.mirror_seen());
        // The closures are `#[inline(always)]` like the models' own: left
        // to the compiler, the bench orbit's four models took 1.06× longer.
        LobeTerms {
            ln_cos_alpha: term(
                used.ln_cos_alpha && seen,
                g,
                #[inline(always)]
                |g| ln_cos_alpha(g.n_dot_h, g.sin2_alpha),
            ),
            ln_r_dot_e: term(
                used.ln_r_dot_e && mirrored,
                g,
                #[inline(always)]
                |g| ln_r_dot_e(g.one_minus_r_dot_e),
            ),
            alpha: term(
                used.alpha && seen,
                g,
                #[inline(always)]
                |g| alpha(g.n_dot_h, g.sin2_alpha),
            ),
            attenuation: term(
                used.attenuation && seen,
                g,
                #[inline(always)]
                |g| attenuation_over_n_dot_e(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h),
            ),
        }
    }
}

/// `value` of `geometry` where `needed`, else 0. The geometry is read
/// through `black_box` inside the branch: otherwise the compiler computes
/// every term whatever `needed` says (the profile of a Lambert-only render
/// found α's square root and G's divisions in it).
#[inline(always)]
fn term<R: Real>(needed: bool, geometry: &Geometry<R>, value: impl FnOnce(&Geometry<R>) -> R) -> R {
    if needed {
        value(black_box(geometry))
    } else {
        R::splat(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{Distribution, F32x8, FresnelKind, Material, ModelKind, ModelSpec};
    use glam::Vec3;

    /// The unit vector at `deg` from +z towards +x.
    fn dir(deg: f32) -> Vec3 {
        Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos())
    }

    /// Every model's lobe for aluminum, Torrance-Sparrow with each D.
    fn lobes() -> Vec<SpecularLobe> {
        let aluminum = Material::preset("aluminum").unwrap();
        let mut specs: Vec<ModelSpec> = ModelKind::ALL.map(ModelSpec::new).to_vec();
        for distribution in Distribution::ALL {
            specs.push(ModelSpec {
                kind: ModelKind::TorranceSparrow,
                distribution,
                fresnel: FresnelKind::Exact,
            });
        }
        specs.iter().map(|s| s.lobe(&aluminum).unwrap()).collect()
    }

    /// Geometries from the peak to grazing, the light and the eye on either
    /// side, below the surface and opposite each other.
    fn geometries() -> Vec<Geometry> {
        let mut out = Vec::new();
        for n in [0.0f32, 0.01, 1.0, 10.0, 44.0, 46.0, 80.0, 89.999] {
            for (light, eye) in [(-30.0f32, 30.0), (-60.0, 10.0), (-89.9, 89.9), (100.0, 0.0)] {
                out.push(Geometry::new(dir(n), dir(light), dir(eye)).unwrap());
            }
        }
        out.push(Geometry::new(Vec3::Z, dir(-80.0), dir(100.0)).unwrap());
        out
    }

    #[test]
    fn hand_worked_terms() {
        let close = |a: f32, b: f64| (f64::from(a) - b).abs() <= 1e-6 * b.abs().max(1.0);
        // α = 60°, past 45°: ln N·H = ln ½.
        assert!(close(ln_cos_alpha(0.5, 0.75), 0.5f64.ln()));
        // α = 30°: ½·ln(1 − ¼) = ln cos 30°.
        let cos30 = 30f64.to_radians().cos();
        assert!(close(ln_cos_alpha(cos30 as f32, 0.25), cos30.ln()));
        // R·E = ¾.
        assert!(close(ln_r_dot_e(0.25), 0.75f64.ln()));
        assert!(close(alpha(cos30 as f32, 0.25), 30f64.to_radians()));
    }

    #[test]
    fn extremes_keep_their_digits_and_stay_finite() {
        // At the peak every term is exactly 0.
        assert_eq!(ln_cos_alpha(1.0, 0.0), 0.0);
        assert_eq!(ln_r_dot_e(0.0), 0.0);
        assert_eq!(alpha(1.0, 0.0), 0.0);
        // A shiny peak, where cos α rounds to 1: ln cos α ≈ −sin²α/2.
        let tiny = ln_cos_alpha(1.0f32, 1e-30);
        assert!((tiny / -5e-31 - 1.0).abs() < 1e-6, "{tiny}");
        assert!((ln_r_dot_e(1e-30f32) / -1e-30 - 1.0).abs() < 1e-6);
        // At α = 89.999° sin²α rounds to 1, and ln N·H is still right.
        let a = 89.999f64.to_radians();
        let grazing = ln_cos_alpha(a.cos() as f32, 1.0);
        assert!(
            (f64::from(grazing) / a.cos().ln() - 1.0).abs() < 1e-5,
            "{grazing}"
        );
        // Past 90° (the models return 0 there) the term is still finite.
        assert!(ln_cos_alpha(-0.2f32, 0.96).is_finite());
        assert!(ln_cos_alpha(0.0f32, 1.0).is_finite());
    }

    #[test]
    fn each_model_takes_only_its_own_terms() {
        let used: Vec<TermsUsed> = lobes().iter().map(SpecularLobe::terms_used).collect();
        let names: Vec<Vec<&str>> = used.iter().map(|u| u.names()).collect();
        assert_eq!(
            names,
            [
                vec![],
                vec!["ln R·E"],
                vec!["ln cos α"],
                vec!["G/(N·E)"],
                vec!["ln cos α", "G/(N·E)"],
                vec!["α", "G/(N·E)"],
                vec!["G/(N·E)"],
            ]
        );
        let four = TermsUsed::of(&lobes()[..4]);
        assert_eq!(four.names(), ["ln cos α", "ln R·E", "G/(N·E)"]);
    }

    #[test]
    fn a_term_no_model_uses_is_not_computed() {
        let g = Geometry::new(dir(20.0), dir(-30.0), dir(30.0)).unwrap();
        let none = LobeTerms::new(&g, TermsUsed::default());
        assert_eq!(none, LobeTerms::new(&g, lobes()[0].terms_used()));
        assert_eq!((none.ln_cos_alpha, none.ln_r_dot_e), (0.0, 0.0));
        assert_eq!((none.alpha, none.attenuation), (0.0, 0.0));
        let phong = LobeTerms::new(&g, lobes()[1].terms_used());
        assert!(phong.ln_r_dot_e < 0.0 && phong.ln_cos_alpha == 0.0);
    }

    /// The terms of every lobe computed together give each lobe what it
    /// gives alone, to the bit, at one point and in eight lanes.
    #[test]
    fn shared_terms_give_each_lobe_its_own_value_to_the_bit() {
        let lobes = lobes();
        let all = TermsUsed::of(&lobes);
        let points = geometries();
        for lobe in &lobes {
            for g in &points {
                let f = lobe.fresnel(g);
                let shared = lobe.specular_with(g, &LobeTerms::new(g, all), f);
                let alone = lobe.specular(g, f);
                assert_eq!(shared.to_bits(), alone.to_bits(), "{lobe:?} {g:?}");
                assert!(shared.is_finite());
            }
            for eight in points.chunks(8).filter(|c| c.len() == 8) {
                let g = Geometry::lanes(eight.try_into().unwrap());
                let f = F32x8::new(std::array::from_fn(|i| eight[i].e_dot_h));
                let shared = lobe.specular_with(&g, &LobeTerms::new(&g, all), f);
                for (i, point) in eight.iter().enumerate() {
                    let alone = lobe.specular(point, point.e_dot_h);
                    assert_eq!(shared.0[i].to_bits(), alone.to_bits(), "{lobe:?} lane {i}");
                }
            }
        }
    }
}
