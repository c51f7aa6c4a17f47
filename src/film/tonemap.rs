//! Linear values to 8-bit sRGB for PNG frames.

use glam::Vec3;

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

/// The sRGB transfer function (IEC 61966-2-1) of a linear value clipped to
/// [0, 1], rounded to 8 bits. NaN encodes as 0.
#[inline]
pub fn encode_srgb8(linear: f32) -> u8 {
    let v = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    let encoded = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn exposure_is_in_stops() {
        let one_stop_up = ToneMap { exposure: 1.0 }.apply(Vec3::splat(0.25));
        assert_eq!(
            one_stop_up,
            ToneMap { exposure: 0.0 }.apply(Vec3::splat(0.5))
        );
    }
}
