//! Test support of the FMU crates (a dev-dependency only, never linked into an FMU).
//!
//! C-ABI conformance checks of a built FMU binary: loads the
//! shared library with libloading and drives it exactly like an importer would. Each
//! `check_*` returns `Err(description)` on the first violation, so an FMU crate's tests are
//! one line per check (see fmu/plant/tests/c_api.rs).
//!
//! The test logger is a non-variadic function called through the variadic
//! `fmi2CallbackLogger` type: this is ABI-compatible for pointer arguments on the x86-64 and
//! AArch64 System V ABIs (Linux), and the FMU always passes exactly `"%s", message`.

pub mod figures;

use fmu::fmi2_types::*;
use fmu::{BaseType, Causality, VariableTable, FMI2_CS_FUNCTIONS};
use libloading::Library;
use std::ffi::{c_char, CStr, CString};
use std::path::Path;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// The FMU-independent part of the suite as `#[test]` functions, one per check: every FMU
/// crate's `tests/c_api.rs` calls this once, with its own `library()`, `library_path()`,
/// `guid()` and `table()` in scope, and adds only its model-specific checks.
#[macro_export]
macro_rules! layer_conformance_tests {
    () => {
        #[test]
        fn exports_exactly_the_34_functions() {
            $crate::check_exported_symbols(&library_path()).unwrap();
        }

        #[test]
        fn reports_version_and_platform() {
            $crate::check_version_and_platform(&library()).unwrap();
        }

        #[test]
        fn wrong_guid_and_bad_arguments_give_null_and_a_log_line() {
            $crate::check_instantiate_rejections(&library(), guid()).unwrap();
        }

        #[test]
        fn out_of_order_calls_are_errors() {
            $crate::check_call_sequence(&library(), guid()).unwrap();
        }

        #[test]
        fn unknown_value_references_are_rejected() {
            $crate::check_value_reference_checks(&library(), guid(), table()).unwrap();
        }

        #[test]
        fn percent_in_logged_strings_is_verbatim() {
            $crate::check_percent_in_log(&library(), guid()).unwrap();
        }

        #[test]
        fn debug_logging_honours_categories() {
            $crate::check_log_categories(&library(), guid()).unwrap();
        }

        #[test]
        fn survives_1000_instantiate_free_cycles() {
            $crate::check_instantiate_free_cycles(&library(), guid(), 1000).unwrap();
        }

        #[test]
        fn survives_repeated_load_unload() {
            $crate::check_repeated_load_unload(&library_path(), guid(), 20).unwrap();
        }
    };
}

/// The FMU-state checks of an FMU crate's `tests/c_api.rs` (with the same `library()`
/// and `guid()` as [`layer_conformance_tests!`]): `fmi2GetFMUstate`/`fmi2SetFMUstate` and
/// serialization continue bit for bit after `$inputs` (a slice of (value reference,
/// value)) and 30 steps, reading `$outputs`; each of the 14 corrupted serialized states
/// is refused by name and changes nothing.
#[macro_export]
macro_rules! state_conformance_tests {
    ($inputs:expr, $outputs:expr) => {
        #[test]
        fn fmu_state_rollback_and_serialization_continue_identically() {
            $crate::check_fmu_state_rollback(&library(), guid(), &$inputs, &$outputs).unwrap();
        }

        #[test]
        fn corrupt_serialized_states_are_refused_by_name_and_change_nothing() {
            let run =
                $crate::check_corrupted_serialized_states(&library(), guid(), &$inputs, &$outputs)
                    .unwrap();
            assert!(run.contains(&"a model array one short"), "{run:?}");
            assert_eq!(run.len(), 14, "{run:?}");
        }
    };
}

/// One message received by the test logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    /// Instance name argument.
    pub instance: String,
    /// Status argument.
    pub status: Fmi2Status,
    /// Category argument.
    pub category: String,
    /// The format string (must be `"%s"`).
    pub format: String,
    /// The first variadic argument, read as a string when the format is `"%s"`.
    pub message: String,
}

/// Where the test logger stores messages (the `componentEnvironment`).
#[derive(Debug, Default)]
pub struct LogSink {
    records: Mutex<Vec<LogRecord>>,
}

impl LogSink {
    /// Every message so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }
    /// Forgets the messages so far.
    pub fn clear(&self) {
        if let Ok(mut r) = self.records.lock() {
            r.clear();
        }
    }
}

/// The string at `ptr`, or `<NULL>`.
///
/// # Safety
/// A non-NULL `ptr` must point to a NUL-terminated string.
unsafe fn lossy(ptr: *const c_char) -> String {
    if ptr.is_null() {
        String::from("<NULL>")
    } else {
        // SAFETY: non-NULL and NUL-terminated by this function's contract.
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned()
    }
}

unsafe extern "C" fn record_log(
    environment: Fmi2ComponentEnvironment,
    instance: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    format: Fmi2String,
    argument: Fmi2String,
) {
    // SAFETY: the environment is the `LogSink` this harness passed to fmi2Instantiate,
    // which outlives the instance; the strings are NULL or NUL-terminated (FMI logger
    // contract).
    let (sink, format_text, instance, category) = unsafe {
        (
            &*environment.cast::<LogSink>(),
            lossy(format),
            lossy(instance),
            lossy(category),
        )
    };
    let message = if format_text == "%s" {
        // SAFETY: with format "%s" the first variadic argument is a string.
        unsafe { lossy(argument) }
    } else {
        format_text.clone()
    };
    let record = LogRecord {
        instance,
        status,
        category,
        format: format_text,
        message,
    };
    if let Ok(mut r) = sink.records.lock() {
        r.push(record);
    }
}

pub type RecordLogFn = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    Fmi2String,
);

fn test_logger() -> Fmi2CallbackLogger {
    // SAFETY: see the module documentation (pointer arguments, fixed "%s" format).
    Some(unsafe {
        std::mem::transmute::<
            RecordLogFn,
            unsafe extern "C" fn(
                Fmi2ComponentEnvironment,
                Fmi2String,
                Fmi2Status,
                Fmi2String,
                Fmi2String,
                ...
            ),
        >(record_log)
    })
}

