//! Linear values to 8-bit sRGB for PNG frames and movies.
//!
//! Edge-lit Torrance-Sparrow highlights reach several times 1.0 (about 2.7
//! for MgO at azimuth 160°), so a plain clip flattens exactly what a
//! comparison is for. [`Curve::Filmic`] keeps the values below a knee as
//! they are and rolls the rest off towards 1 without ever reaching it, so
//! that brighter is always brighter on screen. The EXR frames keep the
//! linear values; only display images go through a [`ToneMap`].

use super::buckets::Buckets;
use crate::scene::{Curve, Output};
use glam::Vec3;
use std::sync::OnceLock;

/// Linear values up to this one pass through [`Curve::Filmic`] unchanged.
pub const FILMIC_KNEE: f32 = 0.6;

// The timeline names the curve (`scene::Curve`); what it does to a value
// is the film's.
impl Curve {
    /// One exposed linear value mapped into [0, 1]; NaN and negatives give 0.
    #[inline]
    pub fn apply(self, x: f32) -> f32 {
        if x.is_nan() || x <= 0.0 {
            return 0.0;
        }
        match self {
            Curve::Clip => x.min(1.0),
            Curve::Filmic if x <= FILMIC_KNEE => x,
            Curve::Filmic => {
                // k + (1 − k)·t/(1 + t) written as 1 − (1 − k)/(1 + t): the
                // same value, but each rounded step is monotone in x, so the
                // curve never steps back by an ulp (which [`Encoder`]'s
                // table relies on), and t = ∞ gives exactly 1.
                let k = FILMIC_KNEE;
                let t = (x - k) / (1.0 - k);
                1.0 - (1.0 - k) / (1.0 + t)
            }
        }
    }
}

/// How linear values become display values: the same for every cell of a
/// comparison grid, so that cells compare.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ToneMap {
    /// Exposure in stops: values are multiplied by 2^exposure.
    pub exposure: f32,
    /// The curve applied after the exposure.
    pub curve: Curve,
}

impl ToneMap {
    /// The tone map of a timeline's PNG frames and movies.
    pub fn of(output: &Output) -> ToneMap {
        ToneMap {
            exposure: output.exposure,
            curve: output.tonemap,
        }
    }

    /// Exposed, brought into [0, 1] by the curve and sRGB-encoded to 8 bits.
    #[inline]
    pub fn apply(&self, linear: Vec3) -> [u8; 3] {
        let scale = self.exposure.exp2();
        let table = table();
        [linear.x, linear.y, linear.z].map(|v| table.encode(self.curve.apply(v * scale)))
    }

    /// This tone map as a table from linear values straight to codes, for
    /// an image's worth of pixels or more (building it costs a fraction
    /// of a millisecond and fills 1 MB).
    pub fn encoder(&self) -> Encoder {
        let scale = self.exposure.exp2();
        let (curve, table) = (self.curve, table());
        Encoder {
            tone: *self,
            buckets: Buckets::new(|v| table.encode(curve.apply(v * scale))),
        }
    }
}

/// A [`ToneMap`] as a table: the same codes as [`ToneMap::apply`] for a
/// table read and a comparison per value instead of the exposure, the
/// curve and the sRGB search.
pub struct Encoder {
    tone: ToneMap,
    buckets: Option<Buckets>,
}

impl Encoder {
    /// The tone map it applies.
    pub fn tone(&self) -> ToneMap {
        self.tone
    }

    /// The same as [`ToneMap::apply`].
    #[inline(always)]
    pub fn apply(&self, linear: Vec3) -> [u8; 3] {
        match &self.buckets {
            // Spelled out: `[T; 3]::map` is not inlined here, and a call
            // per pixel costs more than the lookups.
            Some(buckets) => [
                buckets.code(linear.x),
                buckets.code(linear.y),
                buckets.code(linear.z),
            ],
            None => self.tone.apply(linear),
        }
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

/// Buckets of the linear range [0, 1] in [`Srgb8Table::codes`]: finer than
/// the closest two thresholds (1/3295 apart, where sRGB is steepest, at 0),
/// so that a bucket holds at most one threshold.
const BUCKETS: usize = 4096;

/// The exact 8-bit sRGB codes, found fast.
struct Srgb8Table {
    /// `thresholds[k − 1]` is the least linear value that encodes to k or
    /// more: where sRGB(v)·255 + ½ reaches k.
    thresholds: [f32; 255],
    /// The code of each bucket's lower end.
    codes: [u8; BUCKETS],
}

fn table() -> &'static Srgb8Table {
    static TABLE: OnceLock<Srgb8Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let thresholds = std::array::from_fn(|k| srgb_decode((k as f64 + 0.5) / 255.0) as f32);
        let code = |v: f32| thresholds.partition_point(|&t| t <= v) as u8;
        let codes = std::array::from_fn(|b| code(b as f32 / (BUCKETS - 1) as f32));
        Srgb8Table { thresholds, codes }
    })
}

impl Srgb8Table {
    /// See [`encode_srgb8`].
    #[inline]
    fn encode(&self, linear: f32) -> u8 {
        let v = if linear.is_nan() {
            0.0
        } else {
            linear.clamp(0.0, 1.0)
        };
        let mut code = self.codes[(v * (BUCKETS - 1) as f32) as usize];
        if code > 0 && v < self.thresholds[usize::from(code) - 1] {
            code -= 1;
        } else if code < 255 && v >= self.thresholds[usize::from(code)] {
            code += 1;
        }
        code
    }
}

