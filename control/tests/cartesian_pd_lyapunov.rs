//! Acceptance: Cartesian PD + gravity compensation regulates to the set-point and its
//! Lyapunov function V = ½q̇ᵀMq̇ + ½x̃ᵀK_P x̃ (seed 002, eq. (1)) decreases monotonically.

mod common;

use common::closed_loop::{simulate, Sampling};
use common::energy::kinetic_energy;
use common::planar_chain::{four_link, two_link};
use common::rk4_plant::State;
use control::{Controller, Inputs, Law, Params, TaskKind};
use robot_model::{Pose, RobotModel};

/// Simulate regulation to `target` from rest at `q0`; returns (V monotone, final error).
fn regulate<R: RobotModel<N> + Copy, const N: usize>(
    model: R,
    q0: [f64; N],
    target: [f64; 3],
    params: Params<N>,
) -> (bool, f64, f64) {
    let mut controller = Controller::new(model, params).expect("valid params");
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: q0,
            dq: [0.0; N],
        },
        4.0,
        Sampling::EveryStage { h: 1e-3 },
        |_| Inputs {
            p_d: target,
            ..Inputs::default()
        },
    );
    let lyapunov = |state: &State<N>| {
        let mut pose = Pose::default();
        model.forward_kinematics(&state.q, &mut pose);
        let kinetic = kinetic_energy(&model, &state.q, &state.dq);
        let selection = params.selection();
        let potential: f64 = (0..3)
            .map(|i| 0.5 * selection[i] * params.kp[i] * (target[i] - pose.position[i]).powi(2))
            .sum();
        kinetic + potential
    };
    let initial = lyapunov(&samples[0].state);
    let mut previous = f64::INFINITY;
    let mut monotone = true;
    for sample in &samples {
        let v = lyapunov(&sample.state);
        // Round-off allowance only: V̇ ≤ 0 holds exactly in continuous time.
        if v > previous + 1e-12 * initial {
            monotone = false;
        }
        previous = v;
    }
    let final_error = samples.last().expect("samples").outputs.err_pos;
    (monotone, final_error, initial)
}

fn pd_params<const N: usize>(law: Law) -> Params<N> {
    Params {
        law,
        task: TaskKind::Position,
        axis_mask: [true, true, false, true, true, true],
        kp: [300.0; 6],
        kd: [40.0; 6],
        use_damping_ratio: false,
        kd_joint: [8.0; N],
        kp_null: 0.0,
        kd_null: 0.0,
        err_clip_pos: f64::INFINITY,
        ..Params::default()
    }
}

#[test]
fn two_link_regulates_from_several_start_poses() {
    for (q0, target) in [
        ([0.2, 1.0], [0.9, 0.9, 0.0]),
        ([-0.5, 2.0], [1.2, -0.3, 0.0]),
        ([1.4, -1.2], [0.4, 1.3, 0.0]),
    ] {
        for law in [Law::CartesianPdGravity, Law::CartesianPdJointDamping] {
            let (monotone, final_error, v0) = regulate(two_link(), q0, target, pd_params(law));
            println!("2R {law:?} from {q0:?}: V0 {v0:.3}, final error {final_error:.2e} m");
            assert!(monotone, "{law:?} from {q0:?}: V increased");
            assert!(final_error < 1e-4, "{law:?} from {q0:?}: {final_error}");
        }
    }
}

#[test]
fn redundant_4r_regulates_with_monotone_lyapunov_function() {
    for (q0, target) in [
        ([0.5, 0.9, 0.7, 0.6], [0.3, 0.6, 0.0]),
        ([0.0, 0.5, 0.5, 0.5], [0.6, 0.5, 0.0]),
    ] {
        let (monotone, final_error, _) =
            regulate(four_link(), q0, target, pd_params(Law::CartesianPdGravity));
        assert!(monotone);
        assert!(final_error < 1e-3, "4R from {q0:?}: {final_error}");
    }
}

#[test]
fn arm7_position_regulates_from_several_start_poses() {
    let model = robots::arm7::Model;
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    for (k, offset) in [
        [0.3, 0.2, -0.2, 0.3, 0.1, -0.2, 0.0],
        [-0.4, -0.2, 0.3, -0.3, 0.2, 0.3, 0.5],
        [0.6, 0.3, 0.0, 0.4, -0.5, -0.3, -0.5],
    ]
    .iter()
    .enumerate()
    {
        let q0: [f64; 7] = std::array::from_fn(|i| home[i] + offset[i]);
        let target = common::closed_loop::tip_position(&model, &home);
        for law in [Law::CartesianPdGravity, Law::CartesianPdJointDamping] {
            let params = Params {
                axis_mask: [true; 6],
                kd_joint: [5.0; 7],
                ..pd_params::<7>(law)
            };
            let (monotone, final_error, v0) = regulate(model, q0, target, params);
            println!("arm7 {law:?} start {k}: V0 {v0:.3}, final error {final_error:.2e} m");
            assert!(monotone, "{law:?} start {k}: V increased");
            assert!(final_error < 1e-3, "{law:?} start {k}: {final_error}");
        }
    }
}