pub type InstantiateFn = unsafe extern "C" fn(
    Fmi2String,
    Fmi2Type,
    Fmi2String,
    Fmi2String,
    *const Fmi2CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;
pub type ComponentFn = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
pub type FreeFn = unsafe extern "C" fn(Fmi2Component);
pub type SetupFn = unsafe extern "C" fn(
    Fmi2Component,
    Fmi2Boolean,
    Fmi2Real,
    Fmi2Real,
    Fmi2Boolean,
    Fmi2Real,
) -> Fmi2Status;
pub type GetRealFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut Fmi2Real,
) -> Fmi2Status;
pub type SetRealFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Real,
) -> Fmi2Status;
pub type GetIntegerFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut Fmi2Integer,
) -> Fmi2Status;
pub type SetIntegerFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Integer,
) -> Fmi2Status;
pub type GetBooleanFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *mut Fmi2Boolean,
) -> Fmi2Status;
pub type SetBooleanFn = unsafe extern "C" fn(
    Fmi2Component,
    *const Fmi2ValueReference,
    usize,
    *const Fmi2Boolean,
) -> Fmi2Status;
pub type DoStepFn =
    unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> Fmi2Status;
pub type DebugLoggingFn =
    unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status;
pub type GetStateFn = unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
pub type SetStateFn = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status;
pub type StateSizeFn = unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status;
pub type SerializeFn =
    unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status;
pub type DeserializeFn =
    unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Fmi2Status;
pub type VersionFn = unsafe extern "C" fn() -> *const c_char;

/// The FMI functions the checks call, resolved from a loaded library.
#[derive(Clone, Copy, Debug)]
pub struct Fmi2Api {
    /// fmi2GetVersion.
    pub get_version: VersionFn,
    /// fmi2GetTypesPlatform.
    pub get_types_platform: VersionFn,
    /// fmi2Instantiate.
    pub instantiate: InstantiateFn,
    /// fmi2FreeInstance.
    pub free_instance: FreeFn,
    /// fmi2SetupExperiment.
    pub setup_experiment: SetupFn,
    /// fmi2EnterInitializationMode.
    pub enter_initialization_mode: ComponentFn,
    /// fmi2ExitInitializationMode.
    pub exit_initialization_mode: ComponentFn,
    /// fmi2Terminate.
    pub terminate: ComponentFn,
    /// fmi2Reset.
    pub reset: ComponentFn,
    /// fmi2GetReal.
    pub get_real: GetRealFn,
    /// fmi2SetReal.
    pub set_real: SetRealFn,
    /// fmi2GetInteger.
    pub get_integer: GetIntegerFn,
    /// fmi2GetBoolean.
    pub get_boolean: GetBooleanFn,
    /// fmi2SetBoolean.
    pub set_boolean: SetBooleanFn,
    /// fmi2DoStep.
    pub do_step: DoStepFn,
    /// fmi2SetDebugLogging.
    pub set_debug_logging: DebugLoggingFn,
    /// fmi2GetFMUstate.
    pub get_fmu_state: GetStateFn,
    /// fmi2SetFMUstate.
    pub set_fmu_state: SetStateFn,
    /// fmi2FreeFMUstate.
    pub free_fmu_state: GetStateFn,
    /// fmi2SerializedFMUstateSize.
    pub serialized_fmu_state_size: StateSizeFn,
    /// fmi2SerializeFMUstate.
    pub serialize_fmu_state: SerializeFn,
    /// fmi2DeSerializeFMUstate.
    pub deserialize_fmu_state: DeserializeFn,
}

/// A loaded FMU binary.
#[derive(Debug)]
pub struct FmuLibrary {
    /// The resolved functions (valid while `_library` lives).
    pub api: Fmi2Api,
    _library: Library,
}

impl FmuLibrary {
    /// Loads the shared library at `path` and resolves the functions.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading an FMU runs no initialisers beyond Rust's (none with side effects).
        let library = unsafe { Library::new(path) }
            .map_err(|e| format!("loading {}: {e}", path.display()))?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the symbol has the FMI 2.0 signature of the type it is read as.
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("{}: {e}", $name))?
            };
        }
        let api = Fmi2Api {
            get_version: sym!("fmi2GetVersion"),
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            set_boolean: sym!("fmi2SetBoolean"),
            do_step: sym!("fmi2DoStep"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            deserialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
        };
        Ok(FmuLibrary {
            api,
            _library: library,
        })
    }
}

/// An instance with its own log sink; freed on drop. It borrows the library so that the
/// library cannot be unloaded while the instance lives.
#[derive(Debug)]
pub struct TestInstance<'lib> {
    /// The functions.
    pub api: Fmi2Api,
    /// The `fmi2Component`.
    pub component: Fmi2Component,
    /// Messages logged by this instance.
    pub sink: Box<LogSink>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    _library: std::marker::PhantomData<&'lib FmuLibrary>,
}

// SAFETY: an instance is used by one thread at a time (moved, never shared).
unsafe impl Send for TestInstance<'_> {}

