//! A 64-bit hash for everything that must be random-looking yet repeatable:
//! sample positions, the tests' random numbers, synthetic test data.

/// SplitMix64's finaliser: a fast, well-mixed 64-bit hash. Applied to a
/// counter stepped by 0x9E37_79B9_7F4A_7C15 it is the SplitMix64 generator
/// (the tests' deterministic random numbers).
#[inline]
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::mix;

    #[test]
    fn the_first_outputs_of_splitmix64_from_seed_zero() {
        // The reference values of SplitMix64 seeded with 0 (Vigna's
        // splitmix64.c): the generator is the counter stepped by the golden
        // gamma, finalised by `mix`.
        let gamma = 0x9E37_79B9_7F4A_7C15u64;
        assert_eq!(mix(gamma), 0xE220_A839_7B1D_CDAF);
        assert_eq!(mix(gamma.wrapping_mul(2)), 0x6E78_9E6A_A1B9_65F4);
    }
}
