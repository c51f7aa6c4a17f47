//! A monotone map from floats to 8-bit codes as a table indexed by the
//! float's top bits: what makes [`ToneMap::encoder`](super::ToneMap::encoder)
//! a read and a comparison per value.

/// Buckets per octave of linear value in an `Encoder` are 2^this: a
/// bucket is at most 2^-8 = 0.4% of its values wide, less than half the
/// closest two sRGB thresholds (0.9% apart, at the top of the range, where
/// sRGB is flattest relative to the value; the curves only spread them
/// further: `Curve::Filmic`'s x·f′(x) ≤ f(x)), so that a bucket holds at
/// most one threshold under any exposure.
const OCTAVE_BITS: u32 = 8;
/// A positive float's bits shifted right by this give its bucket.
const SHIFT: u32 = f32::MANTISSA_DIGITS - 1 - OCTAVE_BITS;

/// The codes of a monotone map from positive floats to 8-bit codes, by the
/// float's top bits: each bucket's code at its lower end and the least
/// value in it with the next code, from the bucket of 0 up.
pub(super) struct Buckets {
    /// For each bucket (bits >> SHIFT), from 0 to the bucket of the least
    /// value with code 255, the least value in it that has the next code,
    /// or NaN (no value compares above NaN) where the bucket has one code;
    /// and the code at its lower end. Side by side: one read per value.
    /// Starting at 0 rather than at the first bucket with a code (which
    /// makes the table 260 KB rather than 25 KB at exposure 0, filled once
    /// a frame in about 0.05 ms) makes the read at a value of 0, the
    /// background of most frames, an ordinary one rather than a branch:
    /// a fifth less time a value.
    pub(super) entries: Vec<(f32, u8)>,
}

impl Buckets {
    /// The buckets of `code`, which must be 0 at 0: from the bucket below
    /// the least value with code 1 to the bucket of the least with 255.
    /// None where that is not how `code` looks (an extreme exposure that
    /// puts several thresholds in one bucket, or no finite value at 255):
    /// the tone map's `Encoder` then evaluates `code` itself.
    pub(super) fn new(code: impl Fn(f32) -> u8) -> Option<Buckets> {
        let at = |bits: u32| code(f32::from_bits(bits));
        // The least bits in lo..=hi where the code reaches `k`, by bisection.
        let least = |k: u8, mut lo: u32, mut hi: u32| {
            if at(hi) < k {
                return None;
            }
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if at(mid) >= k { hi = mid } else { lo = mid + 1 }
            }
            Some(lo)
        };
        let max = f32::MAX.to_bits();
        let first = least(1, 1, max)?;
        let last = least(255, first, max)?;
        let base = (first - 1) >> SHIFT;
        let mut entries = Vec::with_capacity((last >> SHIFT) as usize + 1);
        entries.resize(base as usize, (f32::NAN, 0));
        for bucket in base..=last >> SHIFT {
            let (lo, hi) = (bucket << SHIFT, ((bucket + 1) << SHIFT) - 1);
            let low = at(lo);
            let step = match at(hi).checked_sub(low)? {
                0 => f32::NAN,
                1 => f32::from_bits(least(low + 1, lo, hi)?),
                _ => return None,
            };
            entries.push((step, low));
        }
        Some(Buckets { entries })
    }

    /// The code of `v`: 0 for NaN, negatives and zero.
    #[inline(always)]
    pub(super) fn code(&self, v: f32) -> u8 {
        // Zero and positive values below the 255 threshold's bucket are in
        // the table. Past it are values at 255 (infinity among them) and,
        // by their bits, every negative value and NaN, at 0; in a frame
        // those are runs (a highlight under `Clip`), so the branch is
        // rarely mispredicted.
        match self.entries.get((v.to_bits() >> SHIFT) as usize) {
            Some(&(step, low)) => low + u8::from(v >= step),
            None if v > 0.0 => 255,
            None => 0,
        }
    }
}
