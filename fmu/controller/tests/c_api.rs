//! The controller FMU binary through its C ABI (libloading): the layer's conformance
//! checks, then the controller-specific semantics (start values, feedthrough, commit on
//! fmi2DoStep, tunable gains, structural parameters, status).

mod common;

use common::*;
use fmu::fmi2_types::Fmi2Status;
use fmu::Causality;
use fmu_conformance::{self as conformance, real_vrs, TestInstance};
use fmu_controller::controller_variables::{
    law_index, limit_to_fmu, null_projector_index, reference_index, start_params, task_index,
};
use fmu_controller::robot::{DOF, JOINT_LIMITS};

/// Inputs at the home posture with a desired pose `offset` metres away along x.
fn home_inputs(offset: f64, dq_scale: f64) -> Vec<(u32, f64)> {
    let mut inputs = pairs("q", &HOME);
    inputs.extend(pairs(
        "dq",
        &std::array::from_fn::<f64, DOF, _>(|i| dq_scale * (i as f64 + 1.0)),
    ));
    inputs.extend(pairs("p_d", &[0.3 + offset, 0.0, 0.5]));
    inputs.extend(pairs("quat_d", &[0.0, 1.0, 0.0, 0.0]));
    inputs
}

fn outputs() -> Vec<u32> {
    real_vrs(table(), Causality::Output)
}

fmu_conformance::layer_conformance_tests!();

#[test]
fn non_finite_inputs_are_rejected_with_a_log_line_and_finite_torques() {
    conformance::check_non_finite_inputs(&library(), guid(), table()).unwrap();
    for (name, bad) in [("dq[3]", f64::NAN), ("p_d[2]", f64::INFINITY)] {
        let library = library();
        let inst = TestInstance::new(&library, "nan", guid()).unwrap();
        inst.initialize(&[]).unwrap();
        set_reals(&inst, &home_inputs(0.05, 0.1));
        let before = get_reals(&inst, &vrs("tau", DOF));
        assert_eq!(inst.set_real(&[vr(name)], &[bad]), Fmi2Status::Error);
        assert!(inst
            .sink
            .records()
            .iter()
            .any(|r| r.status == Fmi2Status::Error && r.message.contains(name)));
        let (_, after) = inst.get_real(&vrs("tau", DOF));
        assert!(after.iter().all(|t| t.is_finite()), "{after:?}");
        assert_eq!(after, before, "a rejected input changed the torque");
    }
}

#[test]
fn instances_are_independent_also_on_threads() {
    conformance::check_independent_instances(
        &library(),
        guid(),
        &home_inputs(0.05, 0.1),
        &home_inputs(-0.08, -0.2),
        &outputs(),
    )
    .unwrap();
}

#[test]
fn reset_reproduces_the_first_run_and_restores_start_values() {
    let rate_limited: Vec<(u32, f64)> = vrs("tau_rate_max", DOF)
        .into_iter()
        .map(|vr| (vr, 500.0))
        .chain([(vr("kp[1]"), 900.0)])
        .collect();
    conformance::check_reset_rerun(
        &library(),
        guid(),
        &rate_limited,
        &home_inputs(0.05, 0.1),
        &outputs(),
    )
    .unwrap();
}

#[test]
fn fmu_state_rollback_in_memory_continues_identically() {
    let library = library();
    let inst = TestInstance::new(&library, "state", guid()).unwrap();
    inst.initialize(&pairs("tau_rate_max", &[300.0; DOF]))
        .unwrap();
    let inputs = home_inputs(0.05, 0.1);
    inst.run(0.0, 0.001, 30, &inputs, &outputs()).unwrap();
    let mut state = std::ptr::null_mut();
    // SAFETY: live component and state pointer.
    unsafe {
        assert_eq!(
            (inst.api.get_fmu_state)(inst.component, &mut state),
            Fmi2Status::Ok
        );
    }
    let continuation = inst.run(0.030, 0.001, 50, &inputs, &outputs()).unwrap();
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            (inst.api.set_fmu_state)(inst.component, state),
            Fmi2Status::Ok
        );
    }
    assert_eq!(
        inst.run(0.030, 0.001, 50, &inputs, &outputs()).unwrap(),
        continuation
    );
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            (inst.api.free_fmu_state)(inst.component, &mut state),
            Fmi2Status::Ok
        );
    }
}

