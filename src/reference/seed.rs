//! Per-chunk random streams. Chunk k of a run draws from its own generator, seeded from a
//! hash of (run seed, k), so a chunk's photons do not depend on which thread runs it or in
//! which order: the result is bit-identical for any thread count (design.md, "Output must not
//! depend on the thread count").

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijection on u64 that turns
/// neighbouring inputs into unrelated outputs.
pub(crate) fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// The generator of chunk `chunk` in a run seeded with `seed`. For a fixed seed distinct
/// chunks get distinct seeds, because both steps are bijections.
pub(crate) fn chunk_rng(seed: u64, chunk: u64) -> Pcg64Mcg {
    Pcg64Mcg::seed_from_u64(splitmix64(splitmix64(seed).wrapping_add(chunk)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn chunks_and_seeds_give_different_streams() {
        let first = |seed, chunk| chunk_rng(seed, chunk).random::<u64>();
        assert_eq!(first(1, 0), first(1, 0));
        assert_ne!(first(1, 0), first(1, 1));
        assert_ne!(first(1, 0), first(2, 0));
        assert_ne!(first(1, 1), first(2, 0), "seed + chunk must not alias");
    }
}
