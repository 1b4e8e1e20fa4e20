//! One multi-task control step (tree model terms + every task's rows + the strict
//! hierarchy + limits): two levels (6-D pose, posture) on arm7, and three levels (6-D,
//! 6-D, posture) on Baxter's 15-DOF tree (with EXAMPLE_ROBOT_DATA_DIR) and on the 14-DOF
//! spatial tree. The configurations are in `support` (shared with the `hierarchy_steps`
//! example that counts instructions).

mod support;

use control::MultiTaskController;
use criterion::{criterion_group, criterion_main, Criterion};
use robot_model::TreeModel;

struct Bench<'c>(&'c mut Criterion);

impl support::Run for Bench<'_> {
    fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
        &mut self,
        name: &str,
        mut controller: MultiTaskController<R, N, F>,
        q: [f64; N],
        dq: [f64; N],
    ) {
        let mut out = controller.new_outputs();
        self.0.bench_function(name, |b| {
            b.iter(|| {
                let result = controller.step(
                    1e-3,
                    std::hint::black_box(&q),
                    std::hint::black_box(&dq),
                    std::hint::black_box(&mut out),
                );
                std::hint::black_box(result).expect("step");
            })
        });
    }
}

fn hierarchy_steps(c: &mut Criterion) {
    let mut bench = Bench(c);
    support::arm7(&mut bench);
    support::spatial_tree(&mut bench);
    #[cfg(example_robot_data)]
    support::baxter(&mut bench);
}

criterion_group!(benches, hierarchy_steps);
criterion_main!(benches);