/// The serialized FMU state of `inst`.
fn serialized_state(inst: &TestInstance) -> Vec<u8> {
    let api = inst.api;
    let mut state = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: live component, valid state pointer and buffer size.
    unsafe {
        assert_eq!(
            (api.get_fmu_state)(inst.component, &mut state),
            Fmi2Status::Ok
        );
        assert_eq!(
            (api.serialized_fmu_state_size)(inst.component, state, &mut size),
            Fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            (api.serialize_fmu_state)(inst.component, state, bytes.as_mut_ptr().cast(), size),
            Fmi2Status::Ok
        );
        assert_eq!(
            (api.free_fmu_state)(inst.component, &mut state),
            Fmi2Status::Ok
        );
        bytes
    }
}

/// Deserializes `bytes` into `inst` and continues from that state.
fn restore_serialized(inst: &TestInstance, bytes: &[u8]) {
    let api = inst.api;
    let mut restored = std::ptr::null_mut();
    // SAFETY: live component, valid state pointer and buffer size.
    unsafe {
        assert_eq!(
            (api.deserialize_fmu_state)(
                inst.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut restored
            ),
            Fmi2Status::Ok,
            "log: {:?}",
            inst.sink.records()
        );
        assert_eq!(
            (api.set_fmu_state)(inst.component, restored),
            Fmi2Status::Ok
        );
        assert_eq!(
            (api.free_fmu_state)(inst.component, &mut restored),
            Fmi2Status::Ok
        );
    }
}

/// An instance after `inst.run` of 30 steps with a minimum-jerk reference (the start
/// matters), an active rate limit (the previous torque matters) and, if `damped`, a DLS
/// threshold above σ_min at the home posture (the σ_min tracker's state shows in τ).
fn stateful_instance<'lib>(
    library: &'lib fmu_conformance::FmuLibrary,
    damped: bool,
) -> TestInstance<'lib> {
    let inst = TestInstance::new(library, "state", guid()).unwrap();
    let discrete = DiscreteApi::load();
    enter_initialization(&inst);
    assert_eq!(
        discrete.set_integer(&inst, vr("reference"), 1),
        Fmi2Status::Ok
    );
    set_reals(&inst, &pairs("tau_rate_max", &[200.0; DOF]));
    set_reals(&inst, &pairs("ref_p", &[0.35, 0.1, 0.45]));
    if damped {
        set_reals(&inst, &[(vr("dls_sigma_threshold"), DAMPED_THRESHOLD)]);
    }
    exit_initialization(&inst);
    inst.run(0.0, 0.001, 30, &home_inputs(0.0, 0.1), &outputs())
        .unwrap();
    inst
}

/// A DLS threshold above σ_min at the home posture of the default arm.
const DAMPED_THRESHOLD: f64 = 2.0;

#[test]
fn serialized_state_continues_bit_for_bit_in_another_instance() {
    let library = library();
    let sigma = outputs()
        .iter()
        .position(|&o| o == vr("sigma_min"))
        .unwrap();
    for damped in [false, true] {
        let inst = stateful_instance(&library, damped);
        let other = TestInstance::new(&library, "other", guid()).unwrap();
        restore_serialized(&other, &serialized_state(&inst));
        let inputs = home_inputs(0.0, 0.1);
        let continuation = inst.run(0.030, 0.001, 50, &inputs, &outputs()).unwrap();
        let restored = other.run(0.030, 0.001, 50, &inputs, &outputs()).unwrap();
        let bits = |trace: &[Vec<f64>]| -> Vec<Vec<u64>> {
            trace
                .iter()
                .map(|row| row.iter().map(|v| v.to_bits()).collect())
                .collect()
        };
        let (restored, continuation) = (bits(&restored), bits(&continuation));
        if let Some(k) = (0..continuation.len()).find(|&k| restored[k] != continuation[k]) {
            panic!(
                "damped: {damped}: step {k} differs after deserialization (bits): {:?} vs {:?}",
                restored[k], continuation[k]
            );
        }
        // The damping is active (σ_min below the threshold) exactly in the damped run.
        let threshold = if damped {
            DAMPED_THRESHOLD
        } else {
            start_params().dls_sigma_threshold
        };
        for row in &continuation {
            let row: Vec<f64> = row.iter().map(|&b| f64::from_bits(b)).collect();
            assert_eq!(row[sigma] < threshold, damped, "σ_min {}", row[sigma]);
        }
    }
}

