//! Lazy evaluation after fmi2DoStep, through the layer's own `Instance` (in process, so
//! the model's thread-local evaluation counter is visible): one control-law evaluation
//! per set → get → step cycle, and the outputs read after a step are the law at t + h
//! for the held inputs, equal bit for bit to a `control::Controller` driven directly.

use fmu::fmi2_types::Fmi2Status;
use fmu::instance::Instance;
use fmu::logger::Logger;
use fmu::{Causality, FmuModel};
use fmu_controller::controller_model::{law_evaluations_on_this_thread, DEFAULT_STEP_SIZE};
use fmu_controller::controller_variables::start_params;
use fmu_controller::robot::{Model, DOF};
use fmu_controller::ControllerModel;

const HOME: [f64; DOF] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const STEP: f64 = DEFAULT_STEP_SIZE;

fn vr(name: &str) -> u32 {
    ControllerModel::variables()
        .by_name(name)
        .map(|(vr, _)| vr)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn vrs(name: &str, len: usize) -> Vec<u32> {
    (1..=len).map(|i| vr(&format!("{name}[{i}]"))).collect()
}

/// Controller inputs of cycle `k`: home posture, a joint velocity varying with k, a
/// desired pose 4 cm from the home pose.
fn inputs(k: usize) -> control::Inputs<DOF> {
    control::Inputs {
        q: HOME,
        dq: std::array::from_fn(|i| 0.02 * (i as f64 + 1.0) * (0.3 * k as f64).sin()),
        p_d: [0.34, 0.0, 0.5],
        quat_d: [0.0, 1.0, 0.0, 0.0],
        ..control::Inputs::default()
    }
}

/// The (vr, value) pairs of the FMU inputs that `inputs` sets.
fn input_pairs(inputs: &control::Inputs<DOF>) -> Vec<(u32, f64)> {
    let mut pairs = Vec::new();
    for (name, values) in [
        ("q", &inputs.q[..]),
        ("dq", &inputs.dq[..]),
        ("p_d", &inputs.p_d[..]),
        ("quat_d", &inputs.quat_d[..]),
    ] {
        pairs.extend(
            vrs(name, values.len())
                .into_iter()
                .zip(values.iter().copied()),
        );
    }
    pairs
}

const REF_P: [f64; 3] = [0.35, 0.1, 0.45];
const REF_DURATION: f64 = 0.05;
const TAU_RATE_MAX: f64 = 300.0;

/// A time-dependent law whose torque depends on the committed one: a minimum-jerk
/// reference and an active torque-rate limit, so evaluating at t instead of t + h, or
/// from the wrong previous torque, shows in τ.
fn params() -> control::Params<DOF> {
    control::Params {
        reference: control::ReferenceKind::MinimumJerk,
        ref_p: REF_P,
        ref_duration: REF_DURATION,
        tau_rate_max: [TAU_RATE_MAX; DOF],
        ..start_params()
    }
}

fn initialized_instance() -> Instance<ControllerModel> {
    let logger = Logger::new(None, std::ptr::null_mut(), "lazy", false);
    let mut instance = Instance::<ControllerModel>::new(logger, None);
    assert_eq!(instance.setup_experiment(0.0, None), Fmi2Status::Ok);
    assert_eq!(instance.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        instance.set_values("fmi2SetInteger", &[vr("reference")], |_| 1i32),
        Fmi2Status::Ok
    );
    let mut reals: Vec<(u32, f64)> = vrs("ref_p", 3).into_iter().zip(REF_P).collect();
    reals.push((vr("ref_duration"), REF_DURATION));
    reals.extend(
        vrs("tau_rate_max", DOF)
            .into_iter()
            .map(|vr| (vr, TAU_RATE_MAX)),
    );
    let (vrs, values): (Vec<u32>, Vec<f64>) = reals.into_iter().unzip();
    assert_eq!(
        instance.set_values("fmi2SetReal", &vrs, |i| values[i]),
        Fmi2Status::Ok
    );
    assert_eq!(instance.exit_initialization_mode(), Fmi2Status::Ok);
    instance
}

fn set(instance: &mut Instance<ControllerModel>, inputs: &control::Inputs<DOF>) {
    let (vrs, values): (Vec<u32>, Vec<f64>) = input_pairs(inputs).into_iter().unzip();
    assert_eq!(
        instance.set_values("fmi2SetReal", &vrs, |i| values[i]),
        Fmi2Status::Ok
    );
}

/// Every Real output, in value-reference order.
fn get(instance: &mut Instance<ControllerModel>) -> Vec<f64> {
    let outputs = fmu_conformance::real_vrs(ControllerModel::variables(), Causality::Output);
    let mut got = vec![f64::NAN; outputs.len()];
    assert_eq!(
        instance.get_values("fmi2GetReal", &outputs, |i, v: f64| got[i] = v),
        Fmi2Status::Ok
    );
    got
}

/// τ and σ_min as `get` orders them.
fn tau_and_sigma(outputs: &[f64]) -> (Vec<f64>, f64) {
    let all = fmu_conformance::real_vrs(ControllerModel::variables(), Causality::Output);
    let at = |vr: u32| outputs[all.iter().position(|&o| o == vr).expect("an output")];
    (
        vrs("tau", DOF).into_iter().map(at).collect(),
        at(vr("sigma_min")),
    )
}

fn reference_controller() -> control::Controller<Model, DOF> {
    control::Controller::new(Model, params()).expect("valid parameters")
}

#[test]
fn one_law_evaluation_per_set_get_step_cycle() {
    let mut instance = initialized_instance();
    let mut time = 0.0;
    for k in 0..50 {
        let before = law_evaluations_on_this_thread();
        set(&mut instance, &inputs(k));
        get(&mut instance);
        get(&mut instance);
        assert_eq!(instance.do_step(time, STEP), Fmi2Status::Ok);
        time += STEP;
        assert_eq!(
            law_evaluations_on_this_thread() - before,
            1,
            "law evaluations in cycle {k}"
        );
    }
    // set → step without a get: the step evaluates once, for the inputs just set.
    let before = law_evaluations_on_this_thread();
    set(&mut instance, &inputs(50));
    assert_eq!(instance.do_step(time, STEP), Fmi2Status::Ok);
    assert_eq!(law_evaluations_on_this_thread() - before, 1);
    // A step with nothing set and nothing read evaluates the held inputs at its start, once.
    let before = law_evaluations_on_this_thread();
    assert_eq!(instance.do_step(time + STEP, STEP), Fmi2Status::Ok);
    assert_eq!(law_evaluations_on_this_thread() - before, 1);
}

#[test]
fn outputs_after_a_step_are_the_law_at_the_next_time_for_the_held_inputs() {
    let mut instance = initialized_instance();
    let mut controller = reference_controller();
    let mut expected = control::Outputs::default();
    let mut time = 0.0;
    for k in 0..40 {
        let held = inputs(k);
        set(&mut instance, &held);
        if k % 3 != 0 {
            // Some cycles read before the step, some do not: the committed torque is the
            // law for the inputs at `time` either way.
            get(&mut instance);
        }
        controller
            .step(time, STEP, &held, &mut expected)
            .expect("a regular step");
        assert_eq!(instance.do_step(time, STEP), Fmi2Status::Ok);
        time += STEP;
        // Read right after the step, no new inputs: the law at t + h for the held inputs.
        let mut lookahead = controller.clone();
        lookahead
            .step(time, STEP, &held, &mut expected)
            .expect("a regular step");
        let (tau, sigma_min) = tau_and_sigma(&get(&mut instance));
        assert_eq!(tau, expected.tau.to_vec(), "τ after step {k}");
        assert_eq!(sigma_min.to_bits(), expected.sigma_min.to_bits());
    }
}

#[test]
fn outputs_after_the_last_step_are_current_after_terminate() {
    let mut instance = initialized_instance();
    let mut controller = reference_controller();
    let mut expected = control::Outputs::default();
    let held = inputs(3);
    set(&mut instance, &held);
    controller
        .step(0.0, STEP, &held, &mut expected)
        .expect("a regular step");
    assert_eq!(instance.do_step(0.0, STEP), Fmi2Status::Ok);
    assert_eq!(instance.terminate(), Fmi2Status::Ok);
    controller
        .step(STEP, STEP, &held, &mut expected)
        .expect("a regular step");
    let (tau, _) = tau_and_sigma(&get(&mut instance));
    assert_eq!(tau, expected.tau.to_vec());
}
