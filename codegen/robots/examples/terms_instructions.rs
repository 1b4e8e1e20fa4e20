//! A fixed workload for instruction counting: 64 000 calls of the Panda's (else arm7's)
//! fused `terms` on a ring of 64 random states (those of `benches/model_terms.rs`).
//! `valgrind --tool=callgrind target/release/examples/terms_instructions` gives a
//! load-independent figure: divide the `terms` function's inclusive instructions by
//! 64 000 (`callgrind_annotate --inclusive=yes`).

use std::hint::black_box;

use robot_model::{RobotModel, Terms};

/// Deterministic pseudo-random states in [−1.5, 1.5] (the benchmark's generator).
fn states<const N: usize>(count: usize) -> Vec<([f64; N], [f64; N])> {
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
    };
    (0..count)
        .map(|_| {
            let mut q = [0.0; N];
            let mut dq = [0.0; N];
            q.iter_mut().for_each(|x| *x = next());
            dq.iter_mut().for_each(|x| *x = next());
            (q, dq)
        })
        .collect()
}

/// Calls `terms` 1000 times on each state; returns a checksum so nothing is elided.
#[inline(never)]
fn workload<R: RobotModel<N>, const N: usize>(model: &R) -> f64 {
    let states = states::<N>(64);
    let mut terms = Terms::<N>::default();
    let mut checksum = 0.0;
    for _ in 0..1000 {
        for (q, dq) in &states {
            model.terms(black_box(q), black_box(dq), &mut terms);
            checksum += black_box(&terms).mass_matrix[0][0];
        }
    }
    checksum
}

fn main() {
    #[cfg(example_robot_data)]
    let checksum = workload(&robots::panda::Model);
    #[cfg(not(example_robot_data))]
    let checksum = workload(&robots::arm7::Model);
    println!("checksum {checksum}");
}
