//! The multi-task configurations shared by the `hierarchy_step` bench and the
//! `hierarchy_steps` example (instruction counts): each builds the controller with targets
//! 2 cm from the current frame positions and hands it, with q and q̇, to `run`.

#![allow(dead_code)] // each user takes what it needs

use control::{
    HierarchySpec, MultiTaskController, MultiTaskParams, SingleFrameTree, TaskGains, TaskSpace,
    TaskSpec,
};
use robot_model::{TreeModel, TreeTerms};

/// What a configuration hands over: the controller and the state it is stepped at.
pub trait Run {
    /// Step (or bench) `controller` at `q`, `dq`.
    fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
        &mut self,
        name: &str,
        controller: MultiTaskController<R, N, F>,
        q: [f64; N],
        dq: [f64; N],
    );
}

fn task(name: &str, space: TaskSpace, kp: f64) -> TaskSpec {
    TaskSpec {
        name: name.to_owned(),
        space,
        gains: TaskGains::critically_damped(kp),
        weight: 1.0,
    }
}

fn posture(joints: usize) -> TaskSpace {
    TaskSpace::JointPosture {
        joints: (0..joints).collect(),
    }
}

fn pose(frame: usize) -> TaskSpace {
    TaskSpace::Pose {
        frame,
        mask: [true; 6],
    }
}

/// The controller of `levels` on `model` at q, targets 2 cm from the frames, q̇ fixed.
fn configure<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
    runner: &mut impl Run,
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
    let Ok(mut controller) =
        MultiTaskController::new(model.clone(), HierarchySpec { levels }, params)
    else {
        panic!("{name}: invalid hierarchy");
    };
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
    runner.run(name, controller, q, dq);
}

/// arm7: 6-D pose of the tool, then the posture (2 levels).
pub fn arm7(runner: &mut impl Run) {
    configure(
        runner,
        "hierarchy_step_arm7_pose_posture",
        SingleFrameTree(robots::arm7::Model),
        vec![
            vec![task("tool", pose(0), 400.0)],
            vec![task("posture", posture(7), 25.0)],
        ],
        [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
    );
}

/// The 14-DOF spatial tree: two tips' poses, then the posture (3 levels).
pub fn spatial_tree(runner: &mut impl Run) {
    configure(
        runner,
        "hierarchy_step_spatial_tree_pose_pose_posture",
        robots::spatial_tree::Model,
        vec![
            vec![task("tip_1", pose(0), 400.0)],
            vec![task("tip_2", pose(1), 400.0)],
            vec![task("posture", posture(14), 25.0)],
        ],
        std::array::from_fn(|i| 0.3 * ((i as f64) * 1.7).sin() + 0.2),
    );
}

/// Baxter's 15-DOF tree (fingers locked): both hands' poses, then the posture (3 levels).
#[cfg(example_robot_data)]
pub fn baxter(runner: &mut impl Run) {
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
    configure(
        runner,
        "hierarchy_step_baxter_pose_pose_posture",
        robots::baxter::Model,
        vec![
            vec![task("left", pose(0), 400.0)],
            vec![task("right", pose(1), 400.0)],
            vec![task("posture", posture(15), 25.0)],
        ],
        q,
    );
}