/// A fresh log sink and callbacks pointing at it.
pub fn callbacks_with_sink() -> (Box<LogSink>, Box<Fmi2CallbackFunctions>) {
    let sink = Box::new(LogSink::default());
    let environment = (&*sink as *const LogSink).cast_mut().cast();
    let callbacks = Box::new(Fmi2CallbackFunctions {
        logger: test_logger(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: environment,
    });
    (sink, callbacks)
}

impl<'lib> TestInstance<'lib> {
    /// `fmi2Instantiate(name, CoSimulation, guid, NULL resources, logging off)`.
    pub fn new(library: &'lib FmuLibrary, name: &str, guid: &str) -> Result<Self, String> {
        let (sink, callbacks) = callbacks_with_sink();
        let c_name = CString::new(name).map_err(|e| e.to_string())?;
        let c_guid = CString::new(guid).map_err(|e| e.to_string())?;
        // SAFETY: valid strings and callbacks that outlive the instance.
        let component = unsafe {
            (library.api.instantiate)(
                c_name.as_ptr(),
                FMI2_CO_SIMULATION,
                c_guid.as_ptr(),
                c"file:///tmp/resources/".as_ptr(),
                &*callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        if component.is_null() {
            return Err(format!(
                "fmi2Instantiate returned NULL; log: {:?}",
                sink.records()
            ));
        }
        Ok(TestInstance {
            api: library.api,
            component,
            sink,
            _callbacks: callbacks,
            _library: std::marker::PhantomData,
        })
    }

    /// setupExperiment(0) + enter/exit initialization with the `parameters` set in between.
    pub fn initialize(&self, parameters: &[(u32, f64)]) -> Result<(), String> {
        expect_ok(
            "fmi2SetupExperiment",
            // SAFETY: live component (as for every call through `self.api` below).
            unsafe {
                (self.api.setup_experiment)(self.component, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0)
            },
            self,
        )?;
        expect_ok(
            "fmi2EnterInitializationMode",
            // SAFETY: live component.
            unsafe { (self.api.enter_initialization_mode)(self.component) },
            self,
        )?;
        for &(vr, value) in parameters {
            expect_ok("fmi2SetReal", self.set_real(&[vr], &[value]), self)?;
        }
        expect_ok(
            "fmi2ExitInitializationMode",
            // SAFETY: live component.
            unsafe { (self.api.exit_initialization_mode)(self.component) },
            self,
        )
    }

    /// fmi2SetReal.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        let n = vrs.len().min(values.len());
        // SAFETY: both arrays hold n elements.
        unsafe { (self.api.set_real)(self.component, vrs.as_ptr(), n, values.as_ptr()) }
    }

    /// fmi2GetReal into a new vector (status, values).
    pub fn get_real(&self, vrs: &[u32]) -> (Fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let status = unsafe {
            (self.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (status, out)
    }

    /// fmi2DoStep.
    pub fn do_step(&self, time: f64, step: f64) -> Fmi2Status {
        // SAFETY: live component.
        unsafe { (self.api.do_step)(self.component, time, step, FMI2_TRUE) }
    }

    /// Runs `steps` steps of `step` s from `t0`, setting `inputs` before each, returning the
    /// Reals `observed` after every step.
    pub fn run(
        &self,
        t0: f64,
        step: f64,
        steps: usize,
        inputs: &[(u32, f64)],
        observed: &[u32],
    ) -> Result<Vec<Vec<f64>>, String> {
        let (vrs, values): (Vec<u32>, Vec<f64>) = inputs.iter().copied().unzip();
        let mut trace = Vec::with_capacity(steps);
        for k in 0..steps {
            expect_ok("fmi2SetReal", self.set_real(&vrs, &values), self)?;
            expect_ok("fmi2DoStep", self.do_step(t0 + k as f64 * step, step), self)?;
            let (status, out) = self.get_real(observed);
            expect_ok("fmi2GetReal", status, self)?;
            trace.push(out);
        }
        Ok(trace)
    }
}

impl Drop for TestInstance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.component) }
    }
}

fn expect_ok(function: &str, status: Fmi2Status, instance: &TestInstance) -> Result<(), String> {
    if status == Fmi2Status::Ok {
        Ok(())
    } else {
        Err(format!(
            "{function} returned {status:?}; log: {:?}",
            instance.sink.records()
        ))
    }
}

fn ensure(condition: bool, message: impl FnOnce() -> String) -> Result<(), String> {
    if condition {
        Ok(())
    } else {
        Err(message())
    }
}

/// Value references of every variable with `causality` and type Real.
pub fn real_vrs(table: &VariableTable, causality: Causality) -> Vec<u32> {
    table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == causality && v.base_type() == BaseType::Real)
        .filter_map(|(i, _)| u32::try_from(i).ok())
        .collect()
}

/// `nm -D --defined-only` of `path` lists exactly the 34 FMI 2.0 CS functions.
pub fn check_exported_symbols(path: &Path) -> Result<(), String> {
    let output = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(path)
        .output()
        .map_err(|e| format!("running nm: {e}"))?;
    let text = String::from_utf8_lossy(&output.stdout);
    let mut exported: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    exported.sort_unstable();
    let mut expected: Vec<&str> = FMI2_CS_FUNCTIONS.to_vec();
    expected.sort_unstable();
    ensure(exported == expected, || {
        format!("exported symbols differ from the 34 FMI 2.0 CS functions: {exported:?}")
    })
}

/// Version "2.0", platform "default".
pub fn check_version_and_platform(library: &FmuLibrary) -> Result<(), String> {
    // SAFETY: both return static NUL-terminated strings.
    let (version, platform) = unsafe {
        (
            lossy((library.api.get_version)()),
            lossy((library.api.get_types_platform)()),
        )
    };
    ensure(version == "2.0" && platform == "default", || {
        format!("version {version:?}, platform {platform:?}")
    })
}

/// Wrong GUID, NULL GUID, Model Exchange, missing name, missing callbacks → NULL, logged.
pub fn check_instantiate_rejections(library: &FmuLibrary, guid: &str) -> Result<(), String> {
    let c_guid = CString::new(guid).map_err(|e| e.to_string())?;
    let cases: [(&str, *const c_char, Fmi2Type, *const c_char, &str); 4] = [
        (
            "wrong GUID",
            c"inst".as_ptr(),
            FMI2_CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            "GUID",
        ),
        (
            "NULL GUID",
            c"inst".as_ptr(),
            FMI2_CO_SIMULATION,
            null(),
            "GUID",
        ),
        (
            "Model Exchange",
            c"inst".as_ptr(),
            FMI2_MODEL_EXCHANGE,
            c_guid.as_ptr(),
            "fmuType",
        ),
        (
            "NULL instance name",
            null(),
            FMI2_CO_SIMULATION,
            c_guid.as_ptr(),
            "instance name",
        ),
    ];
    for (case, name, kind, g, keyword) in cases {
        let (sink, callbacks) = callbacks_with_sink();
        // SAFETY: valid (or deliberately NULL) strings and live callbacks.
        let c = unsafe {
            (library.api.instantiate)(name, kind, g, null(), &*callbacks, FMI2_FALSE, FMI2_FALSE)
        };
        ensure(c.is_null(), || {
            format!("{case}: fmi2Instantiate did not return NULL")
        })?;
        let records = sink.records();
        ensure(
            records
                .iter()
                .any(|r| r.status == Fmi2Status::Error && r.message.contains(keyword)),
            || format!("{case}: no error mentioning {keyword:?} logged: {records:?}"),
        )?;
    }
    // SAFETY: NULL callbacks must be rejected without being dereferenced.
    let c = unsafe {
        (library.api.instantiate)(
            c"inst".as_ptr(),
            FMI2_CO_SIMULATION,
            c_guid.as_ptr(),
            null(),
            null(),
            FMI2_FALSE,
            FMI2_FALSE,
        )
    };
    ensure(c.is_null(), || {
        "NULL callbacks: fmi2Instantiate did not return NULL".to_owned()
    })
}

