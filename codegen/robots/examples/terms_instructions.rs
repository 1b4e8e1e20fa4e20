//! A fixed workload for instruction counting: calls of a generated function on a ring of
//! 64 random states (those of `benches/model_terms.rs`, from `benches/support`).
//!
//! `terms_instructions [FUNCTION CALLS]`: FUNCTION is `terms` (the default: the Panda's fused
//! terms, arm7's without `EXAMPLE_ROBOT_DATA_DIR` at build time), `forward_dynamics` (same
//! robot) or `tree_terms` (iCub's whole tree, 5 frames; needs `EXAMPLE_ROBOT_DATA_DIR`);
//! CALLS defaults to 64 000. `tests/bench_instructions.sh` runs it under callgrind with
//! 1 000 and 11 000 calls and prints the difference per call, a load-independent figure.

use std::hint::black_box;
use std::process::ExitCode;

use robot_model::{RobotModel, Terms};

#[path = "../benches/support/mod.rs"]
mod support;

/// Calls `terms` `calls` times round the states; returns a checksum so nothing is elided.
#[inline(never)]
fn terms_workload<R: RobotModel<N>, const N: usize>(model: &R, calls: usize) -> f64 {
    let states = support::states::<N, 2>(64);
    let mut terms = Terms::<N>::default();
    let mut checksum = 0.0;
    for [q, dq] in states.iter().cycle().take(calls) {
        model.terms(black_box(q), black_box(dq), &mut terms);
        checksum += black_box(&terms).mass_matrix[0][0];
    }
    checksum
}

/// Calls `forward_dynamics` `calls` times round the states (q, q̇ and τ each in [−1.5, 1.5]).
#[inline(never)]
fn forward_dynamics_workload<R: RobotModel<N>, const N: usize>(model: &R, calls: usize) -> f64 {
    let states = support::states::<N, 3>(64);
    let mut ddq = [0.0; N];
    let mut checksum = 0.0;
    for [q, dq, tau] in states.iter().cycle().take(calls) {
        model.forward_dynamics(black_box(q), black_box(dq), black_box(tau), &mut ddq);
        checksum += black_box(&ddq)[0];
    }
    checksum
}

/// Calls iCub's `tree_terms` `calls` times round the states.
#[cfg(example_robot_data)]
#[inline(never)]
fn tree_terms_workload(calls: usize) -> f64 {
    use robots::icub::{tree_terms, DOF, FRAMES};
    let states = support::states::<DOF, 2>(64);
    let mut terms = robot_model::TreeTerms::<DOF, FRAMES>::default();
    let mut checksum = 0.0;
    for [q, dq] in states.iter().cycle().take(calls) {
        tree_terms(black_box(q), black_box(dq), &mut terms);
        checksum += black_box(&terms).mass_matrix[0][0];
    }
    checksum
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let function = args.first().map_or("terms", String::as_str);
    let calls = match args.get(1).map(|n| n.parse::<usize>()) {
        None => 64_000,
        Some(Ok(n)) => n,
        Some(Err(error)) => {
            eprintln!("terms_instructions: CALLS must be a count: {error}");
            return ExitCode::from(2);
        }
    };
    #[cfg(example_robot_data)]
    let model = robots::panda::Model;
    #[cfg(not(example_robot_data))]
    let model = robots::arm7::Model;
    let checksum = match function {
        "terms" => terms_workload(&model, calls),
        "forward_dynamics" => forward_dynamics_workload(&model, calls),
        #[cfg(example_robot_data)]
        "tree_terms" => tree_terms_workload(calls),
        other => {
            eprintln!("terms_instructions: unknown function {other:?} (terms, forward_dynamics, tree_terms)");
            return ExitCode::from(2);
        }
    };
    println!("checksum {checksum}");
    ExitCode::SUCCESS
}
