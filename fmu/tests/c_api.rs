//! The layer through the C ABI of the example FMU `examples/first_order_lag.rs`
//! (built by cargo as target/<profile>/examples/libfirst_order_lag.so).

mod common;
use common::assert_example_is_fresh;

use fmu::conformance::{self, FmuLibrary, TestInstance};
use fmu::fmi2_types::{Fmi2Boolean, Fmi2Status, FMI2_FALSE};
use std::path::PathBuf;

const GUID_PARTS: [&[u8]; 2] = [b"first_order_lag", env!("CARGO_PKG_VERSION").as_bytes()];

fn guid() -> String {
    fmu::guid::content_guid(&GUID_PARTS)
}

fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps");
    profile.join("examples/libfirst_order_lag.so")
}

fn library() -> FmuLibrary {
    assert_example_is_fresh(&library_path());
    FmuLibrary::load(&library_path())
        .unwrap_or_else(|e| panic!("{e} (cargo test builds the example first)"))
}

// Value references of the example's table: u, y, k_u, k, T, steps, enabled.
const U: u32 = 0;
const Y: u32 = 1;
const K_U: u32 = 2;
const K: u32 = 3;
const T: u32 = 4;
const STEPS: u32 = 5;
const ENABLED: u32 = 6;

#[test]
fn exports_exactly_the_34_functions() {
    conformance::check_exported_symbols(&library_path()).unwrap();
}

#[test]
fn misuse_is_rejected() {
    let library = library();
    conformance::check_version_and_platform(&library).unwrap();
    conformance::check_instantiate_rejections(&library, &guid()).unwrap();
    conformance::check_call_sequence(&library, &guid()).unwrap();
    conformance::check_percent_in_log(&library, &guid()).unwrap();
    conformance::check_log_categories(&library, &guid()).unwrap();
}

#[test]
fn state_rollback_includes_internal_model_state() {
    conformance::check_fmu_state_rollback(&library(), &guid(), &[(U, 0.4)], &[Y, K_U]).unwrap();
    conformance::check_reset_rerun(&library(), &guid(), &[(T, 0.02)], &[(U, 0.4)], &[Y]).unwrap();
    conformance::check_independent_instances(&library(), &guid(), &[(U, 0.4)], &[(U, -1.0)], &[Y])
        .unwrap();
}

#[test]
fn feedthrough_output_follows_the_input_without_a_step() {
    let library = library();
    let inst = TestInstance::new(&library, "feedthrough", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    assert_eq!(inst.set_real(&[U], &[0.25]), Fmi2Status::Ok);
    assert_eq!(inst.get_real(&[K_U]), (Fmi2Status::Ok, vec![0.5]));
    assert_eq!(
        inst.set_real(&[K], &[-4.0]),
        Fmi2Status::Ok,
        "tunable parameter settable after initialization"
    );
    assert_eq!(inst.get_real(&[K_U]), (Fmi2Status::Ok, vec![-1.0]));
}

#[test]
fn step_integrates_exactly_and_counts() {
    let library = library();
    let inst = TestInstance::new(&library, "lag", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    let trace = inst.run(0.0, 0.01, 10, &[(U, 1.0)], &[Y]).unwrap();
    let expected = 2.0 * (1.0 - (-0.1f64 / 0.05).exp());
    assert!(
        (trace[9][0] - expected).abs() < 1e-12,
        "{} vs {expected}",
        trace[9][0]
    );
    let mut steps = 0;
    // SAFETY: one-element arrays on a live instance.
    assert_eq!(
        unsafe { (inst.api.get_integer)(inst.component, &STEPS, 1, &mut steps) },
        Fmi2Status::Ok
    );
    assert_eq!(steps, 10);
}

#[test]
fn fixed_parameters_and_min_max_are_enforced() {
    let library = library();
    let inst = TestInstance::new(&library, "fixed", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    assert_eq!(
        inst.set_real(&[T], &[0.1]),
        Fmi2Status::Error,
        "fixed parameter set after initialization"
    );
    let inst = TestInstance::new(&library, "range", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    assert_eq!(
        inst.set_real(&[K], &[11.0]),
        Fmi2Status::Error,
        "value above max accepted"
    );
    let inst = TestInstance::new(&library, "atomic", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    assert_eq!(inst.set_real(&[U, 99], &[3.0, 1.0]), Fmi2Status::Error);
    // SAFETY: reset on a live instance.
    assert_eq!(unsafe { (inst.api.reset)(inst.component) }, Fmi2Status::Ok);
    inst.initialize(&[]).unwrap();
    assert_eq!(
        inst.get_real(&[U]),
        (Fmi2Status::Ok, vec![0.0]),
        "a failed multi-set must not write partially"
    );
}

#[test]
fn disabled_boolean_parameter_freezes_the_output() {
    let library = library();
    let inst = TestInstance::new(&library, "bool", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    let off: Fmi2Boolean = FMI2_FALSE;
    // SAFETY: one-element arrays on a live instance.
    assert_eq!(
        unsafe { (inst.api.set_boolean)(inst.component, &ENABLED, 1, &off) },
        Fmi2Status::Ok,
        "{:?}",
        inst.sink.records()
    );
    let trace = inst.run(0.0, 0.01, 5, &[(U, 1.0)], &[Y]).unwrap();
    assert_eq!(trace[4][0], 0.0);
}

#[test]
fn a_panic_in_the_model_becomes_a_logged_error() {
    let library = library();
    let inst = TestInstance::new(&library, "panic", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    assert_eq!(inst.set_real(&[U], &[1234.5]), Fmi2Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.001), Fmi2Status::Error);
    let records = inst.sink.records();
    assert!(records.iter().any(|r| r.message.contains("internal error") && r.message.contains("deliberate panic")), "{records:?}");
    assert_eq!(
        inst.do_step(0.0, 0.001),
        Fmi2Status::Error,
        "instance must be in the Error state"
    );
    // SAFETY: reset on a live instance.
    assert_eq!(unsafe { (inst.api.reset)(inst.component) }, Fmi2Status::Ok);
    inst.initialize(&[]).unwrap();
    assert_eq!(
        inst.run(0.0, 0.001, 3, &[(U, 1.0)], &[Y]).map(|t| t.len()),
        Ok(3)
    );
}
