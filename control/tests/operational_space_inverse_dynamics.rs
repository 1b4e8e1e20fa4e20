//! Acceptance: operational-space inverse dynamics with a perfect model gives the linear
//! error dynamics ë + K_D ė + K_P e = 0 (seed 001 "Computed torque in Cartesian space").

mod common;

use common::closed_loop::{simulate, Sample, Sampling};
use common::planar_chain::{four_link, two_link};
use common::rk4_plant::State;
use control::quaternion::{from_rotation_vector, to_wxyz_positive_w};
use control::{Controller, Inputs, Law, Params, TaskKind};
use nalgebra::{UnitQuaternion, Vector3};
use robot_model::{Pose, RobotModel};

const KP: f64 = 100.0;

/// Critically damped response from rest, e(t) = e₀(1 + ωt)e^{−ωt}, ω = √K_P.
fn analytic_error(e0: f64, t: f64) -> f64 {
    let omega = KP.sqrt();
    e0 * (1.0 + omega * t) * (-omega * t).exp()
}

struct Outcome {
    position_deviation: f64,
    orientation_monotone: bool,
    final_orientation_error: f64,
}

/// Run OSID from rest at `q0` towards a pose displaced by `dp`, `dphi` (rotation vector).
fn run<R: RobotModel<N> + Copy, const N: usize>(
    model: R,
    q0: [f64; N],
    params: Params<N>,
    dp: Vector3<f64>,
    dphi: Vector3<f64>,
    sampling: Sampling,
) -> Outcome {
    let mut pose = Pose::default();
    model.forward_kinematics(&q0, &mut pose);
    let p0 = Vector3::from(pose.position);
    let orientation0 = control::quaternion::from_column_major_rotation(&pose.rotation);
    let target_p = p0 + dp;
    let target_quat: UnitQuaternion<f64> = from_rotation_vector(&dphi) * orientation0;
    let mut controller = Controller::new(model, params).expect("valid params");
    let samples: Vec<Sample<N>> = simulate(
        &model,
        &mut controller,
        State {
            q: q0,
            dq: [0.0; N],
        },
        1.5,
        sampling,
        |_| Inputs {
            p_d: target_p.into(),
            quat_d: to_wxyz_positive_w(&target_quat),
            ..Inputs::default()
        },
    );
    let e0 = dp.norm();
    let mut position_deviation: f64 = 0.0;
    let mut orientation_monotone = true;
    let mut previous_orientation = f64::INFINITY;
    for sample in &samples {
        let mut pose = Pose::default();
        model.forward_kinematics(&sample.state.q, &mut pose);
        let error = target_p - Vector3::from(pose.position);
        let expected = dp * (analytic_error(e0, sample.t) / e0);
        position_deviation = position_deviation.max((error - expected).norm() / e0);
        let orientation_error = sample.outputs.err_ori;
        if orientation_error > previous_orientation + 1e-12 {
            orientation_monotone = false;
        }
        previous_orientation = orientation_error;
    }
    Outcome {
        position_deviation,
        orientation_monotone,
        final_orientation_error: previous_orientation,
    }
}

fn osid_params<const N: usize>(task: TaskKind, mask: [bool; 6]) -> Params<N> {
    Params {
        law: Law::OperationalSpaceInverseDynamics,
        task,
        axis_mask: mask,
        kp: [KP; 6],
        err_clip_pos: f64::INFINITY,
        err_clip_ori: f64::INFINITY,
        ..Params::default()
    }
}

#[test]
fn two_link_position_error_follows_linear_dynamics() {
    let params = osid_params::<2>(TaskKind::Position, [true, true, false, true, true, true]);
    let every_stage = run(
        two_link(),
        [0.4, 1.2],
        params,
        Vector3::new(0.1, -0.05, 0.0),
        Vector3::zeros(),
        Sampling::EveryStage { h: 1e-3 },
    );
    let held = run(
        two_link(),
        [0.4, 1.2],
        params,
        Vector3::new(0.1, -0.05, 0.0),
        Vector3::zeros(),
        Sampling::ZeroOrderHold {
            period: 1e-3,
            substeps: 10,
        },
    );
    println!(
        "2R OSID: max deviation from analytic response {:.3e} (every stage), {:.3e} (1 kHz ZOH) of e0",
        every_stage.position_deviation, held.position_deviation
    );
    // docs/control.md: 9.7e-11 (every stage), 2.0e-3 (1 kHz zero-order hold).
    assert!(every_stage.position_deviation <= 5e-10);
    assert!(held.position_deviation <= 4e-3);
}

#[test]
fn redundant_planar_pose_error_follows_linear_dynamics() {
    let params = osid_params::<4>(TaskKind::Pose, [true, true, false, false, false, true]);
    let every_stage = run(
        four_link(),
        [0.5, 0.9, 0.7, 0.6],
        params,
        Vector3::new(-0.05, 0.04, 0.0),
        Vector3::new(0.0, 0.0, 0.3),
        Sampling::EveryStage { h: 1e-3 },
    );
    let held = run(
        four_link(),
        [0.5, 0.9, 0.7, 0.6],
        params,
        Vector3::new(-0.05, 0.04, 0.0),
        Vector3::new(0.0, 0.0, 0.3),
        Sampling::ZeroOrderHold {
            period: 1e-3,
            substeps: 10,
        },
    );
    println!(
        "4R OSID: max deviation {:.3e} (every stage), {:.3e} (1 kHz ZOH) of e0",
        every_stage.position_deviation, held.position_deviation
    );
    // docs/control.md: 3.8e-10 (every stage), 1.8e-3 (1 kHz zero-order hold).
    assert!(every_stage.position_deviation <= 2e-9);
    assert!(held.position_deviation <= 4e-3);
    assert!(every_stage.orientation_monotone);
    assert!(every_stage.final_orientation_error < 1e-3 * 0.5);
}

