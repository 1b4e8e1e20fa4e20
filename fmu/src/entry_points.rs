//! The 34 FMI 2.0 Co-Simulation functions, generic over the model, on raw C arguments:
//! pointer and length checks, panic catching, then dispatch to [`Instance`].
//! [`crate::export_fmi2!`] exports them under their standard names.
//!
//! # Safety
//! Every function here has the contract of the same-named FMI 2.0 function: pointers
//! are NULL or valid for the stated number of elements, and `c` is NULL or a component
//! returned by [`instantiate`] that has not been freed. (That shared contract is why the
//! functions carry no individual `# Safety` sections.)
#![allow(clippy::missing_safety_doc)]

use crate::fmi2_types::*;
use crate::instance::{FmiValue, Instance, SavedState, INSTANCE_MAGIC, SAVED_STATE_MAGIC};
use crate::logger::{
    send, to_c_string, Logger, LOG_FMI_CALLS, LOG_STATUS_ERROR, LOG_STATUS_WARNING,
};
use crate::model::FmuModel;
use crate::resource_uri::parse_resource_location;
use crate::state_machine::Call;
use std::any::Any;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

fn panic_text(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// The instance behind `c`, if `c` is a live instance of this library.
unsafe fn instance_ptr<M: FmuModel>(c: Fmi2Component) -> Option<*mut Instance<M>> {
    let ptr = c.cast::<Instance<M>>();
    if ptr.is_null() || (*ptr).magic != INSTANCE_MAGIC {
        return None;
    }
    Some(ptr)
}

/// Runs `body` on the instance `c` with panics caught (a panic becomes a logged `fmi2Error`).
unsafe fn with_instance<M: FmuModel>(
    c: Fmi2Component,
    function: &str,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    let Some(ptr) = instance_ptr::<M>(c) else {
        return Fmi2Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let instance = &mut *ptr;
        if instance.logger.is_enabled(LOG_FMI_CALLS) {
            instance.logger.log(LOG_FMI_CALLS, Fmi2Status::Ok, function);
        }
        body(instance)
    }));
    match result {
        Ok(status) => status,
        Err(payload) => {
            let message = format!(
                "{function}: internal error: {}",
                panic_text(payload.as_ref())
            );
            let _ = catch_unwind(AssertUnwindSafe(|| (*ptr).fail(&message)));
            Fmi2Status::Error
        }
    }
}

/// A slice from a C array, or None if `ptr` is NULL while `len > 0` or `len` is absurd.
unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    Some(std::slice::from_raw_parts(ptr, len))
}

/// A mutable slice from a C array (same rules as [`slice`]).
unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() || len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    Some(std::slice::from_raw_parts_mut(ptr, len))
}

unsafe fn c_str<'a>(ptr: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    if ptr.is_null() {
        None
    } else {
        Some(CStr::from_ptr(ptr).to_string_lossy())
    }
}

