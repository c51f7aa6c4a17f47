//! `output.exposure: "auto"`: one exposure for the whole sequence and every
//! model, so that the movies, the PNGs and the viewer keep the ratios
//! between the models visible (an exposure per frame or per model would
//! hide exactly the differences a comparison is for).
//!
//! A pass over every frame at an eighth of the size (one sample a pixel)
//! gathers the lit pixels' values, the largest of R, G and B of each model
//! where an object covers the pixel and the value is above 0, into a
//! histogram of 1/64 stop; the exposure puts their 99th percentile at 1,
//! the top of the clip curve and the filmic curve's shoulder. It is
//! rounded to 1/100 stop, and the same on every run, thread count and
//! shard (each shard makes the same pass).

use super::geometry::Geometries;
use super::parts::Part;
use crate::error::{Error, Result};
use crate::film::Framebuffers;
use crate::plan::SequencePlan;
use crate::scene::{MAX_EXPOSURE_STOPS, Sampling, Scene};
use crate::trace::Renderer;
use rayon::prelude::*;

/// Bins per stop of the histogram.
const BINS_PER_STOP: f32 = 64.0;
/// The histogram's range, stops around 1.
const STOPS: (i32, i32) = (-48, 48);
/// The share of the lit values kept at or below 1.
const PERCENTILE: f64 = 0.99;
/// The pass's size, as a fraction of the frame's.
const SHRINK: u32 = 8;

/// The exposure of `scene`'s render (its parts `parts`, their geometry from
/// `geometries`): the timeline's own, or with `exposure: "auto"` the one
/// chosen as the module says.
pub(super) fn resolve(scene: &Scene, parts: &[Part<'_>], geometries: &Geometries) -> Result<f32> {
    if !scene.output.auto_exposure {
        return Ok(scene.output.exposure);
    }
    let bins = ((STOPS.1 - STOPS.0) as f32 * BINS_PER_STOP) as usize;
    let mut histogram = vec![0_u64; bins];
    for part in parts {
        let small = Scene {
            width: (part.scene.width / SHRINK).max(16),
            height: (part.scene.height / SHRINK).max(16),
            samples: Sampling::Stratified(1),
            ..part.scene.clone()
        };
        let plan = SequencePlan::new(&small).map_err(|source| Error::Parameter {
            context: scene.name.clone(),
            source,
        })?;
        let renderer = Renderer::new(&small, &geometries.of(&small)?, plan);
        let counts = (1..=small.frames)
            .into_par_iter()
            .map(|frame| {
                let film = Framebuffers::rendered(&renderer, &renderer.plan().frame(&small, frame));
                let mut counts = vec![0_u64; bins];
                let pixels = film.color.chunks_exact(film.models).zip(&film.alpha);
                for (models, _) in pixels.filter(|(_, a)| **a > 0.0) {
                    for value in models.iter().map(|c| c.max_element()) {
                        if let Some(bin) = bin(value, bins) {
                            counts[bin] += 1;
                        }
                    }
                }
                counts
            })
            .reduce(|| vec![0; bins], add);
        histogram = add(histogram, counts);
    }
    Ok(exposure(&histogram))
}

/// The histogram bin of a lit value, None for an unlit one.
fn bin(value: f32, bins: usize) -> Option<usize> {
    if value.is_nan() || value <= 0.0 {
        return None;
    }
    let position = (value.log2() - STOPS.0 as f32) * BINS_PER_STOP;
    Some((position.max(0.0) as usize).min(bins - 1))
}

fn add(mut a: Vec<u64>, b: Vec<u64>) -> Vec<u64> {
    a.iter_mut().zip(b).for_each(|(a, b)| *a += b);
    a
}

/// The exposure, in 1/100 stops, that puts the [`PERCENTILE`] of the
/// histogram's values at 1, within the range the key itself takes
/// (±[`MAX_EXPOSURE_STOPS`]: the manifest recorded ±47.98 for values near
/// f32's ends, which no timeline could give); 0 for an empty histogram.
fn exposure(histogram: &[u64]) -> f32 {
    let total: u64 = histogram.iter().sum();
    if total == 0 {
        return 0.0;
    }
    let wanted = (total as f64 * PERCENTILE).ceil() as u64;
    let mut seen = 0;
    let bin = histogram
        .iter()
        .position(|&count| {
            seen += count;
            seen >= wanted
        })
        .unwrap_or(histogram.len() - 1);
    // The bin's upper edge: the percentile is at or below it.
    let stops = STOPS.0 as f32 + (bin + 1) as f32 / BINS_PER_STOP;
    ((-stops * 100.0).round() / 100.0).clamp(-MAX_EXPOSURE_STOPS, MAX_EXPOSURE_STOPS)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn histogram_of(values: &[f32]) -> Vec<u64> {
        let bins = ((STOPS.1 - STOPS.0) as f32 * BINS_PER_STOP) as usize;
        let mut histogram = vec![0; bins];
        values
            .iter()
            .filter_map(|&v| bin(v, bins))
            .for_each(|b| histogram[b] += 1);
        histogram
    }

    #[test]
    fn the_99th_percentile_lands_at_one() {
        // 990 values of 0.25 and 10 of 8: the 99th percentile is 0.25, two
        // stops below 1.
        let mut values = vec![0.25_f32; 990];
        values.extend([8.0; 10]);
        assert_eq!(exposure(&histogram_of(&values)), 1.98);
        // One more bright value moves it to 8: three stops down.
        values.push(8.0);
        values.extend([8.0; 10]);
        assert_eq!(exposure(&histogram_of(&values)), -3.02);
    }

    #[test]
    fn unlit_and_extreme_values_are_handled() {
        assert_eq!(exposure(&histogram_of(&[0.0, -1.0, f32::NAN])), 0.0);
        let huge = exposure(&histogram_of(&[f32::MAX; 4]));
        let tiny = exposure(&histogram_of(&[f32::MIN_POSITIVE; 4]));
        assert_eq!((huge, tiny), (-MAX_EXPOSURE_STOPS, MAX_EXPOSURE_STOPS));
    }
}
