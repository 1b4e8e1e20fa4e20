//! Acceptance (issue 9): every feasible level of the hierarchy follows its own commanded
//! linear error dynamics ë + K_D ė + K_P e = 0 (each level with its own gains), with the
//! control law evaluated at every RK4 stage of a perfect-model plant (as the OSID test).

#![allow(clippy::needless_range_loop)] // levels, frames and joints indexed together

mod common;
mod hierarchy_common;

use common::rk4_plant::{rk4_step, State};
use control::{MultiTaskController, MultiTaskParams, TaskGains};
use hierarchy_common::{position, posture, spec};
use nalgebra::Vector3;
use robot_model::{RobotModel, TreeModel, TreeTerms};

/// Critically damped response from rest, e(t) = e₀(1 + ωt)e^{−ωt}, ω = √K_P.
fn analytic_factor(kp: f64, t: f64) -> f64 {
    let omega = kp.sqrt();
    (1.0 + omega * t) * (-omega * t).exp()
}

#[test]
fn four_feasible_levels_on_a_tree_each_follow_their_error_dynamics() {
    type Tree = robots::spatial_tree::Model;
    const N: usize = 14;
    let model = robots::spatial_tree::Model;
    // Levels 1–3: the three tips' positions, level 4: the two trunk joints (9 + 2 = 11 of
    // 14 DOF, feasible), level 5: a whole-body posture (infeasible, not checked).
    let mut hierarchy = spec(vec![
        vec![("tip_1", position(0, [true; 3]))],
        vec![("tip_2", position(1, [true; 3]))],
        vec![("tip_3", position(2, [true; 3]))],
        vec![("trunk", posture(&[0, 1]))],
        vec![("posture", posture(&(0..N).collect::<Vec<_>>()))],
    ]);
    let stiffness = [100.0, 64.0, 144.0, 81.0];
    for (level, kp) in stiffness.iter().enumerate() {
        hierarchy.levels[level][0].gains = TaskGains::critically_damped(*kp);
    }
    let mut controller =
        MultiTaskController::new(model, hierarchy, MultiTaskParams::unlimited(5)).expect("valid");
    let mut out = controller.new_outputs();
    let q0: [f64; N] = std::array::from_fn(|i| 0.3 * ((i as f64) * 1.7).sin() + 0.2);
    let mut terms = TreeTerms::<N, 3>::default();
    model.tree_terms(&q0, &[0.0; N], &mut terms);
    let displacements = [
        Vector3::new(0.03, -0.02, 0.04),
        Vector3::new(-0.04, 0.03, 0.02),
        Vector3::new(0.02, 0.04, -0.03),
    ];
    let targets: Vec<Vector3<f64>> = (0..3)
        .map(|frame| Vector3::from(terms.poses[frame].position) + displacements[frame])
        .collect();
    let posture_target = [q0[0] + 0.1, q0[1] - 0.08];
    for (frame, target) in targets.iter().enumerate() {
        controller.references_mut()[frame].position = (*target).into();
    }
    controller.references_mut()[3].joint_position[0] = posture_target[0];
    controller.references_mut()[3].joint_position[1] = posture_target[1];
    controller.references_mut()[4].joint_position = q0;

    let h = 1e-3;
    let mut state = State {
        q: q0,
        dq: [0.0; N],
    };
    let mut worst = [0.0f64; 4];
    let mut smallest_sigma = [f64::INFINITY; 4];
    for step in 0..1500 {
        let t = step as f64 * h;
        state = rk4_step(&model, t, h, &state, |_, s| {
            controller
                .step(h, &s.q, &s.dq, &mut out)
                .expect("a regular step");
            for level in 0..4 {
                smallest_sigma[level] = smallest_sigma[level].min(out.levels[level].sigma_min);
                assert_eq!(
                    out.levels[level].damping_squared,
                    0.0,
                    "level {} damped",
                    level + 1
                );
            }
            out.tau
        });
        let t = t + h;
        model.tree_terms(&state.q, &state.dq, &mut terms);
        for frame in 0..3 {
            let error = targets[frame] - Vector3::from(terms.poses[frame].position);
            let expected = displacements[frame] * analytic_factor(stiffness[frame], t);
            let deviation = (error - expected).norm() / displacements[frame].norm();
            worst[frame] = worst[frame].max(deviation);
        }
        let initial = [0.1, -0.08];
        let mut deviation = 0.0;
        for joint in 0..2 {
            let error = posture_target[joint] - state.q[joint];
            let expected = initial[joint] * analytic_factor(stiffness[3], t);
            deviation += (error - expected).powi(2);
        }
        worst[3] = worst[3].max(deviation.sqrt() / (0.1f64.powi(2) + 0.08f64.powi(2)).sqrt());
    }
    println!(
        "error dynamics, spatial tree: worst deviation from the analytic response per level \
         {:.2e} {:.2e} {:.2e} {:.2e} of e0; smallest σ_min per level {:.3} {:.3} {:.3} {:.3}",
        worst[0],
        worst[1],
        worst[2],
        worst[3],
        smallest_sigma[0],
        smallest_sigma[1],
        smallest_sigma[2],
        smallest_sigma[3]
    );
    // Acceptance: within 0.5 %; docs/control.md quotes the measured figures, each held
    // within 10× here.
    let documented = [9.6e-11, 4.0e-11, 2.0e-10, 6.4e-11];
    for (level, (deviation, doc)) in worst.iter().zip(documented).enumerate() {
        assert!(*deviation <= 5e-3, "level {}: {deviation:e}", level + 1);
        assert!(
            *deviation <= 10.0 * doc,
            "level {}: {deviation:e} above 10× the documented {doc:e}",
            level + 1
        );
    }
    let _ = <Tree as RobotModel<N>>::NAME;
}