/// `fmi2GetTypesPlatform`: "default".
pub fn get_types_platform() -> *const c_char {
    FMI2_TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`: "2.0".
pub fn get_version() -> *const c_char {
    FMI2_VERSION.as_ptr()
}

/// `fmi2Instantiate`: a new instance, or NULL (after logging) for a wrong GUID, a wrong
/// `fmuType`, missing callbacks or a missing instance name.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return null_mut();
        }
        let callbacks = *functions;
        if callbacks.logger.is_none() {
            return null_mut();
        }
        let environment = callbacks.component_environment;
        let name = c_str(instance_name)
            .map(|n| n.into_owned())
            .unwrap_or_default();
        let reject = |message: &str| {
            send(
                callbacks.logger,
                environment,
                &to_c_string(&name),
                LOG_STATUS_ERROR,
                Fmi2Status::Error,
                message,
            );
            null_mut()
        };
        if name.is_empty() {
            return reject("fmi2Instantiate: missing instance name");
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return reject(&format!("fmi2Instantiate: fmuType {fmu_type} requested, this FMU supports only Co-Simulation ({FMI2_CO_SIMULATION})"));
        }
        let expected = &M::info().guid;
        match c_str(fmu_guid) {
            Some(given) if given == expected.as_str() => {}
            Some(given) => {
                return reject(&format!(
                    "fmi2Instantiate: wrong GUID {given:?}, this binary is {expected:?}"
                ))
            }
            None => return reject("fmi2Instantiate: missing GUID"),
        }
        let logger = Logger::new(
            callbacks.logger,
            environment,
            &name,
            logging_on != FMI2_FALSE,
        );
        let resource_dir = match c_str(fmu_resource_location) {
            None => None,
            Some(uri) => match parse_resource_location(&uri) {
                Ok(dir) => Some(dir),
                Err(e) => {
                    logger.log(
                        LOG_STATUS_WARNING,
                        Fmi2Status::Warning,
                        &format!("fmi2Instantiate: {e}; continuing without resources"),
                    );
                    None
                }
            },
        };
        Box::into_raw(Box::new(Instance::<M>::new(logger, resource_dir))).cast()
    }));
    result.unwrap_or(null_mut())
}

/// `fmi2FreeInstance`: releases `c` (NULL or foreign pointers are ignored).
pub unsafe fn free_instance<M: FmuModel>(c: Fmi2Component) {
    if let Some(ptr) = instance_ptr::<M>(c) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            (*ptr).magic = 0;
            drop(Box::from_raw(ptr));
        }));
    }
}

/// `fmi2SetDebugLogging`: all categories when `nCategories == 0`, else the listed ones.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", |inst| {
        let on = logging_on != FMI2_FALSE;
        if n_categories == 0 {
            inst.logger.set_all(on);
            return Fmi2Status::Ok;
        }
        let Some(names) = slice(categories, n_categories) else {
            inst.logger.error("fmi2SetDebugLogging: categories is NULL");
            return Fmi2Status::Error;
        };
        let mut status = Fmi2Status::Ok;
        for &name in names {
            match c_str(name) {
                Some(n) if inst.logger.set_category(&n, on) => {}
                Some(n) => {
                    inst.logger
                        .error(&format!("fmi2SetDebugLogging: unknown log category {n:?}"));
                    status = Fmi2Status::Error;
                }
                None => {
                    inst.logger.error("fmi2SetDebugLogging: NULL category name");
                    status = Fmi2Status::Error;
                }
            }
        }
        status
    })
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2EnterInitializationMode", |inst| {
        inst.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2ExitInitializationMode", |inst| {
        inst.exit_initialization_mode()
    })
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Terminate", |inst| inst.terminate())
}

/// `fmi2Reset`.
pub unsafe fn reset<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Reset", |inst| inst.reset())
}

unsafe fn get_typed<M: FmuModel, T: FmiValue>(
    function: &str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> Fmi2Status {
    with_instance::<M>(c, function, |inst| {
        match (slice(vr, nvr), slice_mut(value, nvr)) {
            (Some(vrs), Some(out)) => inst.get_values(function, vrs, |i, v| out[i] = v),
            _ => inst.fail(&format!("{function}: NULL array with nvr = {nvr}")),
        }
    })
}

unsafe fn set_typed<M: FmuModel, T: FmiValue>(
    function: &str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
) -> Fmi2Status {
    with_instance::<M>(c, function, |inst| {
        match (slice(vr, nvr), slice(value, nvr)) {
            (Some(vrs), Some(values)) => inst.set_values(function, vrs, |i| values[i]),
            _ => inst.fail(&format!("{function}: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2GetReal`.
pub unsafe fn get_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    get_typed::<M, f64>("fmi2GetReal", c, vr, nvr, value)
}

/// `fmi2GetInteger`.
pub unsafe fn get_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    get_typed::<M, i32>("fmi2GetInteger", c, vr, nvr, value)
}