#[test]
fn fmu_state_rollback_passes_the_layer_conformance_check() {
    conformance::check_fmu_state_rollback(&library(), guid(), &home_inputs(0.05, 0.1), &outputs())
        .unwrap();
}

#[test]
fn corrupt_serialized_states_are_refused_by_name_and_change_nothing() {
    let run = conformance::check_corrupted_serialized_states(
        &library(),
        guid(),
        &home_inputs(0.05, 0.1),
        &outputs(),
    )
    .unwrap();
    assert!(run.contains(&"a model array one short"), "{run:?}");
    assert_eq!(run.len(), 14, "{run:?}");
}

#[test]
fn start_values_in_the_binary_are_the_control_defaults_with_effort_limits() {
    let library = library();
    let inst = TestInstance::new(&library, "start", guid()).unwrap();
    let discrete = DiscreteApi::load();
    enter_initialization(&inst);
    let params = start_params();
    let scalar = |name: &str| get_reals(&inst, &[vr(name)])[0];
    assert_eq!(get_reals(&inst, &vrs("kp", 6)), params.kp);
    assert_eq!(get_reals(&inst, &vrs("kd", 6)), params.kd);
    assert_eq!(get_reals(&inst, &vrs("zeta", 6)), params.zeta);
    assert_eq!(get_reals(&inst, &vrs("kp_joint", DOF)), params.kp_joint);
    assert_eq!(get_reals(&inst, &vrs("kd_joint", DOF)), params.kd_joint);
    let effort: Vec<f64> = JOINT_LIMITS.iter().map(|l| l.effort).collect();
    assert_eq!(get_reals(&inst, &vrs("tau_max", DOF)), effort);
    assert_eq!(
        get_reals(&inst, &vrs("tau_rate_max", DOF)),
        params.tau_rate_max.map(limit_to_fmu)
    );
    assert_eq!(scalar("kp_null"), params.kp_null);
    assert_eq!(scalar("kd_null"), params.kd_null);
    assert_eq!(scalar("tau_null_max"), limit_to_fmu(params.tau_null_max));
    assert_eq!(scalar("dls_sigma_threshold"), params.dls_sigma_threshold);
    assert_eq!(scalar("dls_lambda_max"), params.dls_lambda_max);
    assert_eq!(scalar("err_clip_pos"), params.err_clip_pos);
    assert_eq!(scalar("err_clip_ori"), params.err_clip_ori);
    assert_eq!(scalar("joint_limit_gain"), params.joint_limit_gain);
    assert_eq!(scalar("joint_limit_margin"), params.joint_limit_margin);
    assert_eq!(scalar("ref_duration"), params.ref_duration);
    assert_eq!(get_reals(&inst, &vrs("ref_quat", 4)), params.ref_quat);
    for (name, expected) in [
        ("law", law_index(params.law)),
        ("task", task_index(params.task)),
        ("reference", reference_index(params.reference)),
        (
            "null_projector",
            null_projector_index(params.null_projector),
        ),
    ] {
        assert_eq!(
            get_integer(&inst, vr(name)),
            (Fmi2Status::Ok, expected),
            "{name}"
        );
    }
    for (name, expected) in [
        ("use_damping_ratio", params.use_damping_ratio),
        ("gravity_comp", params.gravity_comp),
        ("coriolis_comp", params.coriolis_comp),
        ("use_q_null_input", params.use_q_null_input),
        ("axis_mask[4]", params.axis_mask[3]),
    ] {
        assert_eq!(
            discrete.get_boolean(&inst, vr(name)),
            (Fmi2Status::Ok, expected),
            "{name}"
        );
    }
    assert_eq!(law_index(params.law), 4, "the default law is OSID");
}

