//! Closed loop controller ↔ plant through the `fmi` crate's API: 1 ms communication step
//! for 2 s, the controller's internal minimum-jerk reference (`reference` = 1) from the
//! start tip pose of the arm7 "ready" configuration to a point 5 cm away, same orientation.
//! Master per step (docs/fmu.md "Coupling"): plant q, dq → controller; controller τ
//! (direct feedthrough) → plant; step both.

mod common;

use std::time::Instant;

use common::{array_value_references, import, value_reference, Role, TestResult, DOF};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};

/// arm7 "ready" pose, inside the joint limits [rad].
const READY: [f64; DOF] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
/// Target offset from the start tip position [m]; |offset| = 0.05.
const TARGET_OFFSET: [f64; 3] = [0.03, 0.0, -0.04];
/// Duration of the minimum-jerk motion [s]; the remaining time is for settling.
const MOTION_DURATION: f64 = 1.0;
/// Communication step [s].
const STEP: f64 = 1e-3;
/// Number of communication steps: 2 s.
const STEPS: usize = 2000;
/// Required final position error [m].
const POSITION_TOLERANCE: f64 = 1e-4;
/// Step at the middle of the motion, t = T/2, where the minimum-jerk phase
/// s = 10τ³ − 15τ⁴ + 6τ⁵ is exactly 1/2.
const MIDPOINT_STEP: usize = 500;

