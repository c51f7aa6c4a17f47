//! Lambert's law: the diffuse term.

use super::Real;

/// d = max(0, N·L): a perfect diffuser reflects in proportion to the cosine of
/// the light's incidence (docs/models.md (1)); a light behind the surface gives 0.
#[inline(always)]
pub fn lambert<R: Real>(n_dot_l: R) -> R {
    n_dot_l.max(R::splat(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_law_and_cut_off() {
        assert_eq!(lambert(1.0), 1.0);
        assert!((lambert(60f32.to_radians().cos()) - 0.5).abs() < 1e-7);
        assert_eq!(lambert(-0.3), 0.0);
        assert_eq!(lambert(0.0), 0.0);
    }
}
