//! The internal references in closed loop on the 7-DOF arm: OSID with the analytic
//! feed-forward tracks each of them, and the minimum-jerk motion ends on its target.

mod common;

use common::closed_loop::{simulate, Sampling};
use common::rk4_plant::State;
use control::quaternion::{from_column_major_rotation, to_wxyz_positive_w};
use control::{Controller, Inputs, Params, ReferenceKind};
use nalgebra::{UnitQuaternion, Vector3};
use robot_model::{Pose, RobotModel};

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// (max position error after the first second, final position error, final orientation error).
fn track(params: Params<7>, duration: f64) -> (f64, f64, f64) {
    let model = robots::arm7::Model;
    let mut controller = Controller::new(model, params).expect("valid params");
    let samples = simulate(
        &model,
        &mut controller,
        State {
            q: HOME,
            dq: [0.0; 7],
        },
        duration,
        Sampling::EveryStage { h: 1e-3 },
        |_| Inputs::default(),
    );
    let after_transient = samples
        .iter()
        .filter(|s| s.t >= 1.0)
        .fold(0.0_f64, |m, s| m.max(s.outputs.err_pos));
    let last = samples.last().expect("samples").outputs;
    (after_transient, last.err_pos, last.err_ori)
}

fn home_pose() -> (Vector3<f64>, UnitQuaternion<f64>) {
    let mut pose = Pose::default();
    robots::arm7::Model.forward_kinematics(&HOME, &mut pose);
    (
        Vector3::from(pose.position),
        from_column_major_rotation(&pose.rotation),
    )
}

#[test]
fn minimum_jerk_reaches_its_target_pose() {
    let (p0, q0) = home_pose();
    let target_quat = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.4) * q0;
    let params = Params::<7> {
        reference: ReferenceKind::MinimumJerk,
        ref_p: (p0 + Vector3::new(0.1, 0.15, -0.1)).into(),
        ref_quat: to_wxyz_positive_w(&target_quat),
        ref_duration: 1.5,
        ..Params::default()
    };
    let (tracking, final_position, final_orientation) = track(params, 3.0);
    println!(
        "arm7 minimum jerk: max tracking error {tracking:.2e} m, final {final_position:.2e} m / {final_orientation:.2e} rad"
    );
    // From rest on the start pose with exact feed-forward the error stays at round-off.
    assert!(tracking < 1e-6);
    assert!(final_position < 1e-6 && final_orientation < 1e-6);
}

#[test]
fn circle_and_figure_eight_are_tracked_after_the_start_transient() {
    let (p0, q0) = home_pose();
    for reference in [ReferenceKind::Circle, ReferenceKind::FigureEight] {
        let params = Params::<7> {
            reference,
            ref_center: p0.into(),
            ref_radius: 0.08,
            ref_frequency: 0.25,
            ref_quat: to_wxyz_positive_w(&q0),
            ..Params::default()
        };
        let (tracking, _, final_orientation) = track(params, 4.0);
        println!("arm7 {reference:?}: max error after 1 s {tracking:.2e} m, final orientation {final_orientation:.2e} rad");
        // The circle starts 8 cm off the start pose; with ω = 20 rad/s the initial error
        // decays as (1 + ωt)e^{−ωt} < 1e-6 after 1 s.
        assert!(tracking < 1e-5, "{reference:?}: {tracking}");
        assert!(final_orientation < 1e-5);
    }
}

#[test]
fn changing_the_target_restarts_the_minimum_jerk_from_the_current_pose() {
    let (p0, q0) = home_pose();
    let first = Params::<7> {
        reference: ReferenceKind::MinimumJerk,
        ref_p: (p0 + Vector3::new(0.1, 0.0, 0.0)).into(),
        ref_quat: to_wxyz_positive_w(&q0),
        ref_duration: 1.0,
        ..Params::default()
    };
    let model = robots::arm7::Model;
    let mut controller = Controller::new(model, first).expect("valid params");
    let mut out = control::Outputs::default();
    let input = Inputs {
        q: HOME,
        ..Inputs::default()
    };
    controller.step(0.0, 1e-3, &input, &mut out).expect("step");
    controller.step(0.5, 1e-3, &input, &mut out).expect("step");
    // Half-way: s(½) = ½ of the 10 cm displacement.
    assert!((out.p_ref[0] - (p0.x + 0.05)).abs() < 1e-12);
    let second = Params {
        ref_p: (p0 + Vector3::new(0.0, 0.2, 0.0)).into(),
        ..first
    };
    controller.set_params(second).expect("valid params");
    // The robot is still at HOME (q given), so the new motion starts there, at t = 0.5.
    controller.step(0.5, 1e-3, &input, &mut out).expect("step");
    assert!((Vector3::from(out.p_ref) - p0).norm() < 1e-12);
    controller.step(1.5, 1e-3, &input, &mut out).expect("step");
    assert!((Vector3::from(out.p_ref) - (p0 + Vector3::new(0.0, 0.2, 0.0))).norm() < 1e-12);
}