/// Calls out of order return fmi2Error with a log line and leave the instance in the
/// Error state (further steps fail) until fmi2Reset, after which a normal run works.
pub fn check_call_sequence(library: &FmuLibrary, guid: &str) -> Result<(), String> {
    let inst = TestInstance::new(library, "sequence", guid)?;
    let api = inst.api;
    let c = inst.component;
    // SAFETY: live component throughout.
    unsafe {
        ensure(
            (api.do_step)(c, 0.0, 0.001, FMI2_TRUE) == Fmi2Status::Error,
            || "fmi2DoStep before initialization was accepted".to_owned(),
        )?;
        ensure(
            inst.sink
                .records()
                .iter()
                .any(|r| r.status == Fmi2Status::Error && r.message.contains("fmi2DoStep")),
            || {
                format!(
                    "no log line for the illegal fmi2DoStep: {:?}",
                    inst.sink.records()
                )
            },
        )?;
        ensure(
            (api.exit_initialization_mode)(c) == Fmi2Status::Error,
            || "fmi2ExitInitializationMode in the Error state was accepted".to_owned(),
        )?;
        ensure((api.reset)(c) == Fmi2Status::Ok, || {
            "fmi2Reset failed".to_owned()
        })?;
        ensure(
            (api.exit_initialization_mode)(c) == Fmi2Status::Error,
            || "fmi2ExitInitializationMode before Enter was accepted".to_owned(),
        )?;
        ensure((api.reset)(c) == Fmi2Status::Ok, || {
            "fmi2Reset failed".to_owned()
        })?;
        inst.initialize(&[])?;
        ensure(
            (api.enter_initialization_mode)(c) == Fmi2Status::Error,
            || "second fmi2EnterInitializationMode was accepted".to_owned(),
        )?;
        ensure(
            (api.do_step)(c, 0.0, 0.001, FMI2_TRUE) == Fmi2Status::Error,
            || "fmi2DoStep in the Error state was accepted".to_owned(),
        )?;
        ensure((api.reset)(c) == Fmi2Status::Ok, || {
            "fmi2Reset failed".to_owned()
        })?;
        inst.initialize(&[])?;
        ensure(
            (api.do_step)(c, 0.5, 0.001, FMI2_TRUE) == Fmi2Status::Error,
            || "fmi2DoStep at the wrong communication point was accepted".to_owned(),
        )?;
        ensure((api.reset)(c) == Fmi2Status::Ok, || {
            "fmi2Reset failed".to_owned()
        })?;
        inst.initialize(&[])?;
        ensure(
            (api.do_step)(c, 0.0, -0.001, FMI2_TRUE) == Fmi2Status::Error,
            || "negative step accepted".to_owned(),
        )?;
        ensure((api.reset)(c) == Fmi2Status::Ok, || {
            "fmi2Reset failed".to_owned()
        })?;
        inst.initialize(&[])?;
        expect_ok("fmi2DoStep", (api.do_step)(c, 0.0, 0.001, FMI2_TRUE), &inst)?;
        expect_ok("fmi2Terminate", (api.terminate)(c), &inst)?;
        ensure(
            (api.do_step)(c, 0.001, 0.001, FMI2_TRUE) == Fmi2Status::Error,
            || "fmi2DoStep after fmi2Terminate accepted".to_owned(),
        )?;
    }
    Ok(())
}

/// NaN and ±Inf inputs are rejected with fmi2Error and a log line; outputs stay finite.
pub fn check_non_finite_inputs(
    library: &FmuLibrary,
    guid: &str,
    table: &VariableTable,
) -> Result<(), String> {
    let inputs = real_vrs(table, Causality::Input);
    let outputs = real_vrs(table, Causality::Output);
    let Some(&input) = inputs.first() else {
        return Ok(());
    };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let inst = TestInstance::new(library, "nan", guid)?;
        inst.initialize(&[])?;
        inst.sink.clear();
        ensure(inst.set_real(&[input], &[bad]) == Fmi2Status::Error, || {
            format!("input {bad} accepted")
        })?;
        ensure(
            inst.sink
                .records()
                .iter()
                .any(|r| r.status == Fmi2Status::Error && r.message.contains("not finite")),
            || format!("no log line for input {bad}: {:?}", inst.sink.records()),
        )?;
        let (_, values) = inst.get_real(&outputs);
        ensure(values.iter().all(|x| x.is_finite()), || {
            format!("non-finite outputs after input {bad}: {values:?}")
        })?;
        ensure(inst.do_step(0.0, 0.001) == Fmi2Status::Error, || {
            "fmi2DoStep after a rejected input was accepted".to_owned()
        })?;
    }
    Ok(())
}

/// Unknown value references, wrong types and NULL arrays are errors; nvr = 0 is a no-op.
pub fn check_value_reference_checks(
    library: &FmuLibrary,
    guid: &str,
    table: &VariableTable,
) -> Result<(), String> {
    let unknown = u32::try_from(table.variables().len()).map_err(|e| e.to_string())?;
    let fresh = || -> Result<TestInstance, String> {
        let inst = TestInstance::new(library, "vr", guid)?;
        inst.initialize(&[])?;
        Ok(inst)
    };
    let inst = fresh()?;
    ensure(inst.get_real(&[unknown]).0 == Fmi2Status::Error, || {
        "fmi2GetReal of an unknown vr accepted".to_owned()
    })?;
    ensure(
        inst.sink
            .records()
            .iter()
            .any(|r| r.message.contains("unknown value reference")),
        || "no log line for the unknown vr".to_owned(),
    )?;
    let inst = fresh()?;
    ensure(
        inst.set_real(&[u32::MAX], &[1.0]) == Fmi2Status::Error,
        || "fmi2SetReal of vr u32::MAX accepted".to_owned(),
    )?;
    let inst = fresh()?;
    let real_output = real_vrs(table, Causality::Output);
    if let Some(&vr) = real_output.first() {
        let mut value = 0;
        // SAFETY: one-element arrays.
        let status = unsafe { (inst.api.get_integer)(inst.component, &vr, 1, &mut value) };
        ensure(status == Fmi2Status::Error, || {
            "fmi2GetInteger of a Real accepted".to_owned()
        })?;
        let inst = fresh()?;
        ensure(inst.set_real(&[vr], &[0.0]) == Fmi2Status::Error, || {
            "fmi2SetReal of an output accepted".to_owned()
        })?;
    }
    let inst = fresh()?;
    // SAFETY: nvr = 0 with NULL arrays is legal; nvr = 1 with NULL must be rejected, not read.
    unsafe {
        ensure(
            (inst.api.get_real)(inst.component, null(), 0, null_mut()) == Fmi2Status::Ok,
            || "nvr = 0 with NULL arrays failed".to_owned(),
        )?;
        ensure(
            (inst.api.get_real)(inst.component, null(), 1, null_mut()) == Fmi2Status::Error,
            || "NULL arrays with nvr = 1 accepted".to_owned(),
        )?;
        ensure(
            (inst.api.get_real)(null_mut(), null(), 0, null_mut()) == Fmi2Status::Error,
            || "NULL component accepted".to_owned(),
        )?;
    }
    Ok(())
}

