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
pub(super) const SHIFT: u32 = f32::MANTISSA_DIGITS - 1 - OCTAVE_BITS;

/// Buckets of every float's bits, positive and negative, NaN and the
/// infinities among them.
const ALL_BUCKETS: usize = 1 << (32 - SHIFT);

/// One bucket: the codes of its values are `low` below `step` and `high`
/// from it on.
#[derive(Clone, Copy, Debug)]
pub(super) struct Entry {
    /// The least value in the bucket with code `high`, or NaN (no value
    /// compares above NaN) where the whole bucket has code `low`.
    pub(super) step: f32,
    /// The code of the bucket's values below `step`.
    pub(super) low: u8,
    /// The code of its values from `step` on.
    pub(super) high: u8,
}

/// The codes of a monotone map from positive floats to 8-bit codes, by the
/// float's top bits: each bucket's code at its lower end and the least
/// value in it with the next code.
pub(super) struct Buckets {
    /// Every bucket (bits >> SHIFT) of every float, 1 MB, filled once a
    /// frame in about 0.1 ms: a value costs one read and one comparison,
    /// with no bounds check (the index is below the length by its type)
    /// and no branch for zero (the background of most frames), values at
    /// 255, negatives, infinity or NaN, which each have their buckets.
    pub(super) entries: Box<[Entry; ALL_BUCKETS]>,
}

impl Buckets {
    /// The buckets of `code`, which must be 0 at 0: from the bucket below
    /// the least value with code 1 to the bucket of the least with 255;
    /// every larger finite value has 255, +∞ 255, NaN and the negatives 0.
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
        let one_code = |code: u8| Entry {
            step: f32::NAN,
            low: code,
            high: code,
        };
        // Zero and the negatives (bits from 2³¹ on), NaN, until replaced.
        let mut entries: Box<[Entry; ALL_BUCKETS]> = vec![one_code(0); ALL_BUCKETS]
            .into_boxed_slice()
            .try_into()
            .expect("ALL_BUCKETS entries");
        for bucket in (first - 1) >> SHIFT..=last >> SHIFT {
            let (lo, hi) = (bucket << SHIFT, ((bucket + 1) << SHIFT) - 1);
            let low = at(lo);
            entries[bucket as usize] = match at(hi).checked_sub(low)? {
                0 => one_code(low),
                1 => Entry {
                    step: f32::from_bits(least(low + 1, lo, hi)?),
                    low,
                    high: low + 1,
                },
                _ => return None,
            };
        }
        // Past the 255 threshold's bucket every finite value is at 255; the
        // bucket of +∞ holds the NaNs of the least payloads too.
        let infinity = f32::INFINITY.to_bits();
        for entry in &mut entries[(last >> SHIFT) as usize + 1..(infinity >> SHIFT) as usize] {
            *entry = one_code(255);
        }
        entries[(infinity >> SHIFT) as usize] = Entry {
            step: f32::INFINITY,
            low: 0,
            high: 255,
        };
        Some(Buckets { entries })
    }

    /// The code of `v`: 0 for NaN, negatives and zero, 255 for +∞.
    #[inline(always)]
    pub(super) fn code(&self, v: f32) -> u8 {
        let entry = self.entries[(v.to_bits() >> SHIFT) as usize];
        if v >= entry.step {
            entry.high
        } else {
            entry.low
        }
    }
}