#[test]
fn controller_drives_the_plant_to_a_minimum_jerk_target_5_cm_away() -> TestResult {
    assert!((MIDPOINT_STEP as f64 * STEP - 0.5 * MOTION_DURATION).abs() < 1e-12);
    let plant_fmu = import(Role::Plant)?;
    let controller_fmu = import(Role::Controller)?;
    let plant_md = plant_fmu.model_description();
    let controller_md = controller_fmu.model_description();

    let plant_q0 = array_value_references(plant_md, "q0", DOF)?;
    let plant_q = array_value_references(plant_md, "q", DOF)?;
    let plant_dq = array_value_references(plant_md, "dq", DOF)?;
    let plant_p = array_value_references(plant_md, "p", 3)?;
    let plant_quat = array_value_references(plant_md, "quat", 4)?;
    let plant_tau = array_value_references(plant_md, "tau", DOF)?;

    let ctrl_q = array_value_references(controller_md, "q", DOF)?;
    let ctrl_dq = array_value_references(controller_md, "dq", DOF)?;
    let ctrl_tau = array_value_references(controller_md, "tau", DOF)?;
    let ctrl_reference = value_reference(controller_md, "reference")?;
    let ctrl_ref_p = array_value_references(controller_md, "ref_p", 3)?;
    let ctrl_ref_quat = array_value_references(controller_md, "ref_quat", 4)?;
    let ctrl_ref_duration = value_reference(controller_md, "ref_duration")?;
    let ctrl_err_pos = value_reference(controller_md, "err_pos")?;
    let ctrl_p_ref = array_value_references(controller_md, "p_ref", 3)?;
    let ctrl_status = value_reference(controller_md, "status")?;

    let stop = STEP * STEPS as f64;
    let mut plant = plant_fmu.instantiate_cs("plant", false, false)?;
    plant.set_real(&plant_q0, &READY)?;
    FmiInstance::enter_initialization_mode(&mut plant, None, 0.0, Some(stop))?;
    FmiInstance::exit_initialization_mode(&mut plant)?;

    let mut q = [0.0; DOF];
    let mut dq = [0.0; DOF];
    let mut start_p = [0.0; 3];
    let mut start_quat = [0.0; 4];
    plant.get_real(&plant_q, &mut q)?;
    plant.get_real(&plant_dq, &mut dq)?;
    plant.get_real(&plant_p, &mut start_p)?;
    plant.get_real(&plant_quat, &mut start_quat)?;
    assert_eq!(q, READY, "plant q(0) is not q0");
    let target: [f64; 3] = std::array::from_fn(|i| start_p[i] + TARGET_OFFSET[i]);

    let mut controller = controller_fmu.instantiate_cs("controller", false, false)?;
    controller.set_integer(&[ctrl_reference], &[1])?;
    controller.set_real(&ctrl_ref_p, &target)?;
    controller.set_real(&ctrl_ref_quat, &start_quat)?;
    controller.set_real(&[ctrl_ref_duration], &[MOTION_DURATION])?;
    FmiInstance::enter_initialization_mode(&mut controller, None, 0.0, Some(stop))?;
    controller.set_real(&ctrl_q, &q)?;
    controller.set_real(&ctrl_dq, &dq)?;
    FmiInstance::exit_initialization_mode(&mut controller)?;

    let mut tau = [0.0; DOF];
    let mut status = [0];
    let started = Instant::now();
    for k in 0..STEPS {
        let time = k as f64 * STEP;
        controller.set_real(&ctrl_q, &q)?;
        controller.set_real(&ctrl_dq, &dq)?;
        controller.get_real(&ctrl_tau, &mut tau)?;
        controller.get_integer(&[ctrl_status], &mut status)?;
        assert_eq!(
            status[0], 0,
            "controller status {} at t = {time}",
            status[0]
        );
        assert!(
            tau.iter().all(|t| t.is_finite()),
            "non-finite torque at t = {time}: {tau:?}"
        );
        if k == MIDPOINT_STEP {
            check_midpoint(&mut controller, &ctrl_p_ref, &mut plant, &plant_p, &start_p)?;
        }
        plant.set_real(&plant_tau, &tau)?;
        controller.do_step(time, STEP, true)?;
        plant.do_step(time, STEP, true)?;
        plant.get_real(&plant_q, &mut q)?;
        plant.get_real(&plant_dq, &mut dq)?;
    }
    let elapsed = started.elapsed();

    // Outputs at t = 2 s for the final plant state.
    controller.set_real(&ctrl_q, &q)?;
    controller.set_real(&ctrl_dq, &dq)?;
    controller.get_real(&ctrl_tau, &mut tau)?;
    let mut err_pos = [f64::NAN];
    controller.get_real(&[ctrl_err_pos], &mut err_pos)?;
    let mut final_p = [0.0; 3];
    plant.get_real(&plant_p, &mut final_p)?;
    let plant_error = final_p
        .iter()
        .zip(&target)
        .map(|(p, t)| (p - t).powi(2))
        .sum::<f64>()
        .sqrt();
    println!(
        "fmi-crate closed loop: {STEPS} steps of {STEP} s in {:.3} s wall \
         ({:.1} µs/step); final err_pos {:.3e} m, |p_plant - target| {plant_error:.3e} m",
        elapsed.as_secs_f64(),
        elapsed.as_secs_f64() / STEPS as f64 * 1e6,
        err_pos[0]
    );
    assert!(tau.iter().all(|t| t.is_finite()), "final torque {tau:?}");
    assert!(
        err_pos[0] < POSITION_TOLERANCE,
        "controller err_pos {} m at t = {stop} s",
        err_pos[0]
    );
    assert!(
        plant_error < POSITION_TOLERANCE,
        "plant tip {final_p:?} is {plant_error} m from the target {target:?}"
    );
    FmiInstance::terminate(&mut controller)?;
    FmiInstance::terminate(&mut plant)?;
    Ok(())
}

/// At t = T/2 the reference is start + offset/2 (s(1/2) = 1/2 of the quintic
/// 10τ³ − 15τ⁴ + 6τ⁵) and the plant tip tracks it.
fn check_midpoint(
    controller: &mut fmi::fmi2::instance::InstanceCS,
    ctrl_p_ref: &[u32],
    plant: &mut fmi::fmi2::instance::InstanceCS,
    plant_p: &[u32],
    start_p: &[f64; 3],
) -> TestResult {
    let mut p_ref = [0.0; 3];
    let mut p = [0.0; 3];
    controller.get_real(ctrl_p_ref, &mut p_ref)?;
    plant.get_real(plant_p, &mut p)?;
    for i in 0..3 {
        let expected = start_p[i] + 0.5 * TARGET_OFFSET[i];
        assert!(
            (p_ref[i] - expected).abs() < 1e-9,
            "p_ref[{i}] = {} at t = T/2, expected {expected}",
            p_ref[i]
        );
        assert!(
            (p[i] - p_ref[i]).abs() < POSITION_TOLERANCE,
            "plant p[{i}] = {} lags p_ref[{i}] = {} at t = T/2",
            p[i],
            p_ref[i]
        );
    }
    Ok(())
}