/// A `%` in a logged string reaches the importer verbatim through the `"%s"` format.
pub fn check_percent_in_log(library: &FmuLibrary, guid: &str) -> Result<(), String> {
    let inst = TestInstance::new(library, "percent%s%n%d", guid)?;
    let category = c"log%s%n%d%%";
    let categories = [category.as_ptr()];
    // SAFETY: one valid category string.
    let status =
        unsafe { (inst.api.set_debug_logging)(inst.component, FMI2_TRUE, 1, categories.as_ptr()) };
    ensure(status == Fmi2Status::Error, || {
        "unknown log category accepted".to_owned()
    })?;
    let records = inst.sink.records();
    ensure(
        !records.is_empty() && records.iter().all(|r| r.format == "%s"),
        || format!("log calls not through \"%s\": {records:?}"),
    )?;
    ensure(
        records
            .iter()
            .any(|r| r.message.contains("log%s%n%d%%") && r.instance == "percent%s%n%d"),
        || format!("message with % not passed verbatim: {records:?}"),
    )
}

/// fmi2SetDebugLogging honours categories: only enabled ones reach the logger.
pub fn check_log_categories(library: &FmuLibrary, guid: &str) -> Result<(), String> {
    let inst = TestInstance::new(library, "categories", guid)?;
    let calls = [c"logFmiCalls".as_ptr()];
    // SAFETY: valid category arrays.
    unsafe {
        expect_ok(
            "fmi2SetDebugLogging",
            (inst.api.set_debug_logging)(inst.component, FMI2_TRUE, 1, calls.as_ptr()),
            &inst,
        )?;
        inst.initialize(&[])?;
        let records = inst.sink.records();
        ensure(
            records.iter().any(|r| {
                r.category == "logFmiCalls" && r.message.contains("fmi2ExitInitializationMode")
            }),
            || format!("logFmiCalls enabled but no call logged: {records:?}"),
        )?;
        ensure(records.iter().all(|r| r.category == "logFmiCalls"), || {
            format!("a disabled category was logged: {records:?}")
        })?;
        expect_ok(
            "fmi2SetDebugLogging",
            (inst.api.set_debug_logging)(inst.component, FMI2_FALSE, 1, calls.as_ptr()),
            &inst,
        )?;
        inst.sink.clear();
        expect_ok("fmi2DoStep", inst.do_step(0.0, 0.001), &inst)?;
        ensure(inst.sink.records().is_empty(), || {
            format!("logged after disabling: {:?}", inst.sink.records())
        })?;
    }
    Ok(())
}

/// Two instances in one process, interleaved and on two threads, give the results each gives alone.
pub fn check_independent_instances(
    library: &FmuLibrary,
    guid: &str,
    inputs_a: &[(u32, f64)],
    inputs_b: &[(u32, f64)],
    observed: &[u32],
) -> Result<(), String> {
    let steps = 100;
    let alone = |inputs: &[(u32, f64)]| -> Result<Vec<Vec<f64>>, String> {
        let inst = TestInstance::new(library, "alone", guid)?;
        inst.initialize(&[])?;
        inst.run(0.0, 0.001, steps, inputs, observed)
    };
    let reference_a = alone(inputs_a)?;
    let reference_b = alone(inputs_b)?;
    ensure(reference_a != reference_b, || {
        "the two stimuli give identical outputs: choose distinguishing inputs".to_owned()
    })?;
    let a = TestInstance::new(library, "a", guid)?;
    let b = TestInstance::new(library, "b", guid)?;
    a.initialize(&[])?;
    b.initialize(&[])?;
    let (mut trace_a, mut trace_b) = (Vec::new(), Vec::new());
    for k in 0..steps {
        let t = k as f64 * 0.001;
        trace_a.extend(a.run(t, 0.001, 1, inputs_a, observed)?);
        trace_b.extend(b.run(t, 0.001, 1, inputs_b, observed)?);
    }
    ensure(trace_a == reference_a && trace_b == reference_b, || {
        "interleaved instances influence each other".to_owned()
    })?;
    let results: Vec<Vec<Vec<f64>>> = std::thread::scope(|scope| {
        let threads: Vec<_> = [inputs_a, inputs_b]
            .into_iter()
            .map(|inputs| {
                scope.spawn(move || -> Result<Vec<Vec<f64>>, String> {
                    let inst = TestInstance::new(library, "thread", guid)?;
                    inst.initialize(&[])?;
                    inst.run(0.0, 0.001, steps, inputs, observed)
                })
            })
            .collect();
        threads
            .into_iter()
            .map(|t| {
                t.join()
                    .map_err(|_| "thread panicked".to_owned())
                    .and_then(|r| r)
            })
            .collect::<Result<_, _>>()
    })?;
    ensure(
        results[0] == reference_a && results[1] == reference_b,
        || "instances on two threads influence each other".to_owned(),
    )
}

/// fmi2Reset then the same run reproduces the first run bit for bit.
pub fn check_reset_rerun(
    library: &FmuLibrary,
    guid: &str,
    parameters: &[(u32, f64)],
    inputs: &[(u32, f64)],
    observed: &[u32],
) -> Result<(), String> {
    let inst = TestInstance::new(library, "reset", guid)?;
    inst.initialize(parameters)?;
    let first = inst.run(0.0, 0.001, 100, inputs, observed)?;
    expect_ok(
        "fmi2Reset",
        // SAFETY: live component.
        unsafe { (inst.api.reset)(inst.component) },
        &inst,
    )?;
    inst.initialize(parameters)?;
    let second = inst.run(0.0, 0.001, 100, inputs, observed)?;
    ensure(first == second, || {
        "the run after fmi2Reset differs from the first".to_owned()
    })?;
    // Reset must restore start values: a run without the parameters equals a fresh instance's.
    // SAFETY: live component.
    unsafe { (inst.api.reset)(inst.component) };
    inst.initialize(&[])?;
    let after_reset = inst.run(0.0, 0.001, 20, inputs, observed)?;
    let fresh = TestInstance::new(library, "fresh", guid)?;
    fresh.initialize(&[])?;
    ensure(
        after_reset == fresh.run(0.0, 0.001, 20, inputs, observed)?,
        || "fmi2Reset did not restore the start values".to_owned(),
    )
}

