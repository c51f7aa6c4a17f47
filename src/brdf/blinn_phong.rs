//! The paper's "Phong": the cosine power of the angle between N and H
//! (today "Blinn-Phong").
//!
//! | parameter | meaning | range |
//! |---|---|---|
//! | `c1` | exponent: shininess | (0, ∞), paper: 50–60 |

use super::{Geometry, Real, ln_cos_alpha, phong_distribution_with};

/// s = (N·H)^c1 (docs/models.md (5)): Phong's idea with H in place of R, which
/// is the distribution D1 on its own, without G, F or 1/(N·E). 0 when the
/// light or the eye is below the surface.
#[inline(always)]
pub fn blinn_phong<R: Real>(geometry: &Geometry<R>, c1: R) -> R {
    let ln_cos = ln_cos_alpha(geometry.n_dot_h, geometry.sin2_alpha);
    blinn_phong_with(geometry, ln_cos, c1)
}

/// [`blinn_phong`] given its ln cos α ([`crate::brdf::LobeTerms`]).
#[inline(always)]
pub fn blinn_phong_with<R: Real>(geometry: &Geometry<R>, ln_cos_alpha: R, c1: R) -> R {
    let g = geometry;
    R::when(
        g.lit_and_seen(),
        #[inline(always)]
        || phong_distribution_with(g.n_dot_h, ln_cos_alpha, c1),
        #[inline(always)]
        || R::splat(0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn hand_worked_value() {
        // L at 60°, E at 0°: H at 30°, s = cos(30°)^4 = 9/16.
        let l = Vec3::new(60f32.to_radians().sin(), 0.0, 60f32.to_radians().cos());
        let g = Geometry::new(Vec3::Z, l, Vec3::Z).unwrap();
        assert!((blinn_phong(&g, 4.0) - 0.5625).abs() < 1e-6);
    }

    #[test]
    fn light_below_the_surface_gives_nothing() {
        let g = Geometry::new(Vec3::Z, Vec3::new(1.0, 0.0, -0.01), Vec3::Z).unwrap();
        assert_eq!(blinn_phong(&g, 1.0), 0.0);
    }
}
