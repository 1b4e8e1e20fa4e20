//! Our own `#[repr(C)]` bindings of the FMI 2.0 C types (fmi2TypesPlatform.h and
//! fmi2FunctionTypes.h of the standard, "default" platform), with the exact layouts.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: opaque pointer to an FMU instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: opaque pointer owned by the importer.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque pointer to a saved FMU state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference` (`unsigned int`).
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real` (`double`).
pub type Fmi2Real = f64;
/// `fmi2Integer` (`int`).
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (`int`, 0 = false, 1 = true).
pub type Fmi2Boolean = c_int;
/// `fmi2Char` (`char`).
pub type Fmi2Char = c_char;
/// `fmi2String` (`const char*`).
pub type Fmi2String = *const c_char;
/// `fmi2Byte` (`char`).
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status`: the result of every FMI function.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// `fmi2OK`.
    Ok = 0,
    /// `fmi2Warning`.
    Warning = 1,
    /// `fmi2Discard`.
    Discard = 2,
    /// `fmi2Error`.
    Error = 3,
    /// `fmi2Fatal`.
    Fatal = 4,
    /// `fmi2Pending`.
    Pending = 5,
}

/// `fmi2Type`: the interface an importer asks for in `fmi2Instantiate` (a C `int`;
/// kept as an integer so that an out-of-range value from a caller is not undefined behaviour).
pub type Fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind` of `fmi2Get*Status` (a C `int`, kept as an integer for the same reason).
pub type Fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: `void (*)(env, instanceName, status, category, message, ...)`.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`: `void* (*)(size_t nobj, size_t size)`.
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`: `void (*)(void* obj)`.
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`: `void (*)(env, status)`.
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`: the importer's callbacks passed to `fmi2Instantiate`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct Fmi2CallbackFunctions {
    /// Message sink (required).
    pub logger: Fmi2CallbackLogger,
    /// Memory allocator (unused: the FMU uses the Rust allocator).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Memory release (unused).
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Asynchronous step completion (unused: `fmi2DoStep` is synchronous).
    pub step_finished: Fmi2StepFinished,
    /// Importer pointer handed back to every callback.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2TypesPlatform` returned by `fmi2GetTypesPlatform`.
pub const FMI2_TYPES_PLATFORM: &std::ffi::CStr = c"default";
/// `fmi2Version` returned by `fmi2GetVersion`.
pub const FMI2_VERSION: &std::ffi::CStr = c"2.0";