#[test]
fn full_calling_sequence_gives_finite_consistent_outputs() {
    let library = library();
    let inst = TestInstance::new(&library, "sequence", guid()).unwrap();
    let discrete = DiscreteApi::load();
    enter_initialization(&inst);
    assert_eq!(discrete.set_integer(&inst, vr("law"), 2), Fmi2Status::Ok);
    set_reals(&inst, &home_inputs(0.02, 0.0));
    exit_initialization(&inst);
    let mut time = 0.0;
    for _ in 0..100 {
        set_reals(&inst, &home_inputs(0.02, 0.05));
        let values = get_reals(&inst, &outputs());
        assert!(values.iter().all(|v| v.is_finite()));
        assert_eq!(get_integer(&inst, vr("status")), (Fmi2Status::Ok, 0));
        assert_eq!(inst.do_step(time, 0.001), Fmi2Status::Ok);
        time += 0.001;
    }
    let quat = get_reals(&inst, &vrs("quat", 4));
    let norm: f64 = quat.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-12 && quat[0] >= 0.0, "{quat:?}");
    let p = get_reals(&inst, &vrs("p", 3));
    let p_ref = get_reals(&inst, &vrs("p_ref", 3));
    let err_pos = get_reals(&inst, &[vr("err_pos")])[0];
    let distance = p
        .iter()
        .zip(&p_ref)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        (err_pos - distance).abs() < 1e-15,
        "{err_pos} vs {distance}"
    );
    assert_eq!(p_ref, vec![0.3 + 0.02, 0.0, 0.5], "p_ref is the p_d input");
    // SAFETY: live component.
    unsafe {
        assert_eq!((inst.api.terminate)(inst.component), Fmi2Status::Ok);
    }
}

#[test]
fn torque_follows_the_inputs_without_a_step() {
    let library = library();
    let inst = TestInstance::new(&library, "feedthrough", guid()).unwrap();
    inst.initialize(&[]).unwrap();
    set_reals(&inst, &home_inputs(0.05, 0.0));
    let tau = vrs("tau", DOF);
    let first = get_reals(&inst, &tau);
    let p_first = get_reals(&inst, &vrs("p", 3));
    let mut moved = HOME;
    moved[1] += 0.05;
    set_reals(&inst, &pairs("q", &moved));
    let second = get_reals(&inst, &tau);
    assert_ne!(first, second, "tau did not follow q without fmi2DoStep");
    assert_ne!(p_first, get_reals(&inst, &vrs("p", 3)));
    // Back to the first inputs: evaluation without a step changed no controller state.
    set_reals(&inst, &pairs("q", &HOME));
    assert_eq!(get_reals(&inst, &tau), first);
    // Repeated gets are the same evaluation.
    assert_eq!(get_reals(&inst, &tau), first);
}

#[test]
fn do_step_commits_the_evaluation_for_the_rate_limit() {
    // With |dτ/dt| ≤ 100 N·m/s and h = 1 ms, τ moves by at most 0.1 N·m per committed step,
    // measured from the committed torque however many evaluations happen in between.
    let library = library();
    let inst = TestInstance::new(&library, "rate", guid()).unwrap();
    inst.initialize(&pairs("tau_rate_max", &[100.0; DOF]))
        .unwrap();
    set_reals(&inst, &home_inputs(0.0, 0.0));
    let tau = vrs("tau", DOF);
    let committed = get_reals(&inst, &tau);
    assert_eq!(inst.do_step(0.0, 0.001), Fmi2Status::Ok);
    for offset in [0.1, 0.15, 0.12] {
        set_reals(&inst, &home_inputs(offset, 0.0));
        let limited = get_reals(&inst, &tau);
        let largest = limited
            .iter()
            .zip(&committed)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!((largest - 0.1).abs() < 1e-12, "largest change {largest}");
        assert_eq!(
            DiscreteApi::load().get_boolean(&inst, vr("saturated")),
            (Fmi2Status::Ok, true)
        );
    }
    let before_step = get_reals(&inst, &tau);
    assert_eq!(inst.do_step(0.001, 0.001), Fmi2Status::Ok);
    // Read after the step, the held inputs are evaluated (lazily) at t + h from the new
    // committed torque.
    let after_step = get_reals(&inst, &tau);
    let largest = after_step
        .iter()
        .zip(&before_step)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!((largest - 0.1).abs() < 1e-12, "largest change {largest}");
}

