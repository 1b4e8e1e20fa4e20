//! Closed loop in Rust: the controller FMU's C API against the generated robot model
//! integrated with RK4 (M q̈ = τ − c − g, τ held over a communication step), in the
//! master ordering plant outputs → controller inputs → τ(t) → plant step.

mod common;

use common::*;
use control::integrators::rk4_step;
use fmu::fmi2_types::Fmi2Status;
use fmu_conformance::TestInstance;
use fmu_controller::robot::{Model, DOF};
use nalgebra::{SMatrix, SVector};
use robot_model::{Pose, RobotModel, Terms};

/// q̈ = M⁻¹(τ − c − g) (the equation of motion of docs/architecture.md).
fn acceleration(q: &[f64; DOF], dq: &[f64; DOF], tau: &[f64; DOF]) -> [f64; DOF] {
    let mut terms = Terms::<DOF>::default();
    Model.terms(q, dq, &mut terms);
    let mass = SMatrix::<f64, DOF, DOF>::from_fn(|r, c| terms.mass_matrix[c][r]);
    let rhs = SVector::<f64, DOF>::from_fn(|i, _| tau[i] - terms.coriolis[i] - terms.gravity[i]);
    let qdd = mass
        .cholesky()
        .expect("the mass matrix is positive definite")
        .solve(&rhs);
    std::array::from_fn(|i| qdd[i])
}

/// The tip orientation (w, x, y, z), w ≥ 0: the conversion the plant FMU uses.
fn quaternion(pose: &Pose) -> [f64; 4] {
    control::quaternion::wxyz_of_column_major_rotation(&pose.rotation)
}

struct LoopResult {
    final_err_pos: f64,
    final_err_ori: f64,
    final_speed: f64,
    max_pose_mismatch: f64,
}

fn regulate(law: i32, gains: &[(u32, f64)], offset: [f64; 3], seconds: f64) -> LoopResult {
    let library = library();
    let inst = TestInstance::new(&library, "loop", guid()).unwrap();
    let discrete = DiscreteApi::load();
    let mut home_pose = Pose::default();
    Model.forward_kinematics(&HOME, &mut home_pose);
    let target: [f64; 3] = std::array::from_fn(|i| home_pose.position[i] + offset[i]);
    let quat_d = quaternion(&home_pose);
    let (mut q, mut dq) = (HOME, [0.0; DOF]);
    let inputs = |q: &[f64; DOF], dq: &[f64; DOF]| -> Vec<(u32, f64)> {
        let mut pairs_ = pairs("q", q);
        pairs_.extend(pairs("dq", dq));
        pairs_.extend(pairs("p_d", &target));
        pairs_.extend(pairs("quat_d", &quat_d));
        pairs_
    };
    enter_initialization(&inst);
    assert_eq!(discrete.set_integer(&inst, vr("law"), law), Fmi2Status::Ok);
    set_reals(&inst, gains);
    set_reals(&inst, &inputs(&q, &dq));
    exit_initialization(&inst);
    let (h, sub_steps) = (1e-3, 10);
    let steps = (seconds / h).round() as usize;
    let tau_vrs = vrs("tau", DOF);
    let p_vrs = vrs("p", 3);
    let mut max_pose_mismatch: f64 = 0.0;
    for k in 0..steps {
        set_reals(&inst, &inputs(&q, &dq));
        let tau_values = get_reals(&inst, &tau_vrs);
        assert_eq!(get_integer(&inst, vr("status")), (Fmi2Status::Ok, 0));
        let mut pose = Pose::default();
        Model.forward_kinematics(&q, &mut pose);
        let p = get_reals(&inst, &p_vrs);
        for (a, b) in p.iter().zip(&pose.position) {
            max_pose_mismatch = max_pose_mismatch.max((a - b).abs());
        }
        let tau: [f64; DOF] = std::array::from_fn(|i| tau_values[i]);
        assert_eq!(inst.do_step(k as f64 * h, h), Fmi2Status::Ok);
        for _ in 0..sub_steps {
            rk4_step(&mut q, &mut dq, h / sub_steps as f64, |q, dq, ddq| {
                *ddq = acceleration(q, dq, &tau);
                Ok::<(), ()>(())
            })
            .expect("infallible");
        }
        assert!(
            q.iter().chain(&dq).all(|x| x.is_finite()),
            "diverged at step {k}"
        );
    }
    set_reals(&inst, &inputs(&q, &dq));
    let errors = get_reals(&inst, &[vr("err_pos"), vr("err_ori")]);
    LoopResult {
        final_err_pos: errors[0],
        final_err_ori: errors[1],
        final_speed: dq.iter().map(|v| v * v).sum::<f64>().sqrt(),
        max_pose_mismatch,
    }
}

#[test]
fn operational_space_inverse_dynamics_regulates_to_the_target_pose() {
    let result = regulate(4, &[], [0.05, -0.04, 0.03], 2.0);
    eprintln!(
        "OSID regulation: err_pos {:.3e} m, err_ori {:.3e} rad, |dq| {:.3e} rad/s, FK mismatch {:.1e} m",
        result.final_err_pos, result.final_err_ori, result.final_speed, result.max_pose_mismatch
    );
    // kp = 400/s², ζ = 1: e(t) = e₀(1 + 20t)e^(−20t) ≈ 0.071 m · 1.7e-16 after 2 s, so only
    // the sampling and the integration are left.
    assert!(result.final_err_pos < 1e-6, "{}", result.final_err_pos);
    assert!(result.final_err_ori < 1e-6, "{}", result.final_err_ori);
    // The redundant joint still settles in the nullspace under the posture task
    // (kp_null = 10 N·m/rad, kd_null = 5 N·m·s/rad on the joint inertia: seconds).
    assert!(result.final_speed < 1e-3, "{}", result.final_speed);
    assert_eq!(
        result.max_pose_mismatch, 0.0,
        "the FMU's p is FK of its q input"
    );
}

#[test]
fn cartesian_pd_with_gravity_regulates_to_the_target_pose() {
    // Stiffness in N/m and N·m/rad: the rotational gains must suit the light wrist at a
    // 1 ms sample (kd/I·h < 2), so they are lower than the acceleration-level defaults.
    let mut gains = pairs("kp", &[400.0, 400.0, 400.0, 10.0, 10.0, 10.0]);
    gains.extend(pairs("tau_rate_max", &[1000.0; DOF]));
    let result = regulate(2, &gains, [0.05, -0.04, 0.03], 5.0);
    eprintln!(
        "Cartesian PD regulation: err_pos {:.3e} m, err_ori {:.3e} rad, |dq| {:.3e} rad/s",
        result.final_err_pos, result.final_err_ori, result.final_speed
    );
    assert!(result.final_err_pos < 1e-3, "{}", result.final_err_pos);
    assert!(result.final_err_ori < 1e-2, "{}", result.final_err_ori);
}
