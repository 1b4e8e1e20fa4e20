//! Shared by the robots crate's tests: a deterministic, dependency-free random source.

/// xorshift64* in [lo, hi): deterministic, dependency-free.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    }

    /// N draws in [−amplitude, amplitude), in order.
    pub fn vector<const N: usize>(&mut self, amplitude: f64) -> [f64; N] {
        std::array::from_fn(|_| self.uniform(-amplitude, amplitude))
    }
}
