//! Speed of the generated forward and inverse dynamics, and of the whole-tree terms.
//!
//! `forward_dynamics` and `inverse_dynamics` per robot; `tree_terms` (every frame's pose,
//! J, J̇q̇ and M, c, g) of the spatial test tree and, with example-robot-data, of iCub's
//! whole tree (29 DOF, 5 frames). Inputs cycle through a ring of random states.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use robot_model::{RobotModel, TreeModel, TreeTerms};

mod support;

fn bench_dynamics<R: RobotModel<N>, const N: usize>(c: &mut Criterion, model: R) {
    let states = support::states::<N, 3>(64);
    let mut group = c.benchmark_group(R::NAME);
    let mut k = 0usize;
    let mut out = [0.0; N];
    group.bench_function(BenchmarkId::new("forward_dynamics", N), |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            let [q, dq, tau] = &states[k];
            model.forward_dynamics(black_box(q), black_box(dq), black_box(tau), &mut out);
            black_box(&out);
        })
    });
    group.bench_function(BenchmarkId::new("inverse_dynamics", N), |b| {
        b.iter(|| {
            k = (k + 1) % states.len();
            let [q, dq, ddq] = &states[k];
            model.inverse_dynamics(black_box(q), black_box(dq), black_box(ddq), &mut out);
            black_box(&out);
        })
    });
    group.finish();
}

fn bench_tree<R: TreeModel<N, F>, const N: usize, const F: usize>(c: &mut Criterion, model: R) {
    let states = support::states::<N, 3>(64);
    let mut group = c.benchmark_group(R::NAME);
    let mut k = 0usize;
    let mut terms = TreeTerms::<N, F>::default();
    group.bench_function(
        BenchmarkId::new(format!("tree_terms ({F} frames)"), N),
        |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                let [q, dq, _] = &states[k];
                model.tree_terms(black_box(q), black_box(dq), &mut terms);
                black_box(&terms);
            })
        },
    );
    group.finish();
}

fn tree_dynamics(c: &mut Criterion) {
    bench_dynamics(c, robots::arm7::Model);
    bench_dynamics(c, robots::spatial_tree::Model);
    bench_tree(c, robots::spatial_tree::Model);
    #[cfg(example_robot_data)]
    {
        bench_dynamics(c, robots::panda::Model);
        bench_dynamics(c, robots::icub::Model);
        bench_tree(c, robots::icub::Model);
    }
}

criterion_group!(benches, tree_dynamics);
criterion_main!(benches);
