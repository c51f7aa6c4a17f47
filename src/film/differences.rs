//! How far each model of a frame is from a reference model, on the
//! object's pixels (coverage > 0): the mean and the largest |Δ| of the
//! linear values (at each pixel the largest of the R, G and B differences,
//! as the grid's difference cell shows it), and the ꟻLIP mean of the
//! displayed (tone-mapped) images, ꟻLIP being the perceived difference of
//! Andersson et al. 2020 between 0 (identical) and 1.

use super::Framebuffers;
use serde::{Deserialize, Serialize};

/// One model against the reference on one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelDifference {
    /// Mean |Δ| of the linear values over the object's pixels.
    pub mean_abs: f64,
    /// Largest |Δ| of the linear values.
    pub max_abs: f64,
    /// Mean ꟻLIP of the displayed images over the object's pixels.
    pub flip_mean: f64,
}

/// Every model of `film` against model `reference`, in model order (the
/// reference against itself is all zeros); `displayed[m]` is model m's
/// 8-bit RGB image, as written to its PNG. ꟻLIP costs about 60 ms of CPU a
/// 512² model: without `displayed` (empty) its mean is left 0.
pub fn differences(
    film: &Framebuffers,
    reference: usize,
    displayed: &[Vec<u8>],
) -> Vec<ModelDifference> {
    let covered: Vec<bool> = film.alpha.iter().map(|&a| a > 0.0).collect();
    let count = covered.iter().filter(|&&c| c).count().max(1) as f64;
    (0..film.models)
        .map(|model| {
            if model == reference {
                return ModelDifference::default();
            }
            let (mut sum, mut max) = (0.0_f64, 0.0_f64);
            let pixels = film.color.chunks_exact(film.models).zip(&covered);
            for (pixel, _) in pixels.filter(|(_, c)| **c) {
                let delta = f64::from((pixel[model] - pixel[reference]).abs().max_element());
                sum += delta;
                max = max.max(delta);
            }
            let flip_sum: f64 = match (displayed.get(reference), displayed.get(model)) {
                (Some(reference), Some(test)) => (flip_map(film, reference, test).iter())
                    .zip(&covered)
                    .filter(|(_, c)| **c)
                    .map(|(v, _)| f64::from(*v))
                    .sum(),
                _ => 0.0,
            };
            ModelDifference {
                mean_abs: sum / count,
                max_abs: max,
                flip_mean: flip_sum / count,
            }
        })
        .collect()
}

/// The per-pixel ꟻLIP of `test` against `reference`, at the viewing
/// conditions of the ꟻLIP paper's default (67 pixels per degree).
fn flip_map(film: &Framebuffers, reference: &[u8], test: &[u8]) -> Vec<f32> {
    let (width, height) = (film.width, film.height);
    let reference = nv_flip::FlipImageRgb8::with_data(width, height, reference);
    let test = nv_flip::FlipImageRgb8::with_data(width, height, test);
    nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn differences_are_taken_on_covered_pixels_only() {
        let mut film = Framebuffers::new(4, 4, 2);
        for (i, pixel) in film.color.chunks_exact_mut(2).enumerate() {
            pixel[0] = Vec3::splat(0.5);
            // Pixel 0 is uncovered: its huge difference must not count.
            pixel[1] = if i == 0 {
                Vec3::splat(9.0)
            } else {
                Vec3::new(0.5, 0.5, 0.5 + i as f32 * 0.01)
            };
        }
        film.alpha.iter_mut().skip(1).for_each(|a| *a = 1.0);
        let grey = vec![128_u8; 48];
        let mut brighter = grey.clone();
        brighter[3 * 5] = 255;
        let found = differences(&film, 1, &[brighter, grey]);
        assert_eq!(found[1], ModelDifference::default());
        // |Δ| = 0.01·i on pixels 1..=15: mean 0.08, max 0.15.
        assert!((found[0].mean_abs - 0.08).abs() < 1e-6, "{found:?}");
        assert!((found[0].max_abs - 0.15).abs() < 1e-6, "{found:?}");
        assert!(found[0].flip_mean > 0.0 && found[0].flip_mean < 1.0);
    }

    #[test]
    fn identical_models_do_not_differ_and_empty_frames_give_zeros() {
        let film = Framebuffers::new(3, 3, 2);
        let image = vec![0_u8; 27];
        let found = differences(&film, 0, &[image.clone(), image]);
        assert_eq!(found, vec![ModelDifference::default(); 2]);
        assert_eq!(
            differences(&film, 1, &[]),
            vec![ModelDifference::default(); 2]
        );
    }
}
