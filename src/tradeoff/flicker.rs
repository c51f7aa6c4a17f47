//! Temporal stability over a run of frames: how far each frame-to-frame
//! change of an image sequence strays from the reference's change.
//!
//! For frames t − 1 and t, every channel of every pixel of the 8-bit
//! (displayed) images gives |(test_t − test_t−1) − (reference_t −
//! reference_t−1)| levels. A configuration whose noise moves from frame to
//! frame (or whose highlight jumps between pixels) flickers even where each
//! frame on its own is accurate; one whose error is the same every frame
//! does not. Flicker is the mean and the largest of these over all pairs.

/// The flicker of a sequence against its reference, in 8-bit levels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flicker {
    /// The mean over every channel of every pixel of every pair of frames.
    pub mean: f64,
    /// The largest (up to 510: one change of 255 against the opposite one).
    pub max: u16,
}

/// Flicker summed a pair of frames at a time, so that a sequence need not
/// be held in memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FlickerSum {
    sum: u64,
    count: u64,
    max: u16,
}

impl FlickerSum {
    /// Add the change from `previous` to `current` of the test images
    /// against the same change of the reference images.
    ///
    /// # Panics
    /// If the four images differ in size.
    pub fn add(&mut self, reference: (&[u8], &[u8]), test: (&[u8], &[u8])) {
        let ((r0, r1), (t0, t1)) = (reference, test);
        assert!(
            [r1.len(), t0.len(), t1.len()]
                .iter()
                .all(|&n| n == r0.len()),
            "image sizes differ"
        );
        let channels = r0.iter().zip(r1).zip(t0.iter().zip(t1));
        for ((&r0, &r1), (&t0, &t1)) in channels {
            let reference_change = i32::from(r1) - i32::from(r0);
            let test_change = i32::from(t1) - i32::from(t0);
            // At most 510, so it fits.
            let stray = (test_change - reference_change).unsigned_abs() as u16;
            self.sum += u64::from(stray);
            self.max = self.max.max(stray);
        }
        self.count += r0.len() as u64;
    }

    /// The flicker so far; None before any pair of frames with pixels.
    pub fn flicker(&self) -> Option<Flicker> {
        (self.count > 0).then(|| Flicker {
            mean: self.sum as f64 / self.count as f64,
            max: self.max,
        })
    }
}

/// The flicker of the image sequence `test` against `reference` (frame by
/// frame, the same length); None for fewer than two frames.
pub fn flicker(reference: &[Vec<u8>], test: &[Vec<u8>]) -> Option<Flicker> {
    assert_eq!(
        reference.len(),
        test.len(),
        "sequences of different lengths"
    );
    let mut sum = FlickerSum::default();
    for (r, t) in reference.windows(2).zip(test.windows(2)) {
        sum.add((&r[0], &r[1]), (&t[0], &t[1]));
    }
    sum.flicker()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_frame_has_no_flicker_to_measure() {
        assert_eq!(flicker(&[vec![1, 2, 3]], &[vec![4, 5, 6]]), None);
    }

    #[test]
    fn a_constant_error_does_not_flicker() {
        // The test is 40 levels off every frame, the reference moves.
        let reference: Vec<Vec<u8>> = (0..5).map(|t| vec![10 * t, 100, 7]).collect();
        let test: Vec<Vec<u8>> = reference
            .iter()
            .map(|frame| frame.iter().map(|&v| v + 40).collect())
            .collect();
        let flicker = flicker(&reference, &test).unwrap();
        assert_eq!((flicker.mean, flicker.max), (0.0, 0));
    }

    #[test]
    fn the_largest_stray_is_a_full_swing_each_way() {
        let reference = [vec![0u8], vec![255]];
        let test = [vec![255u8], vec![0]];
        assert_eq!(flicker(&reference, &test).unwrap().max, 510);
    }
}
