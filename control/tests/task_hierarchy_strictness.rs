//! Acceptance (issue 9): strict priority. On random states of chains and trees, the torque
//! τ_k of every level k moves no higher level i < k: ‖J_i M⁻¹ τ_k‖ ≤ 1e-9 ‖τ_k‖, with M⁻¹
//! from nalgebra's own Cholesky (not the controller's factor) and J_i rebuilt from the
//! model's Jacobians.

mod hierarchy_common;

use control::{MultiTaskController, MultiTaskParams, SingleFrameTree, TaskSpace};
use hierarchy_common::{
    orientation, pose, position, posture, random_reference, spec, task_rows, XorShift,
};
use nalgebra::{DMatrix, SMatrix};
use robot_model::{RobotModel, TreeModel, TreeTerms};

/// Worst ‖J_i M⁻¹ τ_k‖ / ‖τ_k‖ over levels k, higher levels i < k and `states` random states.
fn worst_leak<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
    model: R,
    levels: Vec<Vec<(&str, TaskSpace)>>,
    states: usize,
    seed: u64,
) -> ((f64, f64), usize) {
    let spec = spec(levels);
    let level_count = spec.levels.len();
    let mut controller = MultiTaskController::new(
        model.clone(),
        spec.clone(),
        MultiTaskParams::unlimited(level_count),
    )
    .expect("valid hierarchy");
    let mut out = controller.new_outputs();
    let mut rng = XorShift(seed);
    // (relative to ‖J_i M⁻¹‖‖τ_k‖, relative to ‖τ_k‖ alone)
    let mut worst = (0.0f64, 0.0f64);
    let mut damped_levels = 0;
    for _ in 0..states {
        let q: [f64; N] = std::array::from_fn(|i| {
            let limit = R::JOINT_LIMITS[i];
            let (lo, hi) = (limit.lower.max(-3.0), limit.upper.min(3.0));
            lo + (hi - lo) * rng.uniform()
        });
        let dq: [f64; N] = std::array::from_fn(|_| rng.symmetric(1.0));
        for reference in controller.references_mut() {
            *reference = random_reference(&mut rng);
        }
        controller
            .step(1e-3, &q, &dq, &mut out)
            .expect("a regular step");
        damped_levels += out
            .levels
            .iter()
            .filter(|l| l.damping_squared > 0.0)
            .count();
        let mut terms = TreeTerms::<N, F>::default();
        model.tree_terms(&q, &dq, &mut terms);
        let mass = SMatrix::<f64, N, N>::from_fn(|r, c| terms.mass_matrix[c][r]);
        let mass_inverse = mass.cholesky().expect("M positive definite").inverse();
        let rows: Vec<DMatrix<f64>> = spec
            .levels
            .iter()
            .map(|level| task_rows::<N, F>(level, &terms))
            .collect();
        for k in 1..level_count {
            let tau = controller.hierarchy().level_torque(k);
            let acceleration = DMatrix::from_column_slice(N, 1, (mass_inverse * tau).as_slice());
            for (i, rows_i) in rows.iter().enumerate().take(k) {
                let leak = (rows_i * &acceleration).norm();
                // The scale of J_i M⁻¹ τ: ‖J_i M⁻¹‖₂ ‖τ_k‖ (its round-off floor is ε times it).
                let mobility = rows_i * DMatrix::from_column_slice(N, N, mass_inverse.as_slice());
                let scale = mobility.singular_values().max() * tau.norm();
                // Acceptance, literally: ‖J_i M⁻¹ τ_k‖ ≤ 1e-9 ‖τ_k‖.
                assert!(
                    leak <= 1e-9 * tau.norm(),
                    "level {} torque moves level {} by {leak:e} (‖τ_k‖ {:e})",
                    k + 1,
                    i + 1,
                    tau.norm()
                );
                assert!(
                    leak <= 1e-9 * scale,
                    "level {} torque moves level {} by {leak:e} (‖J_i M⁻¹‖‖τ_k‖ {scale:e})",
                    k + 1,
                    i + 1,
                );
                worst.0 = worst.0.max(leak / scale.max(f64::MIN_POSITIVE));
                worst.1 = worst.1.max(leak / tau.norm().max(f64::MIN_POSITIVE));
            }
        }
    }
    (worst, damped_levels)
}

