//! Acceptance: a path through the elbow singularity keeps torques bounded and finite and
//! tracking resumes; away from singularities the damped law equals the undamped law.

mod common;

use common::closed_loop::{simulate, Sampling};
use common::planar_chain::{four_link, two_link};
use common::rk4_plant::State;
use control::orientation_error::orientation_error;
use control::quaternion::{from_column_major_rotation, from_rotation_vector, to_wxyz_positive_w};
use control::{Controller, Inputs, Law, Outputs, Params, TaskKind};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use robot_model::{RobotModel, Terms};

const PERIOD: f64 = 4.0;
const DIRECTION: f64 = 0.3;

/// Radial reference r(t) = 1.3 + 0.6 sin²(πt/T) for t < T (peaks at 1.9 m > reach 1.8 m),
/// then r = 1.3; with its analytic first and second derivatives.
fn radial_reference(t: f64) -> Inputs<2> {
    let (r, dr, ddr) = if t < PERIOD {
        let w = 2.0 * std::f64::consts::PI / PERIOD;
        (
            1.3 + 0.3 * (1.0 - (w * t).cos()),
            0.3 * w * (w * t).sin(),
            0.3 * w * w * (w * t).cos(),
        )
    } else {
        (1.3, 0.0, 0.0)
    };
    let (s, c) = DIRECTION.sin_cos();
    Inputs {
        p_d: [r * c, r * s, 0.0],
        v_d: [dr * c, dr * s, 0.0, 0.0, 0.0, 0.0],
        a_d: [ddr * c, ddr * s, 0.0, 0.0, 0.0, 0.0],
        ..Inputs::default()
    }
}

#[test]
fn stretching_through_elbow_singularity_keeps_torque_bounded_and_recovers() {
    let model = two_link();
    let params = Params::<2> {
        law: Law::OperationalSpaceInverseDynamics,
        task: TaskKind::Position,
        axis_mask: [true, true, false, true, true, true],
        kp: [100.0; 6],
        dls_sigma_threshold: 0.1,
        dls_lambda_max: 0.2,
        ..Params::default()
    };
    let mut controller = Controller::new(model, params).expect("valid params");
    // Start on the reference, elbow bent: IK of r = 1.3 along DIRECTION.
    let q0 = control::ik::two_link_inverse_kinematics(
        1.3 * DIRECTION.cos(),
        1.3 * DIRECTION.sin(),
        1.0,
        0.8,
        control::ik::Elbow::Up,
    )
    .expect("reachable");
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: q0,
            dq: [0.0; 2],
        },
        PERIOD + 2.0,
        Sampling::EveryStage { h: 1e-3 },
        radial_reference,
    );
    let mut max_torque: f64 = 0.0;
    let mut min_sigma = f64::INFINITY;
    for sample in &samples {
        assert!(sample.outputs.tau.iter().all(|t| t.is_finite()));
        max_torque = max_torque.max(sample.outputs.tau.iter().fold(0.0, |m, t| m.max(t.abs())));
        min_sigma = min_sigma.min(sample.outputs.sigma_min);
    }
    let settled = samples
        .iter()
        .filter(|s| s.t >= PERIOD + 1.5)
        .fold(0.0_f64, |m, s| m.max(s.outputs.err_pos));
    println!(
        "2R through singularity: min sigma {min_sigma:.2e}, max |tau| {max_torque:.1} N·m, error after recovery {settled:.2e} m"
    );
    assert!(min_sigma < 0.02, "the path must reach the singularity");
    // Gravity alone needs up to (1.5·1 + 1·1.8)·9.81 ≈ 32 N·m at full stretch.
    assert!(max_torque < 100.0);
    // docs/control.md: 5.7e-11 m.
    assert!(settled < 5e-10);
}

