//! The worst linear error as a fraction of max(1, reference value), issue
//! 15's accuracy measure, split by where it falls: on the rim (the
//! silhouette) or elsewhere.
//!
//! It reads the linear framebuffers, not the 8-bit images: a highlight
//! above 1 that both images clip to white still counts. Dividing by
//! max(1, value) makes it an absolute error where the value is at most 1
//! (most of a frame) and a relative one in the highlights above 1.

use glam::Vec3;

/// The worst relative error of one image (or a run of frames) against its
/// reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RelativeError {
    /// The worst over rim pixels: those the reference covers in part
    /// (0 < α < 1) or the test covers otherwise than the reference.
    pub rim: f64,
    /// The worst over every other pixel (the background included, where
    /// both images are black).
    pub interior: f64,
}

impl RelativeError {
    /// The worst of any pixel.
    pub fn worst(&self) -> f64 {
        self.rim.max(self.interior)
    }

    /// The worse of `self` and `other` in each region (frames of a run).
    pub fn max(self, other: RelativeError) -> RelativeError {
        RelativeError {
            rim: self.rim.max(other.rim),
            interior: self.interior.max(other.interior),
        }
    }
}

/// The largest |test − reference| / max(1, reference) over every channel
/// of every pixel, in each region. The slices are one colour and one
/// coverage (alpha) per pixel, the same pixels in both images.
///
/// # Panics
/// If the slices differ in length (the caller renders both images at the
/// scene's resolution).
pub fn relative_error(reference: (&[Vec3], &[f32]), test: (&[Vec3], &[f32])) -> RelativeError {
    let ((reference, reference_alpha), (test, test_alpha)) = (reference, test);
    assert!(
        reference.len() == test.len()
            && reference_alpha.len() == reference.len()
            && test_alpha.len() == test.len(),
        "image sizes differ"
    );
    let mut worst = RelativeError::default();
    let pixels = reference
        .iter()
        .zip(test)
        .zip(reference_alpha.iter().zip(test_alpha));
    for ((&r, &t), (&r_alpha, &t_alpha)) in pixels {
        let error = channel_errors(r, t);
        let rim = (0.0 < r_alpha && r_alpha < 1.0) || r_alpha != t_alpha;
        let region = if rim {
            &mut worst.rim
        } else {
            &mut worst.interior
        };
        *region = region.max(error);
    }
    worst
}

/// The largest of the three channels' |t − r| / max(1, r), in f64.
fn channel_errors(reference: Vec3, test: Vec3) -> f64 {
    (0..3)
        .map(|c| {
            let (r, t) = (f64::from(reference[c]), f64::from(test[c]));
            (t - r).abs() / r.max(1.0)
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_no_error() {
        let colour = [Vec3::new(0.2, 3.0, 0.0), Vec3::ZERO];
        let alpha = [1.0, 0.5];
        let error = relative_error((&colour, &alpha), (&colour, &alpha));
        assert_eq!(error, RelativeError::default());
        assert_eq!(error.worst(), 0.0);
    }

    #[test]
    fn max_takes_each_region_worst() {
        let a = RelativeError {
            rim: 0.5,
            interior: 0.1,
        };
        let b = RelativeError {
            rim: 0.2,
            interior: 0.3,
        };
        assert_eq!(
            a.max(b),
            RelativeError {
                rim: 0.5,
                interior: 0.3
            }
        );
    }
}