/// `fmi2GetBoolean` (values 0/1 as `int`).
pub unsafe fn get_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBoolean", |inst| {
        match (slice(vr, nvr), slice_mut(value, nvr)) {
            (Some(vrs), Some(out)) => inst.get_values("fmi2GetBoolean", vrs, |i, v: bool| {
                out[i] = Fmi2Boolean::from(v)
            }),
            _ => inst.fail(&format!("fmi2GetBoolean: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2GetString`: this layer declares no String variables, so every reference is unknown.
pub unsafe fn get_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetString", |inst| {
        if let Err(s) = inst.check_state(Call::GetValues, "fmi2GetString") {
            return s;
        }
        match (slice(vr, nvr), slice_mut(value, nvr)) {
            (Some([]), _) => Fmi2Status::Ok,
            (Some([first, ..]), Some(_)) => {
                inst.fail(&format!("fmi2GetString: unknown value reference {first}"))
            }
            _ => inst.fail(&format!("fmi2GetString: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2SetReal`.
pub unsafe fn set_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    set_typed::<M, f64>("fmi2SetReal", c, vr, nvr, value)
}

/// `fmi2SetInteger`.
pub unsafe fn set_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    set_typed::<M, i32>("fmi2SetInteger", c, vr, nvr, value)
}

/// `fmi2SetBoolean` (any non-zero `int` is true).
pub unsafe fn set_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetBoolean", |inst| {
        match (slice(vr, nvr), slice(value, nvr)) {
            (Some(vrs), Some(values)) => {
                inst.set_values("fmi2SetBoolean", vrs, |i| values[i] != FMI2_FALSE)
            }
            _ => inst.fail(&format!("fmi2SetBoolean: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2SetString`: no String variables, so every reference is unknown.
pub unsafe fn set_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetString", |inst| {
        if let Err(s) = inst.check_state(Call::SetValues, "fmi2SetString") {
            return s;
        }
        match (slice(vr, nvr), slice(value, nvr)) {
            (Some([]), _) => Fmi2Status::Ok,
            (Some([first, ..]), Some(_)) => {
                inst.fail(&format!("fmi2SetString: unknown value reference {first}"))
            }
            _ => inst.fail(&format!("fmi2SetString: NULL array with nvr = {nvr}")),
        }
    })
}

unsafe fn saved_state<'a, M: FmuModel>(state: Fmi2FmuState) -> Option<&'a mut SavedState<M>> {
    let ptr = state.cast::<SavedState<M>>();
    if ptr.is_null() || (*ptr).magic != SAVED_STATE_MAGIC {
        return None;
    }
    Some(&mut *ptr)
}

unsafe fn store_state<M: FmuModel>(slot: *mut Fmi2FmuState, saved: SavedState<M>) {
    match saved_state::<M>(*slot) {
        Some(existing) => *existing = saved,
        None => *slot = Box::into_raw(Box::new(saved)).cast(),
    }
}

/// `fmi2GetFMUstate`: saves the instance into `*fmu_state` (reused when it holds a state).
pub unsafe fn get_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", |inst| {
        if fmu_state.is_null() {
            return inst.fail("fmi2GetFMUstate: FMUstate is NULL");
        }
        store_state(fmu_state, inst.save_state());
        Fmi2Status::Ok
    })
}

/// `fmi2SetFMUstate`: continues from a state saved by this library.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Fmi2Component, fmu_state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", |inst| {
        match saved_state::<M>(fmu_state) {
            Some(saved) => {
                inst.restore_state(saved);
                Fmi2Status::Ok
            }
            None => inst.fail("fmi2SetFMUstate: not an FMU state of this FMU"),
        }
    })
}

/// `fmi2FreeFMUstate`: releases `*fmu_state` and sets it to NULL.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", |inst| {
        if fmu_state.is_null() {
            return inst.fail("fmi2FreeFMUstate: FMUstate is NULL");
        }
        if (*fmu_state).is_null() {
            return Fmi2Status::Ok;
        }
        match saved_state::<M>(*fmu_state) {
            Some(saved) => {
                saved.magic = 0;
                drop(Box::from_raw(saved as *mut SavedState<M>));
                *fmu_state = null_mut();
                Fmi2Status::Ok
            }
            None => inst.fail("fmi2FreeFMUstate: not an FMU state of this FMU"),
        }
    })
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
        match (saved_state::<M>(fmu_state), size.is_null()) {
            (Some(saved), false) => {
                *size = Instance::<M>::serialize(saved).len();
                Fmi2Status::Ok
            }
            _ => inst.fail("fmi2SerializedFMUstateSize: invalid FMUstate or NULL size"),
        }
    })
}