/// The undamped OSID law written out independently: Λ by explicit inversion.
fn undamped_osid_torque(
    model: &impl RobotModel<4>,
    params: &Params<4>,
    input: &Inputs<4>,
    posture: &[f64; 4],
) -> SVector<f64, 4> {
    let mut terms = Terms::<4>::default();
    model.terms(&input.q, &input.dq, &mut terms);
    // Task rows x, y, rz.
    let rows = [0usize, 1, 5];
    let jacobian = SMatrix::<f64, 3, 4>::from_fn(|r, c| terms.jacobian[c][rows[r]]);
    let mass = SMatrix::<f64, 4, 4>::from_fn(|r, c| terms.mass_matrix[c][r]);
    let mass_inverse = mass.try_inverse().expect("regular M");
    let lambda: Matrix3<f64> = (jacobian * mass_inverse * jacobian.transpose())
        .try_inverse()
        .expect("regular task");
    let q = SVector::<f64, 4>::from(input.q);
    let dq = SVector::<f64, 4>::from(input.dq);
    let actual = from_column_major_rotation(&terms.rotation);
    let desired = control::quaternion::normalized_from_wxyz(&input.quat_d, "quat_d").unwrap();
    let e_o = orientation_error(&desired, &actual);
    let error = Vector3::new(
        input.p_d[0] - terms.position[0],
        input.p_d[1] - terms.position[1],
        e_o.z,
    );
    let velocity = jacobian * dq;
    let twist_d = Vector3::new(input.v_d[0], input.v_d[1], input.v_d[5]);
    let accel_d = Vector3::new(input.a_d[0], input.a_d[1], input.a_d[5]);
    let kp = params.kp[0];
    let kd = 2.0 * kp.sqrt();
    let v = accel_d + (twist_d - velocity) * kd + error * kp;
    let jdqd = Vector3::new(
        terms.jacobian_dot_qdot[0],
        terms.jacobian_dot_qdot[1],
        terms.jacobian_dot_qdot[5],
    );
    let c = SVector::<f64, 4>::from(terms.coriolis);
    let g = SVector::<f64, 4>::from(terms.gravity);
    let force = lambda * (v - jdqd + jacobian * mass_inverse * c);
    let tau0 = (SVector::<f64, 4>::from(*posture) - q) * params.kp_null - dq * params.kd_null;
    let dyn_inverse = mass_inverse * jacobian.transpose() * lambda;
    let nullspace =
        (SMatrix::<f64, 4, 4>::identity() - jacobian.transpose() * dyn_inverse.transpose()) * tau0;
    jacobian.transpose() * force + g + nullspace
}

#[test]
fn damped_law_equals_undamped_law_away_from_singularities() {
    let model = four_link();
    let params = Params::<4> {
        law: Law::OperationalSpaceInverseDynamics,
        task: TaskKind::Pose,
        axis_mask: [true, true, false, false, false, true],
        kp: [150.0; 6],
        tau_null_max: f64::INFINITY,
        err_clip_pos: f64::INFINITY,
        err_clip_ori: f64::INFINITY,
        ..Params::default()
    };
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for k in 0..200 {
        let x = k as f64;
        let q = [
            0.6 * (0.9 * x).sin(),
            0.4 + 0.8 * (1.7 * x).cos(),
            0.6 + 0.5 * (0.3 * x).sin(),
            0.7 * (2.3 * x).cos(),
        ];
        let mut controller = Controller::new(model, params).expect("valid params");
        // First step captures the posture q₀; the second is the one compared.
        let posture = [0.1, 0.5, 0.4, -0.2];
        let mut out = Outputs::default();
        let warmup = Inputs {
            q: posture,
            ..Inputs::default()
        };
        controller
            .step(0.0, 1e-3, &warmup, &mut out)
            .expect("warm-up step");
        let input = Inputs {
            q,
            dq: [0.3 * x.sin(), -0.2, 0.5 * x.cos(), 0.1],
            p_d: [0.6 + 0.1 * x.cos(), 0.4, 0.0],
            quat_d: to_wxyz_positive_w(&from_rotation_vector(&Vector3::new(
                0.0,
                0.0,
                1.0 + 0.2 * x.sin(),
            ))),
            v_d: [0.1, -0.2, 0.0, 0.0, 0.0, 0.3],
            a_d: [0.5, 0.2, 0.0, 0.0, 0.0, -0.4],
            ..Inputs::default()
        };
        controller.step(1e-3, 1e-3, &input, &mut out).expect("step");
        if out.sigma_min < params.dls_sigma_threshold * 1.5 {
            continue;
        }
        checked += 1;
        let expected = undamped_osid_torque(&model, &params, &input, &posture);
        let tau = SVector::<f64, 4>::from(out.tau);
        worst = worst.max((tau - expected).norm() / expected.norm().max(1.0));
    }
    println!("damped vs undamped OSID on {checked} regular configurations: max relative difference {worst:.2e}");
    assert!(checked > 100);
    // docs/control.md: 3.7e-14 on 4R.
    assert!(worst <= 3.7e-13, "{worst:e}");
}

