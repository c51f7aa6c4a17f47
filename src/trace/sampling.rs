//! Deterministic stratified sample positions within a pixel.
//!
//! Every position is a pure function of (seed, pixel, sample index), so a
//! frame's bytes do not depend on the thread count or on the order in which
//! tiles are traced.

use crate::math::mix;

/// A uniform number in [0, 1) from the top 24 bits of a hash.
#[inline]
fn unit(hash: u64) -> f32 {
    (hash >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// The hash of one pixel under one seed.
#[inline]
pub fn pixel_hash(seed: u64, x: u32, y: u32) -> u64 {
    mix(seed ^ mix((u64::from(y) << 32) | u64::from(x)))
}

/// The offset in [0, 1)² of sample `k` of `n` in the pixel with `hash`.
///
/// One sample is the pixel centre. A square count is a jittered grid; any
/// other count is stratified in x and in y separately (N-rooks: sample k
/// takes x stratum k and a shuffled y stratum), so that every row and column
/// of strata holds one sample.
#[inline]
pub fn sample_offset(hash: u64, k: u32, n: u32) -> (f32, f32) {
    if n == 1 {
        return (0.5, 0.5);
    }
    let jitter = mix(hash.wrapping_add(u64::from(k).wrapping_mul(0x9e37_79b9_7f4a_7c15)));
    let (jx, jy) = (unit(jitter), unit(mix(jitter)));
    let side = (n as f32).sqrt() as u32;
    if side * side == n {
        let (sx, sy) = (k % side, k / side);
        return (
            (sx as f32 + jx) / side as f32,
            (sy as f32 + jy) / side as f32,
        );
    }
    // A shuffle of the y strata: k ↦ (a·k + b) mod n with a coprime to n.
    let a = coprime_multiplier(n, hash);
    let sy = (u64::from(a) * u64::from(k) + (hash >> 16) % u64::from(n)) % u64::from(n);
    ((k as f32 + jx) / n as f32, (sy as f32 + jy) / n as f32)
}

/// A multiplier coprime to `n`, chosen from the hash.
fn coprime_multiplier(n: u32, hash: u64) -> u32 {
    let gcd = |mut a: u32, mut b: u32| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let start = (hash % u64::from(n)) as u32;
    (0..n)
        .map(|i| (start + i) % n)
        .find(|&a| a > 0 && gcd(a, n) == 1)
        .unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strata_filled(n: u32, axis: impl Fn((f32, f32)) -> f32) -> bool {
        let hash = pixel_hash(7, 3, 4);
        let mut seen = vec![false; n as usize];
        for k in 0..n {
            let v = axis(sample_offset(hash, k, n));
            assert!((0.0..1.0).contains(&v));
            seen[(v * n as f32) as usize] = true;
        }
        seen.iter().all(|&s| s)
    }

    #[test]
    fn one_sample_is_the_centre() {
        assert_eq!(sample_offset(pixel_hash(1, 2, 3), 0, 1), (0.5, 0.5));
    }

    #[test]
    fn non_square_counts_are_stratified_on_both_axes() {
        for n in [2, 3, 5, 6, 12, 64 + 1] {
            assert!(strata_filled(n, |p| p.0), "x, n = {n}");
            assert!(strata_filled(n, |p| p.1), "y, n = {n}");
        }
    }

    #[test]
    fn square_counts_fill_every_cell() {
        let hash = pixel_hash(0, 10, 10);
        let mut cells = [false; 16];
        for k in 0..16 {
            let (x, y) = sample_offset(hash, k, 16);
            cells[(y * 4.0) as usize * 4 + (x * 4.0) as usize] = true;
        }
        assert!(cells.iter().all(|&c| c));
    }

    #[test]
    fn positions_depend_on_the_seed_and_pixel_only() {
        assert_eq!(
            sample_offset(pixel_hash(5, 1, 2), 3, 4),
            sample_offset(pixel_hash(5, 1, 2), 3, 4)
        );
        assert_ne!(
            sample_offset(pixel_hash(5, 1, 2), 3, 4),
            sample_offset(pixel_hash(6, 1, 2), 3, 4)
        );
    }
}