#[test]
fn arm7_pose_error_follows_linear_dynamics() {
    let params = Params::<7> {
        tau_max: [f64::INFINITY; 7],
        ..osid_params::<7>(TaskKind::Pose, [true; 6])
    };
    let q0 = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let dp = Vector3::new(0.05, -0.04, 0.03);
    let dphi = Vector3::new(0.2, -0.1, 0.15);
    let every_stage = run(
        robots::arm7::Model,
        q0,
        params,
        dp,
        dphi,
        Sampling::EveryStage { h: 1e-3 },
    );
    let held = run(
        robots::arm7::Model,
        q0,
        params,
        dp,
        dphi,
        Sampling::ZeroOrderHold {
            period: 1e-3,
            substeps: 10,
        },
    );
    println!(
        "arm7 OSID: max deviation {:.3e} (every stage), {:.3e} (1 kHz ZOH) of e0; final orientation error {:.2e} rad",
        every_stage.position_deviation, held.position_deviation, every_stage.final_orientation_error
    );
    // docs/control.md: 8.2e-11 (every stage), 2.0e-3 (1 kHz zero-order hold), 1.3e-6 rad.
    assert!(every_stage.position_deviation <= 5e-10);
    assert!(held.position_deviation <= 4e-3);
    assert!(every_stage.orientation_monotone);
    assert!(every_stage.final_orientation_error < 1e-5);
}

#[test]
fn generated_planar_models_follow_linear_dynamics() {
    let two = run(
        robots::two_link::Model,
        [0.4, 1.2],
        osid_params::<2>(TaskKind::Position, [true, true, false, true, true, true]),
        Vector3::new(0.1, -0.05, 0.0),
        Vector3::zeros(),
        Sampling::EveryStage { h: 1e-3 },
    );
    let four = run(
        robots::planar_4dof::Model,
        [0.5, 0.9, 0.7, 0.6],
        osid_params::<4>(TaskKind::Pose, [true, true, false, false, false, true]),
        Vector3::new(-0.05, 0.04, 0.0),
        Vector3::new(0.0, 0.0, 0.3),
        Sampling::EveryStage { h: 1e-3 },
    );
    println!(
        "generated two_link / planar_4dof OSID: max deviation {:.3e} / {:.3e} of e0",
        two.position_deviation, four.position_deviation
    );
    // docs/control.md: 9.7e-11 / 3.1e-9.
    assert!(two.position_deviation <= 5e-10);
    assert!(four.position_deviation <= 2e-8);
    assert!(four.orientation_monotone);
}

#[test]
fn arm7_resolved_acceleration_gives_the_same_linear_error_dynamics() {
    // Seed 001 "Inverse kinematics + joint computed torque": J q̈ + J̇q̇ = v as well.
    let params = Params::<7> {
        law: Law::ResolvedAcceleration,
        ..osid_params::<7>(TaskKind::Pose, [true; 6])
    };
    let outcome = run(
        robots::arm7::Model,
        [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
        params,
        Vector3::new(-0.04, 0.05, -0.03),
        Vector3::new(-0.1, 0.2, 0.1),
        Sampling::EveryStage { h: 1e-3 },
    );
    println!(
        "arm7 resolved acceleration: max deviation {:.3e} of e0",
        outcome.position_deviation
    );
    // docs/control.md: 1.0e-10.
    assert!(outcome.position_deviation <= 5e-10);
    assert!(outcome.orientation_monotone);
}

#[test]
fn arm7_joint_laws_regulate_to_the_posture_target() {
    use common::rk4_plant::State as PlantState;
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let start: [f64; 7] = std::array::from_fn(|i| home[i] + 0.2 * (i as f64 - 3.0) / 3.0);
    // PD + g gains act on the raw joint inertias: the wrist's are small, so its damping
    // is scaled down to keep h = 1 ms RK4 stable (kd/I·h < 2.8). Computed-torque gains
    // are accelerations (ω = 10 rad/s, critically damped) whatever the inertia.
    let pd_gains = (
        [100.0, 100.0, 100.0, 100.0, 20.0, 20.0, 10.0],
        [20.0, 20.0, 20.0, 20.0, 2.0, 2.0, 1.0],
    );
    let computed_torque_gains = ([100.0; 7], [20.0; 7]);
    for (law, (kp_joint, kd_joint)) in [
        (Law::JointPdGravity, pd_gains),
        (Law::JointComputedTorque, computed_torque_gains),
    ] {
        let params = Params::<7> {
            law,
            use_q_null_input: true,
            kp_joint,
            kd_joint,
            ..Params::default()
        };
        let mut controller = Controller::new(robots::arm7::Model, params).expect("valid params");
        let samples = simulate(
            &robots::arm7::Model,
            &mut controller,
            PlantState {
                q: start,
                dq: [0.0; 7],
            },
            3.0,
            Sampling::EveryStage { h: 1e-3 },
            |_| Inputs {
                q_null: home,
                ..Inputs::default()
            },
        );
        let last = samples.last().expect("samples").state.q;
        let error: f64 = (0..7)
            .map(|i| (last[i] - home[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        println!("arm7 {law:?}: joint error after 3 s {error:.2e} rad");
        assert!(error < 1e-4, "{law:?}: {error}");
    }
}
