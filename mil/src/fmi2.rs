//! A minimal FMI 2.0 Co-Simulation importer: loads an FMU's shared library once, then
//! instantiates it as often as needed and calls it by value reference.
//!
//! The logger callback is a non-variadic function called through the variadic
//! `fmi2CallbackLogger` type: this is ABI-compatible for pointer arguments on the x86-64
//! and AArch64 System V ABIs (Linux). FMUs that pass a format other than `"%s"` have the
//! format string itself recorded (the arguments are not interpreted).

use libloading::Library;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::Path;
use std::ptr::null_mut;
use std::sync::{Arc, Mutex};

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
const CO_SIMULATION: c_int = 1;

type Logger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

extern "C" {
    fn calloc(count: usize, size: usize) -> *mut c_void;
    fn free(pointer: *mut c_void);
}

type InstantiateFn = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const CallbackFunctions,
    c_int,
    c_int,
) -> Component;
type ComponentFn = unsafe extern "C" fn(Component) -> Status;
type FreeFn = unsafe extern "C" fn(Component);
type SetupFn = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status;
type GetRealFn = unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status;
type SetRealFn = unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status;
type GetIntFn = unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status;
type SetIntFn = unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> Status;
type DoStepFn = unsafe extern "C" fn(Component, f64, f64, c_int) -> Status;

/// Errors of loading or calling an FMU.
#[derive(Debug, thiserror::Error)]
pub enum FmiError {
    #[error("cannot load {path}: {source}")]
    Load {
        path: String,
        source: libloading::Error,
    },
    #[error("{path} does not export {symbol}: {source}")]
    Symbol {
        path: String,
        symbol: &'static str,
        source: libloading::Error,
    },
    #[error("{0} contains a NUL byte")]
    Nul(&'static str),
    #[error("{instance}: fmi2Instantiate returned NULL{log}")]
    Instantiate { instance: String, log: String },
    #[error("{instance}: {call} returned status {status}{log}")]
    Call {
        instance: String,
        call: &'static str,
        status: Status,
        log: String,
    },
}

/// The FMI 2.0 functions the coupled loop calls, resolved once per library.
#[derive(Clone, Copy)]
struct Api {
    instantiate: InstantiateFn,
    free_instance: FreeFn,
    setup_experiment: SetupFn,
    enter_initialization_mode: ComponentFn,
    exit_initialization_mode: ComponentFn,
    terminate: ComponentFn,
    get_real: GetRealFn,
    set_real: SetRealFn,
    get_integer: GetIntFn,
    set_integer: SetIntFn,
    get_boolean: GetIntFn,
    set_boolean: SetIntFn,
    do_step: DoStepFn,
}

/// A loaded FMU binary: the shared library plus what fmi2Instantiate needs.
pub struct FmuLibrary {
    api: Api,
    guid: CString,
    resource_uri: CString,
    path: String,
    // Keeps the functions in `api` valid; dropped last.
    _library: Arc<Library>,
}

fn symbol<T: Copy>(library: &Library, path: &str, name: &'static str) -> Result<T, FmiError> {
    let bytes = format!("{name}\0");
    // SAFETY: T is the fn-pointer type of `name` in the FMI 2.0 standard (fmi2Functions.h);
    // the pointer stays valid while the Library is alive, and FmuLibrary keeps it alive.
    unsafe { library.get::<T>(bytes.as_bytes()) }
        .map(|s| *s)
        .map_err(|source| FmiError::Symbol {
            path: path.to_owned(),
            symbol: name,
            source,
        })
}

impl FmuLibrary {
    /// Loads the FMU's `binaries/<platform>/<id>.so` (from an extracted FMU).
    pub fn load(path: &Path, guid: &str, resource_uri: &str) -> Result<Self, FmiError> {
        let shown = path.display().to_string();
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is code the
        // user chose to run, exactly as with any other FMI importer.
        let library = unsafe { Library::new(path) }.map_err(|source| FmiError::Load {
            path: shown.clone(),
            source,
        })?;
        let api = Api {
            instantiate: symbol(&library, &shown, "fmi2Instantiate")?,
            free_instance: symbol(&library, &shown, "fmi2FreeInstance")?,
            setup_experiment: symbol(&library, &shown, "fmi2SetupExperiment")?,
            enter_initialization_mode: symbol(&library, &shown, "fmi2EnterInitializationMode")?,
            exit_initialization_mode: symbol(&library, &shown, "fmi2ExitInitializationMode")?,
            terminate: symbol(&library, &shown, "fmi2Terminate")?,
            get_real: symbol(&library, &shown, "fmi2GetReal")?,
            set_real: symbol(&library, &shown, "fmi2SetReal")?,
            get_integer: symbol(&library, &shown, "fmi2GetInteger")?,
            set_integer: symbol(&library, &shown, "fmi2SetInteger")?,
            get_boolean: symbol(&library, &shown, "fmi2GetBoolean")?,
            set_boolean: symbol(&library, &shown, "fmi2SetBoolean")?,
            do_step: symbol(&library, &shown, "fmi2DoStep")?,
        };
        Ok(Self {
            api,
            guid: CString::new(guid).map_err(|_| FmiError::Nul("guid"))?,
            resource_uri: CString::new(resource_uri).map_err(|_| FmiError::Nul("resource URI"))?,
            path: shown,
            _library: Arc::new(library),
        })
    }