/// An initialized instance after 30 steps of 1 ms with `inputs`, and its FMU state then
/// (fmi2GetFMUstate): where the state checks start.
fn stepped_with_state<'lib>(
    library: &'lib FmuLibrary,
    name: &str,
    guid: &str,
    inputs: &[(u32, f64)],
    observed: &[u32],
) -> Result<(TestInstance<'lib>, Fmi2FmuState), String> {
    let instance = TestInstance::new(library, name, guid)?;
    instance.initialize(&[])?;
    instance.run(0.0, 0.001, 30, inputs, observed)?;
    let mut state: Fmi2FmuState = null_mut();
    // SAFETY: a live, initialized component and a valid slot for the state.
    unsafe {
        expect_ok(
            "fmi2GetFMUstate",
            (instance.api.get_fmu_state)(instance.component, &mut state),
            &instance,
        )?;
    }
    Ok((instance, state))
}

/// The bytes of `state` (fmi2SerializedFMUstateSize, fmi2SerializeFMUstate), which is then
/// freed (fmi2FreeFMUstate) and must come back NULL.
///
/// # Safety
/// `state` must be a live FMU state of `instance`'s live component.
unsafe fn serialize_and_free(
    instance: &TestInstance,
    state: &mut Fmi2FmuState,
) -> Result<Vec<Fmi2Byte>, String> {
    let api = instance.api;
    let mut size = 0usize;
    // SAFETY: the caller's live component and state; `size` and the buffer of `size` bytes
    // are valid for writes for the duration of the calls.
    unsafe {
        expect_ok(
            "fmi2SerializedFMUstateSize",
            (api.serialized_fmu_state_size)(instance.component, *state, &mut size),
            instance,
        )?;
        let mut bytes = vec![0 as Fmi2Byte; size];
        expect_ok(
            "fmi2SerializeFMUstate",
            (api.serialize_fmu_state)(instance.component, *state, bytes.as_mut_ptr(), size),
            instance,
        )?;
        expect_ok(
            "fmi2FreeFMUstate",
            (api.free_fmu_state)(instance.component, state),
            instance,
        )?;
        ensure(state.is_null(), || {
            "fmi2FreeFMUstate did not set the state to NULL".to_owned()
        })?;
        Ok(bytes)
    }
}

/// get/set FMU state and serialize/deserialize (also into another instance) continue identically.
pub fn check_fmu_state_rollback(
    library: &FmuLibrary,
    guid: &str,
    inputs: &[(u32, f64)],
    observed: &[u32],
) -> Result<(), String> {
    let (inst, mut state) = stepped_with_state(library, "state", guid, inputs, observed)?;
    let api = inst.api;
    // SAFETY: live component, valid state pointers throughout.
    unsafe {
        let continuation = inst.run(0.030, 0.001, 50, inputs, observed)?;
        expect_ok(
            "fmi2SetFMUstate",
            (api.set_fmu_state)(inst.component, state),
            &inst,
        )?;
        ensure(
            inst.run(0.030, 0.001, 50, inputs, observed)? == continuation,
            || "continuation after fmi2SetFMUstate differs".to_owned(),
        )?;
        let bytes = serialize_and_free(&inst, &mut state)?;
        let size = bytes.len();
        let other = TestInstance::new(library, "other", guid)?;
        let mut restored: Fmi2FmuState = null_mut();
        expect_ok(
            "fmi2DeSerializeFMUstate",
            (api.deserialize_fmu_state)(other.component, bytes.as_ptr(), size, &mut restored),
            &other,
        )?;
        expect_ok(
            "fmi2SetFMUstate",
            (api.set_fmu_state)(other.component, restored),
            &other,
        )?;
        ensure(
            other.run(0.030, 0.001, 50, inputs, observed)? == continuation,
            || "continuation after deserialization in another instance differs".to_owned(),
        )?;
        expect_ok(
            "fmi2FreeFMUstate",
            (api.free_fmu_state)(other.component, &mut restored),
            &other,
        )?;
        let mut corrupt = bytes.clone();
        corrupt[0] ^= 0x55;
        let mut rejected: Fmi2FmuState = null_mut();
        ensure(
            (api.deserialize_fmu_state)(other.component, corrupt.as_ptr(), size, &mut rejected)
                == Fmi2Status::Error
                && rejected.is_null(),
            || "a corrupt serialized state was accepted".to_owned(),
        )?;
    }
    Ok(())
}

/// The entries of a CBOR map.
type CborMap = Vec<(ciborium::Value, ciborium::Value)>;

/// The CBOR content of a serialized FMU state (without its CRC-32), changed by `edit`
/// (which says whether it applied) and re-encoded with a valid CRC-32: a state that is
/// intact as bytes but wrong in one field.
fn tampered(
    bytes: &[u8],
    edit: impl FnOnce(&mut CborMap) -> bool,
) -> Result<Option<Vec<u8>>, String> {
    let content = &bytes[..bytes.len().saturating_sub(4)];
    let mut value: ciborium::Value =
        ciborium::from_reader(content).map_err(|e| format!("the state is not CBOR: {e}"))?;
    let map = value
        .as_map_mut()
        .ok_or("the serialized state is not a CBOR map")?;
    if !edit(map) {
        return Ok(None);
    }
    let mut out = Vec::new();
    ciborium::into_writer(&value, &mut out).map_err(|e| e.to_string())?;
    let checksum = crc32fast::hash(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    Ok(Some(out))
}

/// The value of field `name` of a CBOR map.
fn field<'a>(
    map: &'a mut [(ciborium::Value, ciborium::Value)],
    name: &str,
) -> Option<&'a mut ciborium::Value> {
    map.iter_mut()
        .find(|(key, _)| key.as_text() == Some(name))
        .map(|(_, value)| value)
}