/// `fmi2SerializeFMUstate`: writes the versioned byte form into `serialized_state[..size]`.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    serialized_state: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", |inst| {
        let Some(saved) = saved_state::<M>(fmu_state) else {
            return inst.fail("fmi2SerializeFMUstate: not an FMU state of this FMU");
        };
        let bytes = Instance::<M>::serialize(saved);
        match slice_mut(serialized_state.cast::<u8>(), size) {
            Some(out) if out.len() >= bytes.len() => {
                out[..bytes.len()].copy_from_slice(&bytes);
                Fmi2Status::Ok
            }
            _ => inst.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes, {} needed",
                bytes.len()
            )),
        }
    })
}

/// `fmi2DeSerializeFMUstate`: parses a serialized state into `*fmu_state`.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    serialized_state: *const Fmi2Byte,
    size: usize,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
        let Some(bytes) = slice(serialized_state.cast::<u8>(), size) else {
            return inst.fail("fmi2DeSerializeFMUstate: serializedState is NULL");
        };
        if fmu_state.is_null() {
            return inst.fail("fmi2DeSerializeFMUstate: FMUstate is NULL");
        }
        match inst.deserialize(bytes) {
            Ok(saved) => {
                store_state(fmu_state, saved);
                Fmi2Status::Ok
            }
            Err(e) => inst.fail(&format!("fmi2DeSerializeFMUstate: {e}")),
        }
    })
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
pub unsafe fn get_directional_derivative<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetDirectionalDerivative", |inst| {
        inst.unsupported("fmi2GetDirectionalDerivative")
    })
}

/// `fmi2SetRealInputDerivatives`: not provided (`canInterpolateInputs="false"`).
pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetRealInputDerivatives", |inst| {
        inst.unsupported("fmi2SetRealInputDerivatives")
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealOutputDerivatives", |inst| {
        inst.unsupported("fmi2GetRealOutputDerivatives")
    })
}

/// `fmi2DoStep`.
pub unsafe fn do_step<M: FmuModel>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DoStep", |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    })
}

/// `fmi2CancelStep`: steps are synchronous, so there is never a step to cancel.
pub unsafe fn cancel_step<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2CancelStep", |inst| {
        inst.unsupported("fmi2CancelStep (steps are synchronous)")
    })
}

/// `fmi2GetStatus`: only meaningful after `fmi2Pending`, which this FMU never returns.
pub unsafe fn get_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStatus", |inst| {
        inst.unsupported("fmi2GetStatus (no asynchronous step)")
    })
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
pub unsafe fn get_real_status<M: FmuModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealStatus", |inst| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME || value.is_null() {
            return inst.unsupported(&format!("fmi2GetRealStatus with kind {kind} or NULL value"));
        }
        match inst.last_successful_time() {
            Ok(t) => {
                *value = t;
                Fmi2Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetIntegerStatus`: no Integer status kind exists in FMI 2.0.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetIntegerStatus", |inst| {
        inst.unsupported("fmi2GetIntegerStatus")
    })
}

/// `fmi2GetBooleanStatus(fmi2Terminated)`: always false.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBooleanStatus", |inst| {
        if kind != FMI2_TERMINATED || value.is_null() {
            return inst.unsupported(&format!(
                "fmi2GetBooleanStatus with kind {kind} or NULL value"
            ));
        }
        match inst.terminated_status() {
            Ok(t) => {
                *value = Fmi2Boolean::from(t);
                Fmi2Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetStringStatus(fmi2PendingStatus)`: there is never a pending step.
pub unsafe fn get_string_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStringStatus", |inst| {
        inst.unsupported("fmi2GetStringStatus (no asynchronous step)")
    })
}
