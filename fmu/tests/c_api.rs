//! The layer through the C ABI of the example FMU `examples/first_order_lag.rs`
//! (built by cargo as target/<profile>/examples/libfirst_order_lag.so).

mod common;
use common::assert_example_is_fresh;

use fmu::fmi2_types::{Fmi2Boolean, Fmi2Status, FMI2_FALSE};
use fmu_conformance::{self as conformance, FmuLibrary, TestInstance};
use std::path::PathBuf;

fn guid() -> String {
    common::EXAMPLE_GUID.to_owned()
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
fn corrupt_serialized_states_are_refused_by_name_and_change_nothing() {
    let run =
        conformance::check_corrupted_serialized_states(&library(), &guid(), &[(U, 0.4)], &[Y, K_U])
            .unwrap();
    // The lag's model state is one number: no array to shorten.
    assert!(!run.contains(&"a model array one short"), "{run:?}");
    assert_eq!(run.len(), 13, "{run:?}");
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
    assert_eq!(
        // SAFETY: one-element arrays on a live instance.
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
    assert_eq!(
        // SAFETY: one-element arrays on a live instance.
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

/// Every function taking an `fmi2Component` on `c`, with valid other arguments: all must
/// return fmi2Error (or, for fmi2FreeInstance, do nothing) without touching `c`.
fn assert_handle_rejected(
    api: &conformance::Fmi2Api,
    c: fmu::fmi2_types::Fmi2Component,
    what: &str,
) {
    use fmu::fmi2_types::Fmi2FmuState;
    let vr = [U];
    let mut real = [0.0];
    let mut integer = [0];
    let mut boolean: [Fmi2Boolean; 1] = [0];
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    let mut size = 0usize;
    let mut bytes = [0u8; 16];
    // SAFETY: every array argument is valid for the length passed; `c` itself is never
    // dereferenced by the layer (registry lookup), which is what this checks.
    let statuses = unsafe {
        [
            (api.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            (api.enter_initialization_mode)(c),
            (api.exit_initialization_mode)(c),
            (api.terminate)(c),
            (api.reset)(c),
            (api.get_real)(c, vr.as_ptr(), 1, real.as_mut_ptr()),
            (api.set_real)(c, vr.as_ptr(), 1, real.as_ptr()),
            (api.get_integer)(c, vr.as_ptr(), 1, integer.as_mut_ptr()),
            (api.get_boolean)(c, vr.as_ptr(), 1, boolean.as_mut_ptr()),
            (api.set_boolean)(c, vr.as_ptr(), 1, boolean.as_ptr()),
            (api.do_step)(c, 0.0, 0.001, 1),
            (api.set_debug_logging)(c, 1, 0, std::ptr::null()),
            (api.get_fmu_state)(c, &mut state),
            (api.set_fmu_state)(c, state),
            (api.free_fmu_state)(c, &mut state),
            (api.serialized_fmu_state_size)(c, state, &mut size),
            (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr().cast(), bytes.len()),
            (api.deserialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut state),
        ]
    };
    for (i, status) in statuses.iter().enumerate() {
        assert_eq!(
            *status,
            Fmi2Status::Error,
            "{what}: call {i} returned {status:?}"
        );
    }
    assert!(state.is_null(), "{what}: an FMU state was created");
    // SAFETY: as above; a handle not in the registry is ignored.
    unsafe { (api.free_instance)(c) };
}

#[test]
fn foreign_and_freed_handles_are_rejected_without_being_read() {
    let library = library();
    // A foreign block that starts with the tag the layer used to trust (0x5254_5343_464d_5549,
    // the former INSTANCE_MAGIC) followed by garbage: reading it as an instance is UB.
    let mut foreign = vec![0xA5u64; 64];
    foreign[0] = 0x5254_5343_464d_5549;
    assert_handle_rejected(&library.api, foreign.as_mut_ptr().cast(), "foreign pointer");
    assert!(
        foreign[1..].iter().all(|w| *w == 0xA5),
        "the foreign block was written"
    );
    // A pointer into a live instance (not its start) is not an instance either.
    let live = TestInstance::new(&library, "live", &guid()).unwrap();
    let inside = live.component.cast::<u8>().wrapping_add(8).cast();
    assert_handle_rejected(&library.api, inside, "interior pointer");
    // A freed instance, and its double free.
    let (_sink, callbacks) = conformance::callbacks_with_sink();
    let guid = std::ffi::CString::new(guid()).unwrap();
    // SAFETY: valid strings and callbacks that outlive the instance.
    let freed = unsafe {
        (library.api.instantiate)(
            c"freed".as_ptr(),
            fmu::fmi2_types::FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &*callbacks,
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    assert!(!freed.is_null());
    // SAFETY: a live instance, freed once here.
    unsafe { (library.api.free_instance)(freed) };
    assert_handle_rejected(&library.api, freed, "freed pointer");
    // The live instance is unaffected by all of this.
    live.initialize(&[]).unwrap();
    assert_eq!(live.do_step(0.0, 0.001), Fmi2Status::Ok);
}
