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

/// The largest magnitude a framebuffer keeps: 1e30, far above anything a
/// light at a distance gives (coefficients, intensities and colours are at
/// most 1e6 each), and far enough below f32's 3.4e38 that a sum over every
/// pixel of the largest frame (8192², 2²⁶) stays finite in f32 too.
pub const MAX_RADIANCE: f32 = 1e30;

/// Clamp every colour value of `film` as the module says; returns how many
/// were changed.
pub fn clamp_to_finite(film: &mut Framebuffers) -> usize {
    let mut clamped = 0;
    for value in (film.color.iter_mut()).flat_map(|c| AsMut::<[f32; 3]>::as_mut(c).iter_mut()) {
        if value.is_nan() {
            *value = 0.0;
            clamped += 1;
        } else if value.abs() > MAX_RADIANCE {
            *value = value.clamp(-MAX_RADIANCE, MAX_RADIANCE);
            clamped += 1;
        }
    }
    clamped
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
}
