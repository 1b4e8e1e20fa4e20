//! One multi-task control step (tree model terms + every task's rows + the strict
//! hierarchy + limits): two levels (6-D pose, posture) on arm7, and three levels (6-D,
//! 6-D, posture) on Baxter's 15-DOF tree (with EXAMPLE_ROBOT_DATA_DIR) and on the 14-DOF
//! spatial tree.

use control::{
    HierarchySpec, MultiTaskController, MultiTaskParams, SingleFrameTree, TaskGains, TaskSpace,
    TaskSpec,
};
use criterion::{criterion_group, criterion_main, Criterion};
use robot_model::{TreeModel, TreeTerms};

fn task(name: &str, space: TaskSpace, kp: f64) -> TaskSpec {
    TaskSpec {
        name: name.to_owned(),
        space,
        gains: TaskGains::critically_damped(kp),
        weight: 1.0,
    }
}

fn posture<const N: usize>() -> TaskSpace {
    TaskSpace::JointPosture {
        joints: (0..N).collect(),
    }
}

fn pose(frame: usize) -> TaskSpace {
    TaskSpace::Pose {
        frame,
        mask: [true; 6],
    }
}

/// Bench `levels` on `model` at q (targets 2 cm from the current frame positions).
fn bench<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
    c: &mut Criterion,
    name: &str,
    model: R,
    levels: Vec<Vec<TaskSpec>>,
    q: [f64; N],
) {
    let level_count = levels.len();
    let params = MultiTaskParams {
        tau_rate_max: [1e4; N],
        ..MultiTaskParams::unlimited(level_count)
    };
    let mut controller = MultiTaskController::new(model.clone(), HierarchySpec { levels }, params)
        .expect("valid hierarchy");
    let mut terms = TreeTerms::<N, F>::default();
    model.tree_terms(&q, &[0.0; N], &mut terms);
    for reference in controller.references_mut() {
        reference.joint_position = q;
    }
    for frame in 0..F.min(controller.references().len()) {
        let p = terms.poses[frame].position;
        controller.references_mut()[frame].position = [p[0] + 0.02, p[1], p[2] - 0.02];
    }
    let dq: [f64; N] = std::array::from_fn(|i| 0.1 * ((i as f64) * 0.7).sin());
    let mut out = controller.new_outputs();
    c.bench_function(name, |b| {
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

fn hierarchy_steps(c: &mut Criterion) {
    bench(
        c,
        "hierarchy_step_arm7_pose_posture",
        SingleFrameTree(robots::arm7::Model),
        vec![
            vec![task("tool", pose(0), 400.0)],
            vec![task("posture", posture::<7>(), 25.0)],
        ],
        [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
    );
    bench(
        c,
        "hierarchy_step_spatial_tree_pose_pose_posture",
        robots::spatial_tree::Model,
        vec![
            vec![task("tip_1", pose(0), 400.0)],
            vec![task("tip_2", pose(1), 400.0)],
            vec![task("posture", posture::<14>(), 25.0)],
        ],
        std::array::from_fn(|i| 0.3 * ((i as f64) * 1.7).sin() + 0.2),
    );
    #[cfg(example_robot_data)]
    {
        let mut q = [0.0; 15];
        for (i, name) in <robots::baxter::Model as robot_model::RobotModel<15>>::JOINT_NAMES
            .iter()
            .enumerate()
        {
            q[i] = match name.rsplit('_').next() {
                Some("s1") => -0.55,
                Some("e1") => 1.28,
                Some("w1") => 0.26,
                _ => 0.0,
            };
        }
        bench(
            c,
            "hierarchy_step_baxter_pose_pose_posture",
            robots::baxter::Model,
            vec![
                vec![task("left", pose(0), 400.0)],
                vec![task("right", pose(1), 400.0)],
                vec![task("posture", posture::<15>(), 25.0)],
            ],
            q,
        );
    }
}

criterion_group!(benches, hierarchy_steps);
criterion_main!(benches);