#[test]
fn tunable_gain_changes_take_effect_at_the_next_get() {
    let library = library();
    let inst = TestInstance::new(&library, "tunable", guid()).unwrap();
    let discrete = DiscreteApi::load();
    inst.initialize(&[]).unwrap();
    let inputs = home_inputs(0.01, 0.0);
    inst.run(0.0, 0.001, 5, &inputs, &outputs()).unwrap();
    let tau = vrs("tau", DOF);
    let before = get_reals(&inst, &tau);
    set_reals(&inst, &pairs("kp", &[1600.0; 6]));
    let stiffer = get_reals(&inst, &tau);
    assert_ne!(before, stiffer);
    assert_eq!(
        discrete.set_boolean(&inst, vr("gravity_comp"), false),
        Fmi2Status::Ok
    );
    assert_ne!(get_reals(&inst, &tau), stiffer);
    // Out-of-range gains are refused by the table's min/max.
    assert_eq!(inst.set_real(&[vr("kp[1]")], &[-1.0]), Fmi2Status::Error);
    // The structural law cannot change after initialization (this call is also refused).
    let fresh = TestInstance::new(&library, "structural", guid()).unwrap();
    fresh.initialize(&[]).unwrap();
    assert_eq!(
        discrete.set_integer(&fresh, vr("law"), 0),
        Fmi2Status::Error
    );
    assert!(fresh
        .sink
        .records()
        .iter()
        .any(|r| r.message.contains("law")));
}

#[test]
fn invalid_parameter_values_are_an_error_with_a_log_line() {
    let library = library();
    let inst = TestInstance::new(&library, "invalid", guid()).unwrap();
    enter_initialization(&inst);
    set_reals(&inst, &[(vr("tau_max[2]"), 0.0)]);
    // SAFETY: live component.
    let status = unsafe { (inst.api.exit_initialization_mode)(inst.component) };
    assert_eq!(status, Fmi2Status::Error);
    assert!(inst
        .sink
        .records()
        .iter()
        .any(|r| r.message.contains("tau_max")));
}

#[test]
fn a_zero_desired_quaternion_is_reported_in_status_with_the_torque_held() {
    let library = library();
    let inst = TestInstance::new(&library, "status", guid()).unwrap();
    inst.initialize(&[]).unwrap();
    let inputs = home_inputs(0.02, 0.0);
    inst.run(0.0, 0.001, 3, &inputs, &outputs()).unwrap();
    let tau = vrs("tau", DOF);
    set_reals(&inst, &inputs);
    let good = get_reals(&inst, &tau);
    assert_eq!(inst.do_step(0.003, 0.001), Fmi2Status::Ok);
    set_reals(&inst, &pairs("quat_d", &[0.0; 4]));
    assert_eq!(get_integer(&inst, vr("status")), (Fmi2Status::Ok, 2));
    assert_eq!(get_reals(&inst, &tau), good, "tau is the last good torque");
}

#[test]
fn internal_reference_starts_at_the_experiment_start_time() {
    // The model learns the start time at the first fmi2DoStep: a minimum-jerk run from
    // t = 5 s gives the same reference trace as one from t = 0, ending on ref_p.
    let library = library();
    let discrete = DiscreteApi::load();
    let target = [0.35, 0.1, 0.45];
    let trace = |start_time: f64| -> Vec<Vec<f64>> {
        let inst = TestInstance::new(&library, "start-time", guid()).unwrap();
        enter_initialization_at(&inst, start_time);
        assert_eq!(
            discrete.set_integer(&inst, vr("reference"), 1),
            Fmi2Status::Ok
        );
        set_reals(&inst, &pairs("ref_p", &target));
        set_reals(&inst, &[(vr("ref_duration"), 0.1)]);
        set_reals(&inst, &home_inputs(0.0, 0.0));
        exit_initialization(&inst);
        let observed = vrs("p_ref", 3);
        let mut trace = vec![get_reals(&inst, &observed)];
        trace.extend(
            inst.run(start_time, 0.001, 150, &home_inputs(0.0, 0.0), &observed)
                .unwrap(),
        );
        trace
    };
    let from_zero = trace(0.0);
    // Elapsed times (5 + k·h) − 5 and k·h differ by rounding (≤ 1e-15 s), nothing more;
    // a motion timed from t = 0 would instead be at ref_p from the first sample.
    for (late, early) in trace(5.0).iter().zip(&from_zero) {
        for (a, b) in late.iter().zip(early) {
            assert!((a - b).abs() < 1e-12, "{late:?} vs {early:?}");
        }
    }
    assert_eq!(from_zero.last().unwrap(), &target.to_vec());
    assert_ne!(
        from_zero[0],
        target.to_vec(),
        "the motion starts at the start pose"
    );
}