/// The first array of floats in `value`, depth first.
fn first_float_array(value: &mut ciborium::Value) -> Option<&mut Vec<ciborium::Value>> {
    use ciborium::Value;
    let is_float_array = matches!(value, Value::Array(items)
        if !items.is_empty() && items.iter().all(|i| matches!(i, Value::Float(_))));
    match value {
        Value::Array(items) => {
            if is_float_array {
                Some(items)
            } else {
                items.iter_mut().find_map(first_float_array)
            }
        }
        Value::Map(entries) => entries.iter_mut().find_map(|(_, v)| first_float_array(v)),
        _ => None,
    }
}

/// The first float in `value`, depth first.
fn first_float(value: &mut ciborium::Value) -> Option<&mut ciborium::Value> {
    use ciborium::Value;
    match value {
        Value::Float(_) => Some(value),
        Value::Array(items) => items.iter_mut().find_map(first_float),
        Value::Map(entries) => entries.iter_mut().find_map(|(_, v)| first_float(v)),
        _ => None,
    }
}

/// A trace as bit patterns (bit-for-bit comparison, also of −0.0 and NaN).
fn bits(trace: &[Vec<f64>]) -> Vec<Vec<u64>> {
    trace
        .iter()
        .map(|row| row.iter().map(|v| v.to_bits()).collect())
        .collect()
}

/// Serialized FMU states corrupted in every way the format detects — truncated, a flipped
/// byte in the content and in the checksum, an appended byte, another format version,
/// another GUID, an unknown machine state, a wrong number of Reals, a non-finite Real,
/// a model-state array of the wrong length, a non-finite model value, a missing model
/// field, the version-1 layout — each give `fmi2Error` from `fmi2DeSerializeFMUstate` with
/// a log message naming the problem, never a crash; the `fmi2FMUstate` slot keeps the
/// live state it held (or NULL), which still continues bit for bit, and the intact bytes
/// then still deserialize and continue bit for bit. Returns the names of the cases run
/// (a model state without arrays has no array-length case).
pub fn check_corrupted_serialized_states(
    library: &FmuLibrary,
    guid: &str,
    inputs: &[(u32, f64)],
    observed: &[u32],
) -> Result<Vec<&'static str>, String> {
    let (source, mut state) = stepped_with_state(library, "source", guid, inputs, observed)?;
    let api = source.api;
    // SAFETY: live components, valid state pointers and buffers throughout.
    unsafe {
        let buffer = serialize_and_free(&source, &mut state)?;
        let good: Vec<u8> = buffer.iter().map(|&b| b as u8).collect();
        println!("serialized FMU state of {guid}: {} bytes", good.len());
        let continuation = bits(&source.run(0.030, 0.001, 20, inputs, observed)?);

        let target = TestInstance::new(library, "target", guid)?;
        target.initialize(&[])?;
        target.run(0.0, 0.001, 10, inputs, observed)?;
        let mut kept: Fmi2FmuState = null_mut();
        expect_ok(
            "fmi2GetFMUstate",
            (api.get_fmu_state)(target.component, &mut kept),
            &target,
        )?;
        let kept_continuation = bits(&target.run(0.010, 0.001, 20, inputs, observed)?);

        let mut cases: Vec<(&'static str, Vec<u8>, &'static str)> = vec![
            (
                "truncated to half",
                good[..good.len() / 2].to_vec(),
                "truncated",
            ),
            (
                "truncated by one byte",
                good[..good.len() - 1].to_vec(),
                "truncated",
            ),
            (
                "a flipped content byte",
                flip(&good, good.len() / 3),
                "corrupted",
            ),
            (
                "a flipped checksum byte",
                flip(&good, good.len() - 1),
                "corrupted",
            ),
            (
                "an appended byte",
                [&good[..], &[0u8]].concat(),
                "corrupted",
            ),
            (
                "the version-1 layout",
                [&b"RTSCFMU\0"[..], &[1, 0, 0, 0], &good[..]].concat(),
                "format version 1",
            ),
        ];
        let mut edit = |name: &'static str,
                        message: &'static str,
                        edit: &dyn Fn(&mut CborMap) -> bool|
         -> Result<(), String> {
            if let Some(bytes) = tampered(&good, edit)? {
                cases.push((name, bytes, message));
            }
            Ok(())
        };
        edit("another format version", "format version 99", &|m| {
            field(m, "version").map(|v| *v = 99.into()).is_some()
        })?;
        edit("another GUID", "belongs to GUID", &|m| {
            field(m, "guid")
                .map(|v| *v = "{not-this-fmu}".into())
                .is_some()
        })?;
        edit("an unknown machine state", "unknown machine state", &|m| {
            field(m, "machine_state")
                .map(|v| *v = "Stepping".into())
                .is_some()
        })?;
        edit("one Real too few", "Real values, this FMU has", &|m| {
            field(m, "values")
                .and_then(|v| v.as_map_mut())
                .and_then(|v| field(v, "real"))
                .and_then(|v| v.as_array_mut())
                .and_then(|reals| reals.pop())
                .is_some()
        })?;
        edit("a NaN Real", "is not finite", &|m| {
            field(m, "values")
                .and_then(|v| v.as_map_mut())
                .and_then(|v| field(v, "real"))
                .and_then(|v| v.as_array_mut())
                .and_then(|reals| reals.first_mut())
                .map(|v| *v = f64::NAN.into())
                .is_some()
        })?;
        edit("a model array one short", "values, expected", &|m| {
            field(m, "model")
                .and_then(first_float_array)
                .and_then(|array| array.pop())
                .is_some()
        })?;
        edit("an infinite model value", "not finite", &|m| {
            field(m, "model")
                .and_then(first_float)
                .map(|v| *v = f64::INFINITY.into())
                .is_some()
        })?;
        edit("a missing model field", "missing field", &|m| {
            field(m, "model")
                .and_then(|v| v.as_map_mut())
                .filter(|fields| !fields.is_empty())
                .map(|fields| fields.remove(0))
                .is_some()
        })?;

        let mut run = Vec::new();
        for (name, bytes, message) in &cases {
            for null_slot in [false, true] {
                target.sink.clear();
                let mut slot = if null_slot { null_mut() } else { kept };
                let status = (api.deserialize_fmu_state)(
                    target.component,
                    bytes.as_ptr().cast(),
                    bytes.len(),
                    &mut slot,
                );
                ensure(status == Fmi2Status::Error, || {
                    format!("{name}: fmi2DeSerializeFMUstate returned {status:?}")
                })?;
                ensure(slot == if null_slot { null_mut() } else { kept }, || {
                    format!("{name}: the FMUstate slot was overwritten")
                })?;
                let records = target.sink.records();
                ensure(
                    records.iter().any(|r| {
                        r.status == Fmi2Status::Error
                            && r.message.contains("fmi2DeSerializeFMUstate")
                            && r.message.contains(message)
                    }),
                    || format!("{name}: no error message with {message:?}; log: {records:?}"),
                )?;
            }
            run.push(*name);
        }
        // The kept state is intact and the instance continues from it exactly.
        expect_ok(
            "fmi2SetFMUstate",
            (api.set_fmu_state)(target.component, kept),
            &target,
        )?;
        ensure(
            bits(&target.run(0.010, 0.001, 20, inputs, observed)?) == kept_continuation,
            || "the kept FMU state no longer continues bit for bit".to_owned(),
        )?;
        // The intact bytes still deserialize (into the kept state, reused) and continue.
        expect_ok(
            "fmi2DeSerializeFMUstate",
            (api.deserialize_fmu_state)(target.component, buffer.as_ptr(), buffer.len(), &mut kept),
            &target,
        )?;
        expect_ok(
            "fmi2SetFMUstate",
            (api.set_fmu_state)(target.component, kept),
            &target,
        )?;
        ensure(
            bits(&target.run(0.030, 0.001, 20, inputs, observed)?) == continuation,
            || "the deserialized state does not continue bit for bit".to_owned(),
        )?;
        expect_ok(
            "fmi2FreeFMUstate",
            (api.free_fmu_state)(target.component, &mut kept),
            &target,
        )?;
        Ok(run)
    }
}