#[test]
fn chains_levels_never_move_higher_levels() {
    let (arm7, _) = worst_leak(
        SingleFrameTree(robots::arm7::Model),
        vec![
            vec![("tip_position", position(0, [true; 3]))],
            vec![("tip_roll", orientation(0, [false, false, true]))],
            vec![("shoulder", posture(&[0, 1]))],
            vec![("posture", posture(&[0, 1, 2, 3, 4, 5, 6]))],
        ],
        200,
        7,
    );
    let (planar, _) = worst_leak(
        SingleFrameTree(robots::planar_4dof::Model),
        vec![
            vec![("x", position(0, [true, false, false]))],
            vec![("y", position(0, [false, true, false]))],
            vec![("angle", orientation(0, [false, false, true]))],
            vec![("posture", posture(&[0, 1, 2, 3]))],
        ],
        200,
        11,
    );
    println!(
        "strictness, chains: worst ‖J_i M⁻¹ τ_k‖/(‖J_i M⁻¹‖‖τ_k‖) arm7 {:.2e}, planar_4dof {:.2e}; \
         /‖τ_k‖ alone: arm7 {:.2e}, planar_4dof {:.2e}",
        arm7.0, planar.0, arm7.1, planar.1
    );
    // docs/control.md: 1.6e-14 (arm7) and 3.6e-14 (planar 4R) of ‖τ_k‖.
    assert!(arm7.1 <= 1.6e-13 && planar.1 <= 3.6e-13);
    // docs/control.md: ≤ 6.3e-15 of ‖J_i M⁻¹‖ ‖τ_k‖.
    assert!(arm7.0 <= 6.3e-14 && planar.0 <= 6.3e-14);
}

#[test]
fn trees_levels_never_move_higher_levels_even_when_damped() {
    // Five levels on the 14-DOF spatial tree; level 3 asks for more rows (6 + 6 + 6 = 18)
    // than the tree has joints, so it conflicts with levels 1–2 and is damped.
    let (tree, damped) = worst_leak(
        robots::spatial_tree::Model,
        vec![
            vec![("tip_1", pose(0, [true; 6]))],
            vec![
                ("tip_2", position(1, [true; 3])),
                ("tip_3_orientation", orientation(2, [true; 3])),
            ],
            vec![("tip_3", pose(2, [true; 6]))],
            vec![("trunk", posture(&[0, 1]))],
            vec![("posture", posture(&(0..14).collect::<Vec<_>>()))],
        ],
        200,
        3,
    );
    println!(
        "strictness, spatial tree (5 levels): worst {:.2e} of ‖J_i M⁻¹‖‖τ_k‖, {:.2e} of ‖τ_k‖; \
         damped levels {damped}",
        tree.0, tree.1
    );
    assert!(damped > 0, "the conflicting level must have been damped");
    // docs/control.md: 7.5e-14 of ‖τ_k‖.
    assert!(tree.1 <= 7.5e-13);
    assert!(tree.0 <= 6.3e-14);
}

#[test]
fn a_lower_level_conflicting_with_a_higher_one_is_damped_never_nan() {
    // Level 2 asks the tip of arm7 for the opposite of level 1 (same rows): its projected
    // Jacobian is zero. The torque stays finite and level 1 is unaffected.
    let spec = spec(vec![
        vec![("tip", position(0, [true; 3]))],
        vec![("tip_again", position(0, [true; 3]))],
    ]);
    let model = SingleFrameTree(robots::arm7::Model);
    let mut controller =
        MultiTaskController::new(model, spec, MultiTaskParams::unlimited(2)).expect("valid");
    let mut out = controller.new_outputs();
    let q = [0.1, -0.6, 0.2, -2.0, 0.1, 1.4, 0.6];
    controller.references_mut()[0].position = [0.4, 0.1, 0.5];
    controller.references_mut()[1].position = [0.2, -0.2, 0.3];
    controller
        .step(1e-3, &q, &[0.0; 7], &mut out)
        .expect("finite step");
    assert!(out.tau.iter().all(|v| v.is_finite()));
    assert!(
        out.damped && out.levels[1].sigma_min < 1e-6,
        "{:?}",
        out.levels
    );
    assert!(out.levels[0].damping_squared == 0.0);
    let tau_2 = controller.hierarchy().level_torque(1);
    let tau_1 = controller.hierarchy().level_torque(0);
    assert!(tau_2.norm() <= 1e-9 * tau_1.norm(), "{:e}", tau_2.norm());
    let _ = <robots::arm7::Model as RobotModel<7>>::NAME;
}

#[cfg(example_robot_data)]
#[test]
fn baxter_tree_levels_never_move_higher_levels() {
    // Baxter's 15-DOF tree (fingers locked): both hands' poses, the head, the posture.
    let (baxter, _) = worst_leak(
        robots::baxter::Model,
        vec![
            vec![("left", pose(0, [true; 6]))],
            vec![("right", pose(1, [true; 6]))],
            vec![("head", posture(&[0]))],
            vec![("posture", posture(&(0..15).collect::<Vec<_>>()))],
        ],
        200,
        5,
    );
    println!(
        "strictness, Baxter (4 levels): worst {:.2e} of ‖J_i M⁻¹‖‖τ_k‖, {:.2e} of ‖τ_k‖",
        baxter.0, baxter.1
    );
    // docs/control.md: 1.6e-14 of ‖τ_k‖.
    assert!(baxter.1 <= 1.6e-13);
    assert!(baxter.0 <= 6.3e-14);
}
