//! Shared helpers of the controller FMU's C-ABI tests: the cdylib, variable lookup by
//! name, the Integer/Boolean setters the conformance API does not resolve.

#![allow(dead_code)]

use fmu::fmi2_types::{Fmi2Boolean, Fmi2Status};
use fmu::{FmuModel, VariableTable};
use fmu_conformance::{FmuLibrary, GetBooleanFn, SetBooleanFn, SetIntegerFn, TestInstance};
use fmu_controller::ControllerModel;
use std::path::PathBuf;

/// Home posture of the default 7-DOF arm (away from singularities and limits).
pub const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// The cdylib cargo built for this test run (next to the test executable).
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .expect("target/<profile>/deps")
        .join("libfmu_controller.so")
}

/// The loaded controller FMU binary.
pub fn library() -> FmuLibrary {
    FmuLibrary::load(&library_path()).expect("load the controller cdylib")
}

/// The GUID the binary expects.
pub fn guid() -> &'static str {
    &ControllerModel::info().guid
}

/// The variable table.
pub fn table() -> &'static VariableTable {
    ControllerModel::variables()
}

/// Value reference of `name`.
pub fn vr(name: &str) -> u32 {
    table()
        .by_name(name)
        .map(|(vr, _)| vr)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// Value references of `name[1..=len]`.
pub fn vrs(name: &str, len: usize) -> Vec<u32> {
    (1..=len).map(|i| vr(&format!("{name}[{i}]"))).collect()
}

/// `(vr, value)` pairs for `name[i] = values[i-1]`.
pub fn pairs(name: &str, values: &[f64]) -> Vec<(u32, f64)> {
    vrs(name, values.len())
        .into_iter()
        .zip(values.iter().copied())
        .collect()
}

/// fmi2SetInteger, fmi2SetBoolean and fmi2GetBoolean of the controller binary.
pub struct DiscreteApi {
    set_integer: SetIntegerFn,
    set_boolean: SetBooleanFn,
    get_boolean: GetBooleanFn,
    _library: libloading::Library,
}

impl DiscreteApi {
    /// Resolves the three functions from the controller cdylib.
    pub fn load() -> Self {
        // SAFETY: the FMU binary has no load-time side effects; the symbols have the
        // FMI 2.0 signatures they are read as.
        unsafe {
            let library = libloading::Library::new(library_path()).expect("load the cdylib");
            let set_integer = *library
                .get::<SetIntegerFn>(b"fmi2SetInteger\0")
                .expect("fmi2SetInteger");
            let set_boolean = *library
                .get::<SetBooleanFn>(b"fmi2SetBoolean\0")
                .expect("fmi2SetBoolean");
            let get_boolean = *library
                .get::<GetBooleanFn>(b"fmi2GetBoolean\0")
                .expect("fmi2GetBoolean");
            DiscreteApi {
                set_integer,
                set_boolean,
                get_boolean,
                _library: library,
            }
        }
    }

    /// fmi2SetInteger of one variable.
    pub fn set_integer(&self, inst: &TestInstance, vr: u32, value: i32) -> Fmi2Status {
        // SAFETY: live component, one-element arrays.
        unsafe { (self.set_integer)(inst.component, &vr, 1, &value) }
    }

    /// fmi2SetBoolean of one variable.
    pub fn set_boolean(&self, inst: &TestInstance, vr: u32, value: bool) -> Fmi2Status {
        let value = Fmi2Boolean::from(value);
        // SAFETY: live component, one-element arrays.
        unsafe { (self.set_boolean)(inst.component, &vr, 1, &value) }
    }

    /// fmi2GetBoolean of one variable.
    pub fn get_boolean(&self, inst: &TestInstance, vr: u32) -> (Fmi2Status, bool) {
        let mut value: Fmi2Boolean = -1;
        // SAFETY: live component, one-element arrays.
        let status = unsafe { (self.get_boolean)(inst.component, &vr, 1, &mut value) };
        (status, value != 0)
    }
}

/// fmi2GetInteger of one variable.
pub fn get_integer(inst: &TestInstance, vr: u32) -> (Fmi2Status, i32) {
    let mut value = -1;
    // SAFETY: live component, one-element arrays.
    let status = unsafe { (inst.api.get_integer)(inst.component, &vr, 1, &mut value) };
    (status, value)
}

/// fmi2SetupExperiment(0) + fmi2EnterInitializationMode.
pub fn enter_initialization(inst: &TestInstance) {
    enter_initialization_at(inst, 0.0);
}

/// fmi2SetupExperiment(start_time) + fmi2EnterInitializationMode.
pub fn enter_initialization_at(inst: &TestInstance, start_time: f64) {
    // SAFETY: live component.
    unsafe {
        assert_eq!(
            (inst.api.setup_experiment)(inst.component, 0, 0.0, start_time, 0, 0.0),
            Fmi2Status::Ok
        );
        assert_eq!(
            (inst.api.enter_initialization_mode)(inst.component),
            Fmi2Status::Ok
        );
    }
}

/// fmi2ExitInitializationMode.
pub fn exit_initialization(inst: &TestInstance) {
    // SAFETY: live component.
    let status = unsafe { (inst.api.exit_initialization_mode)(inst.component) };
    assert_eq!(status, Fmi2Status::Ok, "log: {:?}", inst.sink.records());
}

/// Sets `pairs` with one fmi2SetReal call, asserting success.
pub fn set_reals(inst: &TestInstance, pairs: &[(u32, f64)]) {
    let (vrs, values): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
    assert_eq!(
        inst.set_real(&vrs, &values),
        Fmi2Status::Ok,
        "log: {:?}",
        inst.sink.records()
    );
}

/// fmi2GetReal of `vrs`, asserting success.
pub fn get_reals(inst: &TestInstance, vrs: &[u32]) -> Vec<f64> {
    let (status, values) = inst.get_real(vrs);
    assert_eq!(status, Fmi2Status::Ok, "log: {:?}", inst.sink.records());
    values
}