/// A linear value clipped to [0, 1], sRGB-encoded and rounded to 8 bits.
/// NaN encodes as 0. Exact: the bucket's code is corrected by at most one
/// threshold either way (the bucket index itself may round across a bucket
/// edge), so a pixel costs a table read and two comparisons, not a `powf`.
#[inline]
pub fn encode_srgb8(linear: f32) -> u8 {
    table().encode(linear)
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
    fn the_fast_lookup_is_the_binary_search_for_every_float_near_a_threshold() {
        let table = table();
        let search = |v: f32| table.thresholds.partition_point(|&t| t <= v) as u8;
        for &t in &table.thresholds {
            let mut v = t;
            for _ in 0..3 {
                v = v.next_down();
            }
            for _ in 0..7 {
                assert_eq!(encode_srgb8(v), search(v), "at {v}");
                v = v.next_up();
            }
        }
        for i in 0..=20_000 {
            let v = i as f32 / 20_000.0;
            assert_eq!(encode_srgb8(v), search(v), "at {v}");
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
        for curve in Curve::ALL {
            let up = ToneMap {
                exposure: 1.0,
                curve,
            };
            let level = ToneMap {
                exposure: 0.0,
                curve,
            };
            assert_eq!(up.apply(Vec3::splat(0.25)), level.apply(Vec3::splat(0.5)));
        }
    }

    #[test]
    fn filmic_hand_values() {
        let f = |x| Curve::Filmic.apply(x);
        // Below the knee: unchanged.
        assert_eq!(f(0.3), 0.3);
        assert_eq!(f(FILMIC_KNEE), FILMIC_KNEE);
        // x = 1.2: t = 0.6/0.4 = 1.5, 0.6 + 0.4·1.5/2.5 = 0.84.
        assert!((f(1.2) - 0.84).abs() < 1e-6);
        // x = 2.7 (MgO edge-lit): t = 5.25, 0.6 + 0.4·5.25/6.25 = 0.936.
        assert!((f(2.7) - 0.936).abs() < 1e-6);
        // The extremes: never NaN, never above 1.
        assert_eq!(f(f32::INFINITY), 1.0);
        assert_eq!(f(f32::NAN), 0.0);
        assert_eq!(f(-3.0), 0.0);
        assert!(f(f32::MAX) <= 1.0);
    }

    #[test]
    fn filmic_is_increasing_and_smooth_at_the_knee() {
        let mut previous = 0.0;
        for i in 1..2000 {
            let x = i as f32 * 0.005;
            let y = Curve::Filmic.apply(x);
            assert!(y > previous && y < 1.0, "{x} → {y}");
            previous = y;
        }
        // Slope 1 on both sides of the knee.
        let h = 1e-3;
        let right = (Curve::Filmic.apply(FILMIC_KNEE + h) - FILMIC_KNEE) / h;
        assert!((right - 1.0).abs() < 5e-3, "{right}");
    }

    #[test]
    fn filmic_keeps_edge_lit_highlights_apart_where_clip_does_not() {
        let clip = ToneMap::default();
        let filmic = ToneMap {
            curve: Curve::Filmic,
            ..ToneMap::default()
        };
        let (bright, brighter) = (Vec3::splat(1.2), Vec3::splat(2.7));
        assert_eq!(clip.apply(bright), clip.apply(brighter));
        assert!(filmic.apply(bright)[0] < filmic.apply(brighter)[0]);
    }

    #[test]
    fn the_encoder_gives_the_codes_of_the_formula() {
        let specials = [
            0.0,
            -0.0,
            -1.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
        ];
        let tiny = [f32::MIN_POSITIVE, f32::from_bits(1), 1e-30];
        for curve in Curve::ALL {
            for exposure in [-12.0, -2.5, 0.0, 0.5, 3.0, 30.0, 200.0, -200.0] {
                let tone = ToneMap { exposure, curve };
                let encoder = tone.encoder();
                let check = |v: f32| {
                    let linear = Vec3::new(v, v * 0.5, v * 3.0);
                    assert_eq!(encoder.apply(linear), tone.apply(linear), "{tone:?} at {v}");
                };
                specials.into_iter().chain(tiny).for_each(check);
                // NaNs of other signs and payloads (one in +∞'s bucket).
                [0x7f80_0001, 0x7fff_ffff, 0xffc0_0000, 0xff80_0001]
                    .map(f32::from_bits)
                    .into_iter()
                    .for_each(check);
                // Both ends of every bucket of bits, negatives among them.
                use crate::film::buckets::SHIFT;
                for bucket in 0..1u32 << (32 - SHIFT) {
                    check(f32::from_bits(bucket << SHIFT));
                    check(f32::from_bits((bucket << SHIFT) | ((1 << SHIFT) - 1)));
                }
                // Log-spaced over 2^-20..2^12, then every float around each
                // of the table's own steps.
                (0..64_000).for_each(|i| check((i as f32 / 2000.0 - 20.0).exp2()));
                let entries = encoder.buckets.iter().flat_map(|b| b.entries.iter());
                for step in entries.map(|e| e.step).filter(|s| s.is_finite()) {
                    let bits = step.to_bits();
                    (bits - 3..=bits + 3).for_each(|b| check(f32::from_bits(b)));
                }
            }
        }
        // Ordinary exposures get a table; the extremes the formula.
        let table = |exposure| {
            ToneMap {
                exposure,
                curve: Curve::Filmic,
            }
            .encoder()
            .buckets
            .is_some()
        };
        assert!(table(0.0) && table(-12.0) && table(30.0));
        assert!(!table(200.0) && !table(-200.0));
    }

    #[test]
    fn names_round_trip() {
        for curve in Curve::ALL {
            assert_eq!(Curve::from_name(curve.name()), Some(curve));
        }
        assert_eq!(Curve::from_name("reinhard"), None);
    }
}
