//! Linear values to 8-bit sRGB for PNG frames.

use glam::Vec3;
use std::sync::OnceLock;

/// How linear values become display values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToneMap {
    /// Exposure in stops: values are multiplied by 2^exposure.
    pub exposure: f32,
}

impl ToneMap {
    /// Exposed, clipped to [0, 1] and sRGB-encoded to 8 bits.
    #[inline]
    pub fn apply(&self, linear: Vec3) -> [u8; 3] {
        let scale = self.exposure.exp2();
        let rgb = linear * scale;
        [
            encode_srgb8(rgb.x),
            encode_srgb8(rgb.y),
            encode_srgb8(rgb.z),
        ]
    }
}

/// The inverse of the sRGB transfer function (IEC 61966-2-1): the linear
/// value of an sRGB value in [0, 1].
fn srgb_decode(encoded: f64) -> f64 {
    if encoded <= 0.040_45 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

/// `THRESHOLDS[k − 1]` is the least linear value that encodes to k or more:
/// where sRGB(v)·255 + ½ reaches k. A pixel then costs a binary search of
/// 255 floats (8 comparisons) instead of a `powf`.
fn thresholds() -> &'static [f32; 255] {
    static THRESHOLDS: OnceLock<[f32; 255]> = OnceLock::new();
    THRESHOLDS.get_or_init(|| std::array::from_fn(|k| srgb_decode((k as f64 + 0.5) / 255.0) as f32))
}

/// A linear value clipped to [0, 1], sRGB-encoded and rounded to 8 bits.
/// NaN encodes as 0.
#[inline]
pub fn encode_srgb8(linear: f32) -> u8 {
    // The count of thresholds at or below the value is its 8-bit code; NaN
    // compares false everywhere and counts none.
    thresholds().partition_point(|&t| t <= linear) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sRGB transfer function (IEC 61966-2-1), the reference for the table.
    fn srgb_encode(linear: f64) -> f64 {
        if linear <= 0.003_130_8 {
            12.92 * linear
        } else {
            1.055 * linear.powf(1.0 / 2.4) - 0.055
        }
    }

    #[test]
    fn srgb_reference_points() {
        assert_eq!(encode_srgb8(0.0), 0);
        assert_eq!(encode_srgb8(1.0), 255);
        assert_eq!(encode_srgb8(7.0), 255);
        assert_eq!(encode_srgb8(-1.0), 0);
        assert_eq!(encode_srgb8(f32::NAN), 0);
        // Linear 0.5 is sRGB 0.7354, 187.5 → 188; 128/255 = 0.50196 is linear
        // ((0.50196 + 0.055)/1.055)^2.4 = 0.21586.
        assert_eq!(encode_srgb8(0.5), 188);
        assert_eq!(encode_srgb8(0.215_86), 128);
    }

    #[test]
    fn the_table_agrees_with_the_formula_everywhere_but_at_rounding_ties() {
        for i in 0..=100_000 {
            let linear = i as f32 / 100_000.0;
            let exact = srgb_encode(f64::from(linear)) * 255.0 + 0.5;
            let code = encode_srgb8(linear);
            if (exact - exact.round()).abs() > 1e-4 {
                assert_eq!(f64::from(code), exact.floor(), "at {linear}");
            }
        }
    }

    #[test]
    fn decode_inverts_encode() {
        for v in [0.0, 0.001, 0.003_130_8, 0.2, 0.5, 1.0] {
            assert!((srgb_decode(srgb_encode(v)) - v).abs() < 1e-12);
        }
    }

    #[test]
    fn exposure_is_in_stops() {
        let one_stop_up = ToneMap { exposure: 1.0 }.apply(Vec3::splat(0.25));
        assert_eq!(
            one_stop_up,
            ToneMap { exposure: 0.0 }.apply(Vec3::splat(0.5))
        );
    }
}