    pub fn path(&self) -> &str {
        &self.path
    }
}

/// Messages an instance logged (its `componentEnvironment`).
#[derive(Default)]
struct LogSink {
    messages: Mutex<Vec<String>>,
}

unsafe extern "C" fn record_log(
    environment: *mut c_void,
    _instance: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    argument: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the LogSink boxed by Instance, alive while the instance is.
    let sink = unsafe { &*environment.cast::<LogSink>() };
    let text = |pointer: *const c_char| {
        if pointer.is_null() {
            String::new()
        } else {
            // SAFETY: FMI strings are NUL-terminated and valid for the duration of the call.
            unsafe { CStr::from_ptr(pointer) }
                .to_string_lossy()
                .into_owned()
        }
    };
    let format_text = text(format);
    let message = if format_text == "%s" {
        text(argument)
    } else {
        format_text
    };
    if let Ok(mut messages) = sink.messages.lock() {
        messages.push(format!("[{}, status {status}] {message}", text(category)));
    }
}

unsafe extern "C" fn allocate(count: usize, size: usize) -> *mut c_void {
    // SAFETY: plain libc calloc, the allocator FMI 2.0 asks for.
    unsafe { calloc(count, size) }
}

unsafe extern "C" fn release(pointer: *mut c_void) {
    // SAFETY: `pointer` came from `allocate` (calloc) or is NULL.
    unsafe { free(pointer) }
}

/// Variable kinds as the loop addresses them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

/// Variables of one kind, by value reference, with their positions in a dense f64 vector.
#[derive(Default)]
pub struct Group {
    positions: Vec<usize>,
    references: Vec<c_uint>,
    integers: Vec<c_int>,
    reals: Vec<f64>,
}

/// A list of variables read or written together, one FMI call per kind.
#[derive(Default)]
pub struct Accessor {
    real: Group,
    integer: Group,
    boolean: Group,
    len: usize,
}

impl Accessor {
    pub fn new(variables: &[(Kind, u32)]) -> Self {
        let mut accessor = Accessor {
            len: variables.len(),
            ..Default::default()
        };
        for (position, &(kind, reference)) in variables.iter().enumerate() {
            let group = match kind {
                Kind::Real => &mut accessor.real,
                Kind::Integer => &mut accessor.integer,
                Kind::Boolean => &mut accessor.boolean,
            };
            group.positions.push(position);
            group.references.push(reference);
        }
        for group in [
            &mut accessor.real,
            &mut accessor.integer,
            &mut accessor.boolean,
        ] {
            group.integers = vec![0; group.references.len()];
            group.reals = vec![0.0; group.references.len()];
        }
        accessor
    }

    pub fn len(&self) -> usize {
        self.len
    }
}

/// One instantiated FMU.
pub struct Instance<'lib> {
    library: &'lib FmuLibrary,
    component: Component,
    name: String,
    // Boxed so their addresses stay fixed while the FMU holds pointers to them.
    sink: Box<LogSink>,
    _callbacks: Box<CallbackFunctions>,
    initialized: bool,
}

