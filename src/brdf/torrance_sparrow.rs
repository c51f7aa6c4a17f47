//! The Torrance-Sparrow microfacet highlight, the paper's main model.
//!
//! | parameter | meaning | default |
//! |---|---|---|
//! | distribution | D1, D2 or D3 ([`crate::brdf::Distribution`]) | D3 |
//! | shininess | c1, c2, c3 or β for the chosen D | material's |
//! | fresnel | exact (index n), Schlick, or one | exact |

use super::{Facets, Fresnel, Geometry, LobeTerms, Real};

/// s = D·G·F/(N·E) (docs/models.md (7)), with G/(N·E) combined before the
/// division (16) and F passed in, since with light and eye at infinity it is a
/// constant of the frame. 0 when the light or the eye is below the surface or
/// H is undefined.
#[inline(always)]
pub fn torrance_sparrow<R: Real>(geometry: &Geometry<R>, facets: Facets, fresnel: R) -> R {
    let g = geometry;
    let terms = LobeTerms::new(g, facets.terms_used());
    torrance_sparrow_with(
        g,
        terms.attenuation,
        #[inline(always)]
        || facets.eval_with(g.n_dot_h, g.sin2_alpha, &terms),
        fresnel,
    )
}

/// [`torrance_sparrow`] given G/(N·E) ([`crate::brdf::LobeTerms`]), with the
/// distribution D a function run only where some lane is lit and seen (a
/// widened lobe's, [`crate::brdf::filtered_specular`]).
#[inline(always)]
pub fn torrance_sparrow_with<R: Real>(
    geometry: &Geometry<R>,
    attenuation: R,
    distribution: impl FnOnce() -> R,
    fresnel: R,
) -> R {
    R::when(
        geometry.lit_and_seen(),
        #[inline(always)]
        || distribution() * attenuation * fresnel,
        #[inline(always)]
        || R::splat(0.0),
    )
}

/// F for a Torrance-Sparrow evaluation at `geometry` (0 where H is undefined).
#[inline(always)]
pub fn facet_fresnel<R: Real>(geometry: &Geometry<R>, fresnel: Fresnel) -> R {
    R::select(
        geometry.opposite,
        R::splat(0.0),
        fresnel.eval(geometry.e_dot_h),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn normal_incidence_is_d_times_f() {
        let g = Geometry::new(Vec3::Z, Vec3::Z, Vec3::Z).unwrap();
        let f = Fresnel::Exact { ior: 1.8 }.eval(g.e_dot_h);
        assert!((torrance_sparrow(&g, Facets::D3 { c3: 0.35 }, f) - f).abs() < 1e-7);
    }

    #[test]
    fn grazing_eye_is_capped_by_g() {
        // Light at 80°, eye at 89.999°: finite and positive.
        let dir = |deg: f32| Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        let g = Geometry::new(Vec3::Z, dir(-80.0), dir(89.999)).unwrap();
        let s = torrance_sparrow(&g, Facets::D3 { c3: 0.35 }, 1.0);
        assert!(s.is_finite() && s > 0.0);
    }

    #[test]
    fn light_behind_is_zero() {
        let g = Geometry::new(Vec3::Z, Vec3::new(0.0, 1.0, -0.1), Vec3::Z).unwrap();
        assert_eq!(torrance_sparrow(&g, Facets::D3 { c3: 0.35 }, 1.0), 0.0);
    }
}
