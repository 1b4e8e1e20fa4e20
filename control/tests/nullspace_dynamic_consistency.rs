//! Acceptance: the dynamically consistent nullspace torque causes no task acceleration
//! (seed 001 "Redundant manipulators": J̄ᵀ(I − JᵀJ̄ᵀ) = 0), and the posture moves while
//! the end effector holds.

mod common;

use common::closed_loop::{simulate, tip_position, Sampling};
use common::planar_chain::four_link;
use common::rk4_plant::State;
use control::damped_pseudo_inverse::DampedPseudoInverse;
use control::nullspace_projection::{project_dynamically_consistent, project_kinematic};
use control::operational_space_inertia::OperationalSpaceInertia;
use control::quaternion::{from_column_major_rotation, to_wxyz_positive_w};
use control::{Controller, Inputs, Law, Params, TaskKind};
use nalgebra::{SMatrix, SVector};
use robot_model::{Pose, RobotModel, Terms};

/// ‖J M⁻¹ N τ₀‖ / ‖τ₀‖ for the dynamically consistent (and the kinematic) projector.
fn task_acceleration_ratio<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &[f64; N],
    selection: &[f64; 6],
    tau0: &[f64; N],
) -> (f64, f64) {
    let mut terms = Terms::<N>::default();
    model.terms(q, &[0.0; N], &mut terms);
    let jacobian = SMatrix::<f64, 6, N>::from_fn(|r, c| terms.jacobian[c][r] * selection[r]);
    let mass = SMatrix::<f64, N, N>::from_fn(|r, c| terms.mass_matrix[c][r]);
    let cholesky = mass.cholesky().expect("SPD mass matrix");
    let factor = control::cholesky::CholeskyFactor::new(&mass).expect("SPD mass matrix");
    let inertia = OperationalSpaceInertia::compute(&factor, &jacobian, selection, 0.0)
        .expect("regular configuration");
    let tau0 = SVector::<f64, N>::from(*tau0);
    let dynamic = project_dynamically_consistent(&jacobian, &inertia, &tau0);
    let gram = jacobian * jacobian.transpose();
    let pinv = DampedPseudoInverse::new(&gram, selection, 0.0).expect("regular");
    let kinematic = project_kinematic(&jacobian, &pinv, &tau0);
    // M⁻¹ by nalgebra's own Cholesky: independent of the library's factorisation.
    let acceleration = |tau: &SVector<f64, N>| (jacobian * cholesky.solve(tau)).norm();
    (
        acceleration(&dynamic) / tau0.norm(),
        acceleration(&kinematic) / tau0.norm(),
    )
}