impl<'lib> Instance<'lib> {
    /// fmi2Instantiate (co-simulation, not visible, logging off).
    pub fn new(library: &'lib FmuLibrary, name: &str) -> Result<Self, FmiError> {
        let c_name = CString::new(name).map_err(|_| FmiError::Nul("instance name"))?;
        let sink = Box::<LogSink>::default();
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(record_log),
            allocate_memory: Some(allocate),
            free_memory: Some(release),
            step_finished: None,
            component_environment: (&*sink as *const LogSink).cast_mut().cast(),
        });
        // SAFETY: every pointer argument is a valid NUL-terminated string or the boxed
        // callbacks, which outlive the component (freed in Drop after fmi2FreeInstance).
        let component = unsafe {
            (library.api.instantiate)(
                c_name.as_ptr(),
                CO_SIMULATION,
                library.guid.as_ptr(),
                library.resource_uri.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        let instance = Self {
            library,
            component,
            name: name.to_owned(),
            sink,
            _callbacks: callbacks,
            initialized: false,
        };
        if component.is_null() {
            return Err(FmiError::Instantiate {
                instance: name.to_owned(),
                log: instance.log(),
            });
        }
        Ok(instance)
    }

    fn log(&self) -> String {
        match self.sink.messages.lock() {
            Ok(messages) if !messages.is_empty() => format!(": {}", messages.join("; ")),
            _ => String::new(),
        }
    }

    fn check(&self, call: &'static str, status: Status) -> Result<(), FmiError> {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(FmiError::Call {
                instance: self.name.clone(),
                call,
                status,
                log: self.log(),
            })
        }
    }

    /// fmi2SetupExperiment(startTime) without tolerance or stop time, as FMPy calls it.
    pub fn setup_experiment(&self, start_time: f64) -> Result<(), FmiError> {
        // SAFETY: component is a live instance of this library.
        let status = unsafe {
            (self.library.api.setup_experiment)(self.component, 0, 0.0, start_time, 0, 0.0)
        };
        self.check("fmi2SetupExperiment", status)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmiError> {
        // SAFETY: component is a live instance of this library.
        let status = unsafe { (self.library.api.enter_initialization_mode)(self.component) };
        self.initialized = true;
        self.check("fmi2EnterInitializationMode", status)
    }

    pub fn exit_initialization_mode(&self) -> Result<(), FmiError> {
        // SAFETY: component is a live instance of this library.
        let status = unsafe { (self.library.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", status)
    }

    pub fn do_step(&self, time: f64, step: f64) -> Result<(), FmiError> {
        // SAFETY: component is a live instance of this library.
        let status = unsafe { (self.library.api.do_step)(self.component, time, step, 1) };
        self.check("fmi2DoStep", status)
    }

    /// Reads the accessor's variables into `out` (length accessor.len()).
    pub fn get(&self, accessor: &mut Accessor, out: &mut [f64]) -> Result<(), FmiError> {
        let api = self.library.api;
        let real = &mut accessor.real;
        if !real.references.is_empty() {
            // SAFETY: references and reals have the same length, the call writes that many.
            let status = unsafe {
                (api.get_real)(
                    self.component,
                    real.references.as_ptr(),
                    real.references.len(),
                    real.reals.as_mut_ptr(),
                )
            };
            self.check("fmi2GetReal", status)?;
            for (&position, &value) in real.positions.iter().zip(&real.reals) {
                out[position] = value;
            }
        }
        for (group, call, function) in [
            (&mut accessor.integer, "fmi2GetInteger", api.get_integer),
            (&mut accessor.boolean, "fmi2GetBoolean", api.get_boolean),
        ] {
            if group.references.is_empty() {
                continue;
            }
            // SAFETY: references and integers have the same length, the call writes that many.
            let status = unsafe {
                function(
                    self.component,
                    group.references.as_ptr(),
                    group.references.len(),
                    group.integers.as_mut_ptr(),
                )
            };
            self.check(call, status)?;
            let boolean = call == "fmi2GetBoolean";
            for (&position, &value) in group.positions.iter().zip(&group.integers) {
                out[position] = if boolean {
                    f64::from(u8::from(value != 0))
                } else {
                    f64::from(value)
                };
            }
        }
        Ok(())
    }

    /// Writes `values` (in accessor order) to the accessor's variables; integers are
    /// rounded, booleans are value ≠ 0.
    pub fn set(&self, accessor: &mut Accessor, values: &[f64]) -> Result<(), FmiError> {
        let api = self.library.api;
        let real = &mut accessor.real;
        if !real.references.is_empty() {
            for (slot, &position) in real.reals.iter_mut().zip(&real.positions) {
                *slot = values[position];
            }
            // SAFETY: references and reals have the same length.
            let status = unsafe {
                (api.set_real)(
                    self.component,
                    real.references.as_ptr(),
                    real.references.len(),
                    real.reals.as_ptr(),
                )
            };
            self.check("fmi2SetReal", status)?;
        }
        for (group, call, function) in [
            (&mut accessor.integer, "fmi2SetInteger", api.set_integer),
            (&mut accessor.boolean, "fmi2SetBoolean", api.set_boolean),
        ] {
            if group.references.is_empty() {
                continue;
            }
            let boolean = call == "fmi2SetBoolean";
            for (slot, &position) in group.integers.iter_mut().zip(&group.positions) {
                let value = values[position];
                *slot = if boolean {
                    c_int::from(value != 0.0)
                } else {
                    value.round() as c_int
                };
            }
            // SAFETY: references and integers have the same length.
            let status = unsafe {
                function(
                    self.component,
                    group.references.as_ptr(),
                    group.references.len(),
                    group.integers.as_ptr(),
                )
            };
            self.check(call, status)?;
        }
        Ok(())
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if self.component.is_null() {
            return;
        }
        // SAFETY: component is a live instance; it is not used after fmi2FreeInstance.
        unsafe {
            if self.initialized {
                (self.library.api.terminate)(self.component);
            }
            (self.library.api.free_instance)(self.component);
        }
        self.component = null_mut();
    }
}
