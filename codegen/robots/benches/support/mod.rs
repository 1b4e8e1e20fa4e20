//! Inputs shared by the benchmarks and the instruction-count example: one deterministic
//! ring of random states, so that every figure is measured on the same values.

/// `count` states of `K` vectors of `N` values each, pseudo-random in [−1.5, 1.5]
/// (xorshift64, fixed seed; filled vector by vector, value by value).
pub fn states<const N: usize, const K: usize>(count: usize) -> Vec<[[f64; N]; K]> {
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
    };
    (0..count)
        .map(|_| std::array::from_fn(|_| std::array::from_fn(|_| next())))
        .collect()
}