/// `bytes` with the byte at `index` flipped in its lowest bit.
fn flip(bytes: &[u8], index: usize) -> Vec<u8> {
    let mut out = bytes.to_vec();
    out[index] ^= 0x01;
    out
}

/// `cycles` instantiate/initialize/free cycles succeed.
pub fn check_instantiate_free_cycles(
    library: &FmuLibrary,
    guid: &str,
    cycles: usize,
) -> Result<(), String> {
    for k in 0..cycles {
        let inst =
            TestInstance::new(library, "cycle", guid).map_err(|e| format!("cycle {k}: {e}"))?;
        inst.initialize(&[])
            .map_err(|e| format!("cycle {k}: {e}"))?;
    }
    Ok(())
}

/// The library can be loaded, used and unloaded `times` times.
pub fn check_repeated_load_unload(path: &Path, guid: &str, times: usize) -> Result<(), String> {
    for k in 0..times {
        let library = FmuLibrary::load(path)?;
        let inst =
            TestInstance::new(&library, "load", guid).map_err(|e| format!("load {k}: {e}"))?;
        inst.initialize(&[])?;
        ensure(inst.do_step(0.0, 0.001) == Fmi2Status::Ok, || {
            format!("load {k}: step failed")
        })?;
        drop(inst);
        drop(library);
    }
    Ok(())
}

/// What the checks need from a modelDescription.xml.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DescribedVariable {
    /// Value reference.
    pub value_reference: u32,
    /// Name.
    pub name: String,
    /// Causality attribute.
    pub causality: String,
    /// Type element: Real, Integer, Boolean, String or Enumeration.
    pub type_name: String,
    /// The `start` attribute text, if any.
    pub start: Option<String>,
}

/// The GUID and the variables of a modelDescription.xml (read with quick-xml).
pub fn parse_model_description(xml: &str) -> Result<(String, Vec<DescribedVariable>), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = String::new();
    let mut variables = Vec::new();
    let mut current: Option<DescribedVariable> = None;
    loop {
        match reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml: {e}"))?
        {
            Event::Start(e) | Event::Empty(e) => {
                let attribute = |name: &[u8]| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == name)
                        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
                };
                match e.name().as_ref() {
                    b"fmiModelDescription" => guid = attribute(b"guid").unwrap_or_default(),
                    b"ScalarVariable" => {
                        let value_reference = attribute(b"valueReference")
                            .and_then(|v| v.parse().ok())
                            .ok_or("ScalarVariable without valueReference")?;
                        current = Some(DescribedVariable {
                            value_reference,
                            name: attribute(b"name").unwrap_or_default(),
                            causality: attribute(b"causality")
                                .unwrap_or_else(|| "local".to_owned()),
                            ..DescribedVariable::default()
                        });
                    }
                    kind @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration") => {
                        if let Some(mut v) = current.take() {
                            v.type_name = String::from_utf8_lossy(kind).into_owned();
                            v.start = attribute(b"start");
                            variables.push(v);
                        }
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((guid, variables))
}

/// Every start value in modelDescription.xml equals the binary's value right after
/// fmi2EnterInitializationMode (Real bit for bit), and the GUIDs agree.
pub fn check_start_values_match_model_description(
    library: &FmuLibrary,
    xml: &str,
) -> Result<(), String> {
    let (guid, variables) = parse_model_description(xml)?;
    let inst = TestInstance::new(library, "starts", &guid)?;
    // SAFETY: live component; one-element arrays.
    unsafe {
        expect_ok(
            "fmi2SetupExperiment",
            (inst.api.setup_experiment)(inst.component, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            &inst,
        )?;
        expect_ok(
            "fmi2EnterInitializationMode",
            (inst.api.enter_initialization_mode)(inst.component),
            &inst,
        )?;
        for v in &variables {
            let Some(start) = &v.start else { continue };
            let vr = v.value_reference;
            let matches = match v.type_name.as_str() {
                "Real" => {
                    let (status, got) = inst.get_real(&[vr]);
                    let expected: f64 = start
                        .parse()
                        .map_err(|e| format!("{}: start {start:?}: {e}", v.name))?;
                    status == Fmi2Status::Ok && got[0].to_bits() == expected.to_bits()
                }
                "Integer" => {
                    let mut got = 0;
                    let status = (inst.api.get_integer)(inst.component, &vr, 1, &mut got);
                    status == Fmi2Status::Ok && start.parse::<i32>().is_ok_and(|e| e == got)
                }
                "Boolean" => {
                    let mut got = 0;
                    let status = (inst.api.get_boolean)(inst.component, &vr, 1, &mut got);
                    status == Fmi2Status::Ok
                        && (start == "true" || start == "1") == (got != FMI2_FALSE)
                }
                _ => true,
            };
            ensure(matches, || {
                format!(
                    "{} (vr {vr}): binary start differs from XML start {start:?}",
                    v.name
                )
            })?;
        }
    }
    Ok(())
}
