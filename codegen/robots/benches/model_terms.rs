//! Speed of the generated code: the fused `terms` and each term alone, per robot.
//!
//! Inputs vary per iteration (a small ring of random states) so the compiler cannot
//! hoist the work, and outputs go through `black_box`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use robot_model::{Pose, RobotModel, Terms};

mod support;

fn bench_robot<R: RobotModel<N>, const N: usize>(c: &mut Criterion, model: R) {
    let states = support::states::<N, 2>(64);
    let mut group = c.benchmark_group(R::NAME);
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) % states.len();
        &states[k]
    };
    let mut terms = Terms::<N>::default();
    group.bench_function(BenchmarkId::new("terms (fused)", N), |b| {
        b.iter(|| {
            let [q, dq] = next();
            model.terms(black_box(q), black_box(dq), &mut terms);
            black_box(&terms);
        })
    });
    let mut pose = Pose::default();
    group.bench_function(BenchmarkId::new("forward_kinematics", N), |b| {
        b.iter(|| {
            model.forward_kinematics(black_box(&next()[0]), &mut pose);
            black_box(&pose);
        })
    });
    let mut jacobian = [[0.0; 6]; N];
    group.bench_function(BenchmarkId::new("jacobian", N), |b| {
        b.iter(|| {
            model.jacobian(black_box(&next()[0]), &mut jacobian);
            black_box(&jacobian);
        })
    });
    let mut mass = [[0.0; N]; N];
    group.bench_function(BenchmarkId::new("mass_matrix", N), |b| {
        b.iter(|| {
            model.mass_matrix(black_box(&next()[0]), &mut mass);
            black_box(&mass);
        })
    });
    let mut coriolis = [0.0; N];
    group.bench_function(BenchmarkId::new("coriolis", N), |b| {
        b.iter(|| {
            let [q, dq] = next();
            model.coriolis(black_box(q), black_box(dq), &mut coriolis);
            black_box(&coriolis);
        })
    });
    let mut gravity = [0.0; N];
    group.bench_function(BenchmarkId::new("gravity", N), |b| {
        b.iter(|| {
            model.gravity(black_box(&next()[0]), &mut gravity);
            black_box(&gravity);
        })
    });
    let mut jdqd = [0.0; 6];
    group.bench_function(BenchmarkId::new("jacobian_dot_qdot", N), |b| {
        b.iter(|| {
            let [q, dq] = next();
            model.jacobian_dot_qdot(black_box(q), black_box(dq), &mut jdqd);
            black_box(&jdqd);
        })
    });
    group.finish();
}

fn model_terms(c: &mut Criterion) {
    bench_robot(c, robots::arm7::Model);
    bench_robot(c, robots::two_link::Model);
    #[cfg(example_robot_data)]
    {
        bench_robot(c, robots::panda::Model);
        bench_robot(c, robots::ur5::Model);
    }
}

criterion_group!(benches, model_terms);
criterion_main!(benches);