#[test]
fn arm7_stretching_through_elbow_singularity_keeps_torque_bounded_and_recovers() {
    let model = robots::arm7::Model;
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let start = common::closed_loop::tip_position(&model, &home);
    // Out along +x by 0.9 m (beyond the ≈ 1.0 m reach from the shoulder) and back.
    let reference = move |t: f64| {
        let (d, dd, ddd) = if t < PERIOD {
            let w = 2.0 * std::f64::consts::PI / PERIOD;
            (
                0.45 * (1.0 - (w * t).cos()),
                0.45 * w * (w * t).sin(),
                0.45 * w * w * (w * t).cos(),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        Inputs {
            p_d: [start[0] + d, start[1], start[2]],
            v_d: [dd, 0.0, 0.0, 0.0, 0.0, 0.0],
            a_d: [ddd, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..Inputs::default()
        }
    };
    let params = Params::<7> {
        law: Law::OperationalSpaceInverseDynamics,
        task: TaskKind::Position,
        kp: [100.0; 6],
        dls_sigma_threshold: 0.1,
        // With λ_max = 1e-4 the same path ends in a singular Λ⁻¹ (controller error);
        // λ_max = 0.2 peaks at 174 N·m, 0.4 at 110 N·m on the shoulder joint.
        dls_lambda_max: 0.4,
        ..Params::default()
    };
    let mut controller = Controller::new(model, params).expect("valid params");
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: home,
            dq: [0.0; 7],
        },
        PERIOD + 3.0,
        Sampling::EveryStage { h: 1e-3 },
        reference,
    );
    let mut max_torque: f64 = 0.0;
    let mut min_sigma = f64::INFINITY;
    for sample in &samples {
        assert!(sample.outputs.tau.iter().all(|t| t.is_finite()));
        max_torque = max_torque.max(sample.outputs.tau.iter().fold(0.0, |m, t| m.max(t.abs())));
        min_sigma = min_sigma.min(sample.outputs.sigma_min);
    }
    let settled = samples
        .iter()
        .filter(|s| s.t >= PERIOD + 2.5)
        .fold(0.0_f64, |m, s| m.max(s.outputs.err_pos));
    println!(
        "arm7 through elbow singularity: min sigma {min_sigma:.2e}, max |tau| {max_torque:.1} N·m, error after recovery {settled:.2e} m"
    );
    assert!(min_sigma < 0.05, "the path must approach the singularity");
    assert!(max_torque < 150.0);
    // docs/control.md: 6.7e-15 m.
    assert!(settled < 6e-14);
}

/// The undamped full-pose OSID law for the 7-DOF arm, written out independently.
fn undamped_osid_torque_arm7(
    params: &Params<7>,
    input: &Inputs<7>,
    posture: &[f64; 7],
) -> SVector<f64, 7> {
    let mut terms = Terms::<7>::default();
    robots::arm7::Model.terms(&input.q, &input.dq, &mut terms);
    let jacobian = SMatrix::<f64, 6, 7>::from_fn(|r, c| terms.jacobian[c][r]);
    let mass = SMatrix::<f64, 7, 7>::from_fn(|r, c| terms.mass_matrix[c][r]);
    let mass_inverse = mass.try_inverse().expect("regular M");
    let lambda = (jacobian * mass_inverse * jacobian.transpose())
        .try_inverse()
        .expect("regular task");
    let q = SVector::<f64, 7>::from(input.q);
    let dq = SVector::<f64, 7>::from(input.dq);
    let actual = from_column_major_rotation(&terms.rotation);
    let desired = control::quaternion::normalized_from_wxyz(&input.quat_d, "quat_d").unwrap();
    let e_o = orientation_error(&desired, &actual);
    let error = nalgebra::Vector6::new(
        input.p_d[0] - terms.position[0],
        input.p_d[1] - terms.position[1],
        input.p_d[2] - terms.position[2],
        e_o.x,
        e_o.y,
        e_o.z,
    );
    let kp = params.kp[0];
    let kd = 2.0 * kp.sqrt();
    let v = nalgebra::Vector6::from(input.a_d)
        + (nalgebra::Vector6::from(input.v_d) - jacobian * dq) * kd
        + error * kp;
    let c = SVector::<f64, 7>::from(terms.coriolis);
    let g = SVector::<f64, 7>::from(terms.gravity);
    let force = lambda
        * (v - nalgebra::Vector6::from(terms.jacobian_dot_qdot) + jacobian * mass_inverse * c);
    let tau0 = (SVector::<f64, 7>::from(*posture) - q) * params.kp_null - dq * params.kd_null;
    let dyn_inverse = mass_inverse * jacobian.transpose() * lambda;
    let nullspace =
        (SMatrix::<f64, 7, 7>::identity() - jacobian.transpose() * dyn_inverse.transpose()) * tau0;
    jacobian.transpose() * force + g + nullspace
}

#[test]
fn arm7_damped_law_equals_undamped_law_away_from_singularities() {
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let params = Params::<7> {
        law: Law::OperationalSpaceInverseDynamics,
        kp: [150.0; 6],
        tau_null_max: f64::INFINITY,
        err_clip_pos: f64::INFINITY,
        err_clip_ori: f64::INFINITY,
        ..Params::default()
    };
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for k in 0..200 {
        let x = k as f64;
        let q: [f64; 7] =
            std::array::from_fn(|i| home[i] + 0.4 * ((i as f64 + 1.3) * 0.9 * x).sin());
        let mut controller = Controller::new(robots::arm7::Model, params).expect("valid params");
        let mut out = Outputs::default();
        let warmup = Inputs {
            q: home,
            ..Inputs::default()
        };
        controller
            .step(0.0, 1e-3, &warmup, &mut out)
            .expect("warm-up step");
        let input = Inputs {
            q,
            dq: std::array::from_fn(|i| 0.3 * ((i as f64) + x).cos()),
            p_d: [0.4 + 0.05 * x.cos(), 0.1 * x.sin(), 0.5],
            quat_d: [0.1 * x.sin(), 1.0, 0.1, -0.05],
            v_d: [0.1, -0.2, 0.05, 0.1, 0.0, 0.3],
            a_d: [0.5, 0.2, -0.1, 0.0, 0.2, -0.4],
            ..Inputs::default()
        };
        controller.step(1e-3, 1e-3, &input, &mut out).expect("step");
        if out.sigma_min < params.dls_sigma_threshold * 1.5 {
            continue;
        }
        checked += 1;
        let expected = undamped_osid_torque_arm7(&params, &input, &home);
        let tau = SVector::<f64, 7>::from(out.tau);
        worst = worst.max((tau - expected).norm() / expected.norm().max(1.0));
    }
    println!("arm7 damped vs undamped OSID on {checked} regular configurations: max relative difference {worst:.2e}");
    assert!(checked > 100);
    // docs/control.md: 5.6e-14 on arm7.
    assert!(worst <= 5.6e-13, "{worst:e}");
}
