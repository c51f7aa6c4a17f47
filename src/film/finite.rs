//! Every value a frame writes is finite: the framebuffers are clamped once
//! after tracing, before any file (EXR, PNG, the viewer's data) or measure
//! (the differences) reads them.
//!
//! A sum of samples in f32 can overflow: a point light on or very near the
//! surface it lights has an inverse-square falloff past f32's range there
//! (and at the light's own position no direction at all), and coefficients
//! near their bound of 1e6 summed over samples come close. Such a value is
//! clamped to ±[`MAX_RADIANCE`]; a NaN, which only an undefined product
//! such as 0·∞ (a colour channel of 0 lit by an infinite falloff) or a
//! direction of 0/0 makes, becomes 0. The render counts them and warns, as
//! the half-float path does for values above 65504.

use super::Framebuffers;
use glam::Vec3;

/// The largest magnitude a framebuffer keeps: 1e30, far above anything a
/// light at a distance gives (coefficients, intensities and colours are at
/// most 1e6 each), and far enough below f32's 3.4e38 that a sum over every
/// pixel of the largest frame (8192², 2²⁶) stays finite in f32 too.
pub const MAX_RADIANCE: f32 = 1e30;

/// Colours (a model's RGB at a pixel) checked together before any is
/// changed: enough for the check to run in SIMD lanes, few enough that a
/// chunk that fails is fixed while it is still in cache.
const CHUNK: usize = 32;

/// Whether every component of `colors` is kept as it is: within
/// ±[`MAX_RADIANCE`], which no NaN is. Without branches or an early exit,
/// so that the compiler checks several values an instruction.
fn all_kept(colors: &[Vec3]) -> bool {
    let kept = |v: f32| v.abs() <= MAX_RADIANCE;
    (colors.iter()).fold(true, |all, c| all & kept(c.x) & kept(c.y) & kept(c.z))
}

/// Clamp one value as the module says; whether it changed.
fn clamp_value(value: &mut f32) -> bool {
    if value.is_nan() {
        *value = 0.0;
        true
    } else if value.abs() > MAX_RADIANCE {
        *value = value.clamp(-MAX_RADIANCE, MAX_RADIANCE);
        true
    } else {
        false
    }
}

/// Clamp every colour value of `film` as the module says; returns how many
/// were changed. A frame is almost always finite, so each chunk is checked
/// first (a pass at the speed memory reads it) and only one that fails is
/// walked value by value.
pub fn clamp_to_finite(film: &mut Framebuffers) -> usize {
    (film.color.chunks_mut(CHUNK))
        .filter(|chunk| !all_kept(chunk))
        .flat_map(|chunk| chunk.iter_mut())
        .flat_map(|c| AsMut::<[f32; 3]>::as_mut(c).iter_mut())
        .map(clamp_value)
        .filter(|&changed| changed)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_and_huge_values_are_clamped_and_counted() {
        let mut film = Framebuffers::new(2, 1, 2);
        let huge = [f32::INFINITY, f32::NAN, -f32::INFINITY, 2e30, 1e30, 0.5];
        for (pixel, values) in film.color.iter_mut().zip(huge.chunks(3).cycle()) {
            *pixel = glam::Vec3::from_slice(values);
        }
        assert_eq!(clamp_to_finite(&mut film), 8);
        let kept: Vec<f32> = film.color.iter().flat_map(|c| c.to_array()).collect();
        let expected = [MAX_RADIANCE, 0.0, -MAX_RADIANCE, MAX_RADIANCE, 1e30, 0.5];
        assert_eq!(kept, [expected, expected].concat());
        assert_eq!(clamp_to_finite(&mut film), 0, "clamped values stay");
    }

    /// Each edge case, alone in a frame of ordinary values whose number of
    /// colours is not a multiple of [`CHUNK`], at each component of the
    /// first colour, of colours either side of a chunk boundary and of the
    /// last: what it becomes and whether it is counted.
    #[test]
    fn each_edge_case_is_found_wherever_it_is() {
        let cases = [
            (f32::NAN, 0.0, 1),
            (-f32::NAN, 0.0, 1),
            (f32::INFINITY, MAX_RADIANCE, 1),
            (f32::NEG_INFINITY, -MAX_RADIANCE, 1),
            (MAX_RADIANCE, MAX_RADIANCE, 0),
            (-MAX_RADIANCE, -MAX_RADIANCE, 0),
            (MAX_RADIANCE.next_up(), MAX_RADIANCE, 1),
            ((-MAX_RADIANCE).next_down(), -MAX_RADIANCE, 1),
            (f32::MAX, MAX_RADIANCE, 1),
            (f32::MIN, -MAX_RADIANCE, 1),
            (-0.0, -0.0, 0),
            (f32::from_bits(1), f32::from_bits(1), 0),
        ];
        // 7×5 pixels, 3 models: 105 colours, 3 whole chunks and 9 over.
        let ordinary = Framebuffers {
            color: (0..105).map(|i| Vec3::splat(i as f32 * 0.25)).collect(),
            ..Framebuffers::new(7, 5, 3)
        };
        let places = [0, CHUNK - 1, CHUNK, 2 * CHUNK + 5, 104];
        for (value, becomes, counted) in cases {
            for place in places {
                for component in 0..3 {
                    let mut film = ordinary.clone();
                    film.color[place][component] = value;
                    let mut expected = ordinary.clone();
                    expected.color[place][component] = becomes;
                    let at = format!("{value} at colour {place}, component {component}");
                    assert_eq!(clamp_to_finite(&mut film), counted, "{at}");
                    let bits = |f: &Framebuffers| -> Vec<u32> {
                        (f.color.iter())
                            .flat_map(|c| c.to_array().map(f32::to_bits))
                            .collect()
                    };
                    assert_eq!(bits(&film), bits(&expected), "{at}");
                }
            }
        }
    }
}
