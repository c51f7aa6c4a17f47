//! Lengths and unit vectors of vectors of any finite length.

use glam::Vec3;

/// `v` at unit length, zero for zero (and for a `v` not finite):
/// `v.normalize()` to the bit where its length is within f32's range, and
/// scaled by its largest component first where the length would overflow
/// (past about 1.8e19) or underflow (below about 1e-19), which `normalize`
/// turns into NaN or infinity. A timeline may write a direction at any
/// scale.
pub fn normalize_any_length(v: Vec3) -> Vec3 {
    let length = v.length();
    if length.is_finite() && length >= f32::MIN_POSITIVE.sqrt() {
        return v.normalize();
    }
    let largest = v.abs().max_element();
    if largest == 0.0 || !v.is_finite() {
        return Vec3::ZERO;
    }
    (v / largest).normalize()
}

/// The length of `v`: `v.length()` to the bit where that is within f32's
/// range, and the length of `v` scaled by its largest component, scaled
/// back, where the squares would overflow (past about 1.8e19: ∞ where the
/// length itself is past f32) or underflow (below about 1e-19: 0).
pub fn length_any_size(v: Vec3) -> f32 {
    let length = v.length();
    if length.is_finite() && length >= f32::MIN_POSITIVE.sqrt() {
        return length;
    }
    let largest = v.abs().max_element();
    if largest == 0.0 || !v.is_finite() {
        return length;
    }
    (v / largest).length() * largest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_at_every_scale() {
        for scale in [1.0, 1e-20, 1e-38, 1e20, 1e30, 3e38 / 7.0] {
            let got = length_any_size(Vec3::new(2.0, -3.0, 6.0) * scale);
            assert!((got / (7.0 * scale) - 1.0).abs() < 1e-6, "{scale}: {got}");
        }
        let v = Vec3::new(0.3, 0.1, -7.0);
        assert_eq!(length_any_size(v), v.length());
        assert_eq!(length_any_size(Vec3::ZERO), 0.0);
        assert_eq!(length_any_size(Vec3::splat(3e38)), f32::INFINITY);
    }

    #[test]
    fn every_scale_gives_the_same_direction() {
        let unit = Vec3::new(2.0, -3.0, 6.0) / 7.0;
        for scale in [1.0, 1e-20, 1e-38, 1e-44, 1e20, 1e30, 3e38 / 6.0] {
            let got = normalize_any_length(Vec3::new(2.0, -3.0, 6.0) * scale);
            assert!((got - unit).length() < 1e-6, "{scale}: {got}");
        }
        // Where the length is in range, the bits of `normalize`.
        let v = Vec3::new(0.3, 0.1, -7.0);
        assert_eq!(normalize_any_length(v), v.normalize());
        // The smallest float alone.
        let tiny = f32::from_bits(1);
        assert_eq!(normalize_any_length(Vec3::new(0.0, tiny, 0.0)), Vec3::Y);
    }

    #[test]
    fn zero_and_non_finite_give_zero() {
        assert_eq!(normalize_any_length(Vec3::ZERO), Vec3::ZERO);
        assert_eq!(normalize_any_length(Vec3::new(-0.0, 0.0, -0.0)), Vec3::ZERO);
        assert_eq!(
            normalize_any_length(Vec3::new(f32::INFINITY, 0.0, 0.0)),
            Vec3::ZERO
        );
        assert_eq!(
            normalize_any_length(Vec3::new(f32::NAN, 1.0, 0.0)),
            Vec3::ZERO
        );
    }
}
