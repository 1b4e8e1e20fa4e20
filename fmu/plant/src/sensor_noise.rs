//! Seeded Gaussian sensor noise whose whole generator state is four u64 words, so that it
//! travels in the FMU state bit for bit: xoshiro256** (Blackman & Vigna 2018) seeded by
//! SplitMix64, normal deviates by the Box–Muller transform.
//!
//! Hand-written rather than taken from `rand`/`rand_distr`: the plant must save, restore
//! and serialize the exact generator state as plain numbers inside the FMU state, and
//! those crates' distributions do not guarantee value stability across versions.

/// xoshiro256** generator state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoiseGenerator {
    state: [u64; 4],
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl NoiseGenerator {
    /// The generator for `seed` (every seed, including 0, gives a valid non-zero state).
    pub fn from_seed(seed: i64) -> Self {
        let mut x = seed as u64;
        NoiseGenerator {
            state: [
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
            ],
        }
    }

    /// The raw state words (for the FMU state).
    pub fn words(&self) -> [u64; 4] {
        self.state
    }

    /// A generator from [`NoiseGenerator::words`]; `None` for the all-zero state, which
    /// xoshiro cannot leave.
    pub fn from_words(state: [u64; 4]) -> Option<Self> {
        (state != [0; 4]).then_some(NoiseGenerator { state })
    }

    /// Next 64 random bits (xoshiro256**).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1]: 53 random bits, never 0 (so that ln u is finite).
    fn uniform_open_closed(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Two independent standard normal deviates (Box–Muller: √(−2 ln u₁) (cos, sin) 2πu₂).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let radius = (-2.0 * self.uniform_open_closed().ln()).sqrt();
        let angle = std::f64::consts::TAU * self.uniform_open_closed();
        let (s, c) = angle.sin_cos();
        (radius * c, radius * s)
    }

    /// Fills `out` with standard normal deviates (pairs; an odd last one discards its partner).
    pub fn fill_normal(&mut self, out: &mut [f64]) {
        for pair in out.chunks_mut(2) {
            let (a, b) = self.normal_pair();
            pair[0] = a;
            if let Some(second) = pair.get_mut(1) {
                *second = b;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro256starstar_matches_the_reference_sequence() {
        // Reference implementation (prng.di.unimi.it) from state {1, 2, 3, 4}.
        let mut g = NoiseGenerator::from_words([1, 2, 3, 4]).unwrap();
        let first: Vec<u64> = (0..3).map(|_| g.next_u64()).collect();
        assert_eq!(first, [11520, 0, 1509978240]);
    }

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut g = NoiseGenerator::from_seed(7);
        let mut x = vec![0.0; 200_000];
        g.fill_normal(&mut x);
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (x.len() - 1) as f64;
        assert!(
            mean.abs() < 0.01 && (var - 1.0).abs() < 0.01,
            "mean {mean}, var {var}"
        );
    }
}
