//! Acceptance: a path through the wrist singularity of the 7-DOF arm keeps torques bounded
//! and finite, reports a small σ_min, and tracking resumes afterwards.
//!
//! arm7's wrist: joint 6's frame is joint 5's turned by +90° about x, and joint 7's axis
//! is joint 6's x offset by a₇ = 0.088 m and turned by +90° about x. In joint 6's frame
//! z₅ = (sin q₆, cos q₆, 0) and z₇ = (0, −1, 0): at q₆ = 0 the axes of joints 5 and 7 are
//! parallel (0.088 m apart), their angular Jacobian columns equal. The redundant arm keeps
//! full rank there in general (σ_min = 0.18 at the home posture with q₆ = 0); it loses it
//! when the shoulder also aligns joints 1 and 3 (q₂ = 0) with the elbow folded. Along the
//! path below (q₂ = 0, q₃ = −0.79, q₄ = −3.07 (limit −3.0718), q₅ = 0.322, q₇ = 0.785, q₆: 0.8 → 0 → 0.8)
//! σ_min(J) falls from 0.069 to 0.0013, i.e. the singularity is the wrist flattening q₆ → 0.

mod common;

use common::closed_loop::{simulate, Sampling};
use common::rk4_plant::State;
use control::quaternion::{from_column_major_rotation, to_wxyz_positive_w};
use control::{Controller, Inputs, Law, Params};
use nalgebra::{SMatrix, SVector, Vector6};
use robot_model::{RobotModel, Terms};

const PERIOD: f64 = 4.0;
const Q6_START: f64 = 0.8;

/// q(t): q₆ = 0.8 cos²(πt/T) for t < T (0 at T/2), constant 0.8 after; with q̇, q̈.
fn joint_path(t: f64) -> ([f64; 7], [f64; 7], [f64; 7]) {
    let (q6, dq6, ddq6) = if t < PERIOD {
        let w = 2.0 * std::f64::consts::PI / PERIOD;
        // 0.8 cos²(wt/2) = 0.4 (1 + cos wt)
        (
            0.5 * Q6_START * (1.0 + (w * t).cos()),
            -0.5 * Q6_START * w * (w * t).sin(),
            -0.5 * Q6_START * w * w * (w * t).cos(),
        )
    } else {
        (Q6_START, 0.0, 0.0)
    };
    let q = [0.0, 0.0, -0.79, -3.07, 0.322, q6, 0.785];
    let mut dq = [0.0; 7];
    let mut ddq = [0.0; 7];
    dq[5] = dq6;
    ddq[5] = ddq6;
    (q, dq, ddq)
}

/// Tip pose, twist J q̇ and acceleration J q̈ + J̇q̇ of the joint path; q_null follows it.
fn reference(t: f64) -> Inputs<7> {
    let (q, dq, ddq) = joint_path(t);
    let mut terms = Terms::<7>::default();
    robots::arm7::Model.terms(&q, &dq, &mut terms);
    let jacobian = SMatrix::<f64, 6, 7>::from_fn(|r, c| terms.jacobian[c][r]);
    let twist = jacobian * SVector::from(dq);
    let acceleration = jacobian * SVector::from(ddq) + Vector6::from(terms.jacobian_dot_qdot);
    Inputs {
        p_d: terms.position,
        quat_d: to_wxyz_positive_w(&from_column_major_rotation(&terms.rotation)),
        v_d: twist.into(),
        a_d: acceleration.into(),
        q_null: q,
        ..Inputs::default()
    }
}

/// Exact σ_min of the arm's Jacobian at q (SVD), independent of the controller's tracker.
fn exact_sigma_min(q: &[f64; 7]) -> f64 {
    let mut terms = Terms::<7>::default();
    robots::arm7::Model.terms(q, &[0.0; 7], &mut terms);
    SMatrix::<f64, 6, 7>::from_fn(|r, c| terms.jacobian[c][r])
        .svd(false, false)
        .singular_values
        .min()
}

/// Figures of one closed-loop run along the path.
struct Run {
    q6_min: f64,
    min_sigma: f64,
    min_exact: f64,
    worst_sigma_ratio: f64,
    max_torque: f64,
    max_error_in_damped_region: f64,
    settled: f64,
}