#[test]
fn projected_posture_torque_gives_no_task_acceleration_on_4r() {
    let model = four_link();
    let selection = [1.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let mut worst_kinematic: f64 = 0.0;
    let mut worst_dynamic: f64 = 0.0;
    for k in 0..50 {
        let x = k as f64;
        let q = [
            0.3 + 0.7 * (0.7 * x).sin(),
            0.9 + 0.6 * (1.3 * x).cos(),
            0.5 * (0.4 * x).sin() + 0.6,
            0.8 * (2.1 * x).cos(),
        ];
        let tau0 = [(3.0 * x).sin() * 10.0, 5.0, -(x).cos() * 7.0, 2.0];
        let (dynamic, kinematic) = task_acceleration_ratio(&model, &q, &selection, &tau0);
        assert!(dynamic <= 1e-9, "config {k}: {dynamic:e}");
        worst_dynamic = worst_dynamic.max(dynamic);
        worst_kinematic = worst_kinematic.max(kinematic);
    }
    println!(
        "4R: task acceleration of the projected posture torque / |tau0|: dynamically consistent \
         {worst_dynamic:.2e}, kinematic {worst_kinematic:.2e}"
    );
    // docs/control.md: 1.5e-14.
    assert!(worst_dynamic <= 1.5e-13, "{worst_dynamic:e}");
    // The kinematic projector is *not* dynamically consistent: this shows the test can fail
    // (docs/control.md: 17, held within 10× from below).
    assert!(
        worst_kinematic > 1.7,
        "kinematic projector ratio {worst_kinematic:e}"
    );
}

/// Hold the start pose while the posture target moves by `offset`: returns
/// (end-effector drift [m], posture motion ‖q(T) − q(0)‖, final ‖q(T) − q_null‖).
pub fn posture_while_holding<R: RobotModel<N> + Copy, const N: usize>(
    model: R,
    q0: [f64; N],
    offset: [f64; N],
    mut params: Params<N>,
    duration: f64,
) -> (f64, f64, f64) {
    let mut pose = Pose::default();
    model.forward_kinematics(&q0, &mut pose);
    let quat = to_wxyz_positive_w(&from_column_major_rotation(&pose.rotation));
    params.law = Law::OperationalSpaceInverseDynamics;
    params.use_q_null_input = true;
    let q_null: [f64; N] = std::array::from_fn(|i| q0[i] + offset[i]);
    let mut controller = Controller::new(model, params).expect("valid params");
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: q0,
            dq: [0.0; N],
        },
        duration,
        Sampling::EveryStage { h: 1e-3 },
        |_| Inputs {
            p_d: pose.position,
            quat_d: quat,
            q_null,
            ..Inputs::default()
        },
    );
    let mut drift: f64 = 0.0;
    for sample in &samples {
        let p = tip_position(&model, &sample.state.q);
        let d: f64 = (0..3).map(|i| (p[i] - pose.position[i]).powi(2)).sum();
        drift = drift.max(d.sqrt());
    }
    let last = samples.last().expect("samples").state.q;
    let moved: f64 = (0..N)
        .map(|i| (last[i] - q0[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let remaining: f64 = (0..N)
        .map(|i| (last[i] - q_null[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    (drift, moved, remaining)
}

#[test]
fn posture_moves_while_end_effector_holds_on_4r() {
    let params = Params::<4> {
        task: TaskKind::Pose,
        axis_mask: [true, true, false, false, false, true],
        kp_null: 20.0,
        kd_null: 4.0,
        ..Params::default()
    };
    let (drift, moved, _) = posture_while_holding(
        four_link(),
        [0.5, 0.9, 0.7, 0.6],
        [0.4, -0.3, 0.2, 0.1],
        params,
        3.0,
    );
    println!("4R posture: end-effector drift {drift:.3e} m, posture moved {moved:.3} rad");
    // docs/control.md: 4.9e-11 m.
    assert!(drift <= 4e-10);
    assert!(moved > 0.05);
}

#[test]
fn projected_posture_torque_gives_no_task_acceleration_on_arm7() {
    let model = robots::arm7::Model;
    let mut worst_dynamic: f64 = 0.0;
    for k in 0..50 {
        let x = k as f64;
        let q: [f64; 7] =
            std::array::from_fn(|i| HOME[i] + 0.5 * ((i as f64 + 1.0) * 0.7 * x + i as f64).sin());
        let tau0: [f64; 7] = std::array::from_fn(|i| 10.0 * ((i as f64) * 1.3 + x).cos());
        let (dynamic, _) = task_acceleration_ratio(&model, &q, &[1.0; 6], &tau0);
        assert!(dynamic <= 1e-9, "config {k}: {dynamic:e}");
        worst_dynamic = worst_dynamic.max(dynamic);
    }
    println!(
        "arm7: task acceleration of the projected posture torque / |tau0| {worst_dynamic:.2e}"
    );
    // docs/control.md: 8.8e-14.
    assert!(worst_dynamic <= 8.8e-13, "{worst_dynamic:e}");
}

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

#[test]
fn posture_moves_while_end_effector_holds_on_arm7() {
    let params = Params::<7> {
        kp_null: 20.0,
        kd_null: 5.0,
        ..Params::default()
    };
    let (drift, moved, _) = posture_while_holding(
        robots::arm7::Model,
        HOME,
        [0.5, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0],
        params,
        3.0,
    );
    println!("arm7 posture: end-effector drift {drift:.3e} m, posture moved {moved:.3} rad");
    // docs/control.md: 1.2e-13 m.
    assert!(drift <= 1e-12);
    assert!(moved > 0.05);
}
