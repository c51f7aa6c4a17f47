//! G, the geometrical attenuation of facets modelled as symmetric V grooves
//! that shadow and mask each other (docs/models.md (11)–(14), the paper's
//! Figures 1–4).

use super::Real;

/// G = min(Ga, Gb, Gc) = min(1, 2(N·H)(N·E)/(E·H), 2(N·H)(N·L)/(E·H)) (14):
/// the fraction of a facet's area that is both lit and seen. Defined as 0
/// for E·H ≤ 0 (no facet can reflect L into E).
#[inline(always)]
pub fn attenuation<R: Real>(n_dot_h: R, n_dot_e: R, n_dot_l: R, e_dot_h: R) -> R {
    let (zero, two) = (R::splat(0.0), R::splat(2.0));
    let masked = two * n_dot_h * n_dot_e / e_dot_h;
    let shadowed = two * n_dot_h * n_dot_l / e_dot_h;
    let g = R::splat(1.0).min(masked).min(shadowed).max(zero);
    R::select(e_dot_h.le(zero), zero, g)
}

/// G/(N·E) = min(1/(N·E), 2(N·H)/(E·H), 2(N·H)(N·L)/((E·H)(N·E))) (16): the paper's
/// combination, which takes the minimum before dividing so that nothing
/// divides by zero at grazing eye angles (the middle term stays finite as
/// N·E → 0). Defined as 0 when N·E ≤ 0 or E·H ≤ 0.
#[inline(always)]
pub fn attenuation_over_n_dot_e<R: Real>(n_dot_h: R, n_dot_e: R, n_dot_l: R, e_dot_h: R) -> R {
    let (zero, two) = (R::splat(0.0), R::splat(2.0));
    let unattenuated = R::splat(1.0) / n_dot_e;
    let masked = two * n_dot_h / e_dot_h;
    let shadowed = two * n_dot_h * n_dot_l / (e_dot_h * n_dot_e);
    let g = unattenuated.min(masked).min(shadowed).max(zero);
    R::select(n_dot_e.le(zero) | e_dot_h.le(zero), zero, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_interference_at_normal_incidence() {
        assert_eq!(attenuation(1.0, 1.0, 1.0, 1.0), 1.0);
        assert_eq!(attenuation_over_n_dot_e(1.0, 1.0, 1.0, 1.0), 1.0);
    }

    #[test]
    fn hand_worked_shadowing() {
        // N·H = 0.9, N·E = 0.8, N·L = 0.3, E·H = 0.7:
        // Gb = 2·0.9·0.8/0.7 = 2.057, Gc = 2·0.9·0.3/0.7 = 0.771 4.
        let g = attenuation(0.9f32, 0.8, 0.3, 0.7);
        assert!((g - 0.771_428_6).abs() < 1e-6);
        assert!((attenuation_over_n_dot_e(0.9f32, 0.8, 0.3, 0.7) - g / 0.8).abs() < 1e-6);
    }

    #[test]
    fn grazing_eye_stays_finite() {
        // N·E = 1e-30: 1/(N·E) is huge, G/(N·E) is capped by 2(N·H)/(E·H).
        let capped = attenuation_over_n_dot_e(0.5f32, 1e-30, 0.9, 0.6);
        assert!((capped - 2.0 * 0.5 / 0.6).abs() < 1e-6);
        assert_eq!(attenuation_over_n_dot_e(0.5, 0.0, 0.9, 0.6), 0.0);
    }

    #[test]
    fn symmetric_in_light_and_eye_when_combined_with_the_cosines() {
        // G itself is symmetric under L↔E (Helmholtz reciprocity).
        assert_eq!(
            attenuation(0.9, 0.8, 0.3, 0.7),
            attenuation(0.9, 0.3, 0.8, 0.7)
        );
    }
}