fn run_path(dls_lambda_max: f64) -> Run {
    let model = robots::arm7::Model;
    let params = Params::<7> {
        law: Law::OperationalSpaceInverseDynamics,
        kp: [100.0; 6],
        use_q_null_input: true,
        dls_sigma_threshold: 0.04,
        dls_lambda_max,
        ..Params::default()
    };
    let mut controller = Controller::new(model, params).expect("valid params");
    let (q_start, _, _) = joint_path(0.0);
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: q_start,
            dq: [0.0; 7],
        },
        PERIOD + 3.0,
        Sampling::ZeroOrderHold {
            period: 1e-3,
            substeps: 4,
        },
        reference,
    );
    let mut figures = Run {
        q6_min: f64::INFINITY,
        min_sigma: f64::INFINITY,
        min_exact: f64::INFINITY,
        worst_sigma_ratio: 1.0,
        max_torque: 0.0,
        max_error_in_damped_region: 0.0,
        settled: 0.0,
    };
    for sample in &samples {
        assert!(
            sample.outputs.tau.iter().all(|t| t.is_finite()),
            "t = {}",
            sample.t
        );
        let out = &sample.outputs;
        figures.q6_min = figures.q6_min.min(sample.state.q[5]);
        figures.max_torque = figures
            .max_torque
            .max(out.tau.iter().fold(0.0, |m, t| m.max(t.abs())));
        figures.min_sigma = figures.min_sigma.min(out.sigma_min);
        let exact = exact_sigma_min(&sample.state.q);
        figures.min_exact = figures.min_exact.min(exact);
        // The tracker's Rayleigh quotient is never below σ_min and, near the singularity
        // (σ₁ ≪ σ₂), equal to it.
        assert!(out.sigma_min >= exact * (1.0 - 1e-9), "t = {}", sample.t);
        if exact < 0.02 {
            figures.worst_sigma_ratio = figures.worst_sigma_ratio.max(out.sigma_min / exact);
        }
        if out.sigma_min < params.dls_sigma_threshold {
            figures.max_error_in_damped_region =
                figures.max_error_in_damped_region.max(out.err_pos);
        }
        if sample.t >= PERIOD + 2.5 {
            figures.settled = figures.settled.max(out.err_pos.max(out.err_ori));
        }
    }
    figures
}

#[test]
fn arm7_path_through_wrist_singularity_keeps_torque_bounded_and_recovers() {
    let damped = run_path(0.1);
    let undamped = run_path(1e-9);
    println!(
        "arm7 through wrist singularity (λ_max 0.1): min q6 {:.4} rad, reported min sigma {:.2e} \
         (exact {:.2e}, reported/exact <= {:.4} where exact < 0.02), max |tau| {:.1} N·m, \
         max position error while damped {:.2e} m (undamped law: {:.2e} m, max |tau| {:.1} N·m), \
         error after recovery {:.2e}",
        damped.q6_min,
        damped.min_sigma,
        damped.min_exact,
        damped.worst_sigma_ratio,
        damped.max_torque,
        damped.max_error_in_damped_region,
        undamped.max_error_in_damped_region,
        undamped.max_torque,
        damped.settled
    );
    assert!(damped.q6_min < 0.05, "the arm must flatten its wrist");
    assert!(damped.min_sigma < 0.01, "σ_min must be reported small");
    assert!(damped.worst_sigma_ratio < 1.01);
    // docs/control.md: σ_min 1.3e-3, max |τ| 9.4 N·m, position error 3.0e-4 m while damped
    // (1.7e-5 m undamped), 8.3e-13 after recovery; each held within 10×.
    assert!(damped.max_torque < 94.0);
    assert!(damped.max_error_in_damped_region <= 3.0e-3);
    assert!(undamped.max_error_in_damped_region <= 1.7e-4);
    assert!(damped.settled < 5e-12);
    // The damping is engaged: it trades tracking accuracy near the singularity.
    assert!(damped.max_error_in_damped_region > 2.0 * undamped.max_error_in_damped_region);
}
