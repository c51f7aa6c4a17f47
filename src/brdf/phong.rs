//! Phong's (1975) highlight, from the mirror direction.
//!
//! | parameter | meaning | range |
//! |---|---|---|
//! | `c1` | exponent: shininess | (0, ∞), paper: 50–60 |
//!
//! Given a half-falloff angle β, hilight uses the exponent whose R·E half
//! falloff is 2β ((25), [`crate::brdf::Shininess::phong_c1`]): the angle between R
//! and E is about twice the angle between N and H, so the highlight is then
//! the same size as the N·H models'.

use super::{Geometry, Real, ln_r_dot_e};

/// s = max(0, R·E)^c1, R = 2(N·L)N − L (docs/models.md (6)), computed as
/// exp(c1·ln(1 − (1 − R·E))) with 1 − R·E = |R − E|²/2 (4c) so that a shiny
/// peak keeps its digits. 0 when the light or the eye is below the surface.
#[inline(always)]
pub fn phong<R: Real>(geometry: &Geometry<R>, c1: R) -> R {
    phong_with(geometry, ln_r_dot_e(geometry.one_minus_r_dot_e), c1)
}

/// [`phong`] given its ln R·E ([`crate::brdf::LobeTerms`]).
#[inline(always)]
pub fn phong_with<R: Real>(geometry: &Geometry<R>, ln_r_dot_e: R, c1: R) -> R {
    R::when(
        geometry.mirror_seen(),
        #[inline(always)]
        || (c1 * ln_r_dot_e).exp(),
        #[inline(always)]
        || R::splat(0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn at(light_deg: f32, eye_deg: f32) -> Geometry {
        let dir = |deg: f32| Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        Geometry::new(Vec3::Z, dir(light_deg), dir(eye_deg)).unwrap()
    }

    #[test]
    fn peak_is_one_in_the_mirror_direction() {
        assert!((phong(&at(-40.0, 40.0), 1000.0) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn hand_worked_value() {
        // L at −30°, E at 0°: R is at +30°, R·E = cos 30°.
        let expected = 30f64.to_radians().cos().powf(10.0) as f32;
        assert!((phong(&at(-30.0, 0.0), 10.0) - expected).abs() < 1e-6);
    }

    #[test]
    fn below_the_surface_or_past_90_degrees_is_zero() {
        assert_eq!(phong(&at(-100.0, 0.0), 10.0), 0.0);
        assert_eq!(phong(&at(-30.0, 100.0), 10.0), 0.0);
        // R at 80°, E at −20°: R·E = cos 100° < 0.
        assert_eq!(phong(&at(-80.0, -20.0), 10.0), 0.0);
    }

    #[test]
    fn symmetric_under_swapping_light_and_eye() {
        let (a, b) = (phong(&at(-25.0, 35.0), 50.0), phong(&at(35.0, -25.0), 50.0));
        assert!((a - b).abs() < 1e-6);
    }
}
