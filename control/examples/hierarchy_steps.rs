//! The hierarchy bench's two configurations (`benches/hierarchy_step.rs`) run for STEPS
//! steps without timing, for instruction counts that do not depend on the machine's load
//! (valgrind's callgrind, difference of two STEPS), and each level's σ_min and damping.
//!
//! `cargo run --release -p control --example hierarchy_steps -- arm7|spatial_tree|baxter STEPS`
//! (baxter: with EXAMPLE_ROBOT_DATA_DIR set at build time)

use control::{
    HierarchySpec, MultiTaskController, MultiTaskParams, SingleFrameTree, TaskGains, TaskSpace,
    TaskSpec,
};
use robot_model::{TreeModel, TreeTerms};

fn task(name: &str, space: TaskSpace, kp: f64) -> TaskSpec {
    TaskSpec {
        name: name.to_owned(),
        space,
        gains: TaskGains::critically_damped(kp),
        weight: 1.0,
    }
}

fn pose(frame: usize) -> TaskSpace {
    TaskSpace::Pose {
        frame,
        mask: [true; 6],
    }
}

fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
    model: R,
    levels: Vec<Vec<TaskSpec>>,
    q: [f64; N],
    steps: usize,
) -> Result<(), control::ControlError> {
    let level_count = levels.len();
    let params = MultiTaskParams {
        tau_rate_max: [1e4; N],
        ..MultiTaskParams::unlimited(level_count)
    };
    let mut controller = MultiTaskController::new(model.clone(), HierarchySpec { levels }, params)
        .map_err(|_| control::ControlError::InvalidParameter {
            name: "hierarchy",
            reason: "invalid",
        })?;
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
    for _ in 0..steps {
        controller.step(
            1e-3,
            std::hint::black_box(&q),
            std::hint::black_box(&dq),
            &mut out,
        )?;
    }
    for (level, report) in out.levels.iter().enumerate() {
        println!(
            "level {}: sigma_min {:.3e}, damping^2 {:.3e}",
            level + 1,
            report.sigma_min,
            report.damping_squared
        );
    }
    Ok(())
}

fn main() -> Result<(), control::ControlError> {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "arm7".to_owned());
    let steps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(1000);
    match which.as_str() {
        #[cfg(example_robot_data)]
        "baxter" => {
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
            run(
                robots::baxter::Model,
                vec![
                    vec![task("left", pose(0), 400.0)],
                    vec![task("right", pose(1), 400.0)],
                    vec![task(
                        "posture",
                        TaskSpace::JointPosture {
                            joints: (0..15).collect(),
                        },
                        25.0,
                    )],
                ],
                q,
                steps,
            )
        }
        "spatial_tree" => run(
            robots::spatial_tree::Model,
            vec![
                vec![task("tip_1", pose(0), 400.0)],
                vec![task("tip_2", pose(1), 400.0)],
                vec![task(
                    "posture",
                    TaskSpace::JointPosture {
                        joints: (0..14).collect(),
                    },
                    25.0,
                )],
            ],
            std::array::from_fn(|i| 0.3 * ((i as f64) * 1.7).sin() + 0.2),
            steps,
        ),
        _ => run(
            SingleFrameTree(robots::arm7::Model),
            vec![
                vec![task("tool", pose(0), 400.0)],
                vec![task(
                    "posture",
                    TaskSpace::JointPosture {
                        joints: (0..7).collect(),
                    },
                    25.0,
                )],
            ],
            [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
            steps,
        ),
    }
}
