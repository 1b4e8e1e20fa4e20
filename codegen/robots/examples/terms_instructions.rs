//! A fixed workload for instruction counting: 64 000 calls of the Panda's (else arm7's)
//! fused `terms` on a ring of 64 random states (those of `benches/model_terms.rs`, from
//! `benches/support`).
//! `valgrind --tool=callgrind target/release/examples/terms_instructions` gives a
//! load-independent figure: divide the `terms` function's inclusive instructions by
//! 64 000 (`callgrind_annotate --inclusive=yes`).

use std::hint::black_box;

use robot_model::{RobotModel, Terms};

#[path = "../benches/support/mod.rs"]
mod support;

/// Calls `terms` 1000 times on each state; returns a checksum so nothing is elided.
#[inline(never)]
fn workload<R: RobotModel<N>, const N: usize>(model: &R) -> f64 {
    let states = support::states::<N, 2>(64);
    let mut terms = Terms::<N>::default();
    let mut checksum = 0.0;
    for _ in 0..1000 {
        for [q, dq] in &states {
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
