//! The 34 FMI 2.0 Co-Simulation functions, generic over the model, on raw C arguments:
//! pointer and length checks, panic catching, then dispatch to [`Instance`].
//! [`crate::export_fmi2!`] exports them under their standard names.
//!
//! Component and FMU-state handles are never read through: every `fmi2Component` and
//! `fmi2FMUstate` is looked up in a process-wide registry of the live instances and
//! states this library created (address and model type, guarded by a mutex), so a NULL,
//! foreign, freed or other-model pointer gets `fmi2Error` (NULL from `fmi2FreeInstance`'s
//! point of view: ignored) instead of undefined behaviour. The remaining contract is the
//! FMI standard's: array arguments are NULL or valid for the stated number of elements,
//! strings are NULL or NUL-terminated, and one instance is not called from two threads
//! at once. Each function's `# Safety` section says which of its pointers that covers.

use crate::fmi2_types::*;
use crate::instance::{FmiValue, Instance, SavedState};
use crate::logger::{
    send, to_c_string, Logger, LOG_FMI_CALLS, LOG_STATUS_ERROR, LOG_STATUS_WARNING,
};
use crate::model::FmuModel;
use crate::resource_uri::parse_resource_location;
use crate::state_machine::Call;
use std::any::{Any, TypeId};
use std::collections::BTreeSet;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;
use std::sync::{Mutex, MutexGuard};

/// A handle this library gave out: its address and the model type it belongs to.
type Handle = (usize, TypeId);

/// The live instances and FMU states of this process, created by [`instantiate`] /
/// [`get_fmu_state`] / [`deserialize_fmu_state`] and removed when freed.
struct Registry {
    instances: BTreeSet<Handle>,
    states: BTreeSet<Handle>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    instances: BTreeSet::new(),
    states: BTreeSet::new(),
});

/// The registry, also after a panic elsewhere poisoned the lock (its sets stay consistent:
/// every update is a single insert or remove).
fn registry() -> MutexGuard<'static, Registry> {
    REGISTRY
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn handle<M: FmuModel, T>(ptr: *const T) -> Handle {
    (ptr as usize, TypeId::of::<M>())
}

/// Number of live instances and FMU states of model `M` (for leak checks in tests).
pub fn live_handles<M: FmuModel>() -> (usize, usize) {
    let registry = registry();
    let of_m = |set: &BTreeSet<Handle>| set.iter().filter(|h| h.1 == TypeId::of::<M>()).count();
    (of_m(&registry.instances), of_m(&registry.states))
}

fn panic_text(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("unknown panic")
}

/// The instance behind `c`, if `c` is a live instance of model `M` of this library
/// (looked up in the registry, never read through).
fn instance_ptr<M: FmuModel>(c: Fmi2Component) -> Option<*mut Instance<M>> {
    let ptr = c.cast::<Instance<M>>();
    registry()
        .instances
        .contains(&handle::<M, _>(ptr))
        .then_some(ptr)
}

/// Runs `body` on the instance `c` with panics caught (a panic becomes a logged `fmi2Error`);
/// `fmi2Error` without touching `c` if it is not a live instance of `M`.
fn with_instance<M: FmuModel>(
    c: Fmi2Component,
    function: &str,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    let Some(ptr) = instance_ptr::<M>(c) else {
        return Fmi2Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is in the registry, so it came from `Box::into_raw` in
        // `instantiate` and has not been freed; FMI forbids concurrent calls on one
        // instance, so this is the only reference for the duration of the call.
        let instance = unsafe { &mut *ptr };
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
            // SAFETY: as above; the panicking body's borrow has ended with the unwind.
            let _ = catch_unwind(AssertUnwindSafe(|| unsafe { (*ptr).fail(&message) }));
            Fmi2Status::Error
        }
    }
}

/// Whether a C array of `len` elements at `ptr` can be a Rust slice: non-NULL, aligned,
/// and not larger than `isize::MAX` bytes.
fn plausible_array<T>(ptr: *const T, len: usize) -> bool {
    !ptr.is_null()
        && ptr.is_aligned()
        && len <= isize::MAX as usize / std::mem::size_of::<T>().max(1)
}

/// A slice from a C array, or None if `ptr` is NULL (or misaligned) while `len > 0`, or
/// `len` is absurd.
///
/// # Safety
/// A non-NULL `ptr` must be valid for reads of `len` elements for `'a`.
unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        return Some(&[]);
    }
    if !plausible_array(ptr, len) {
        return None;
    }
    // SAFETY: non-NULL, aligned, size bounded (checked above); valid for `len` reads by
    // this function's contract (the FMI caller's).
    Some(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// A mutable slice from a C array (same rules as [`slice`]).
///
/// # Safety
/// A non-NULL `ptr` must be valid for reads and writes of `len` elements for `'a`, and
/// not aliased by another live reference.
unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        return Some(&mut []);
    }
    if !plausible_array(ptr, len) {
        return None;
    }
    // SAFETY: as in `slice`, plus exclusive access by this function's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// The string at `ptr` (lossily UTF-8), or None for NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to a NUL-terminated string valid for `'a`.
unsafe fn c_str<'a>(ptr: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by this function's contract.
        Some(unsafe { CStr::from_ptr(ptr) }.to_string_lossy())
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
///
/// # Safety
/// `functions` is NULL or points to a valid `fmi2CallbackFunctions`; the strings are NULL
/// or NUL-terminated.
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
        if functions.is_null() || !functions.is_aligned() {
            return null_mut();
        }
        // SAFETY: non-NULL and aligned; valid by this function's contract.
        let callbacks = unsafe { *functions };
        if callbacks.logger.is_none() {
            return null_mut();
        }
        let environment = callbacks.component_environment;
        // SAFETY: NULL or NUL-terminated by the contract (so are the two below).
        let name = unsafe { c_str(instance_name) }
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
        // SAFETY: see above.
        match unsafe { c_str(fmu_guid) } {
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
        // SAFETY: see above.
        let resource_dir = match unsafe { c_str(fmu_resource_location) } {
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
        let ptr = Box::into_raw(Box::new(Instance::<M>::new(logger, resource_dir)));
        registry().instances.insert(handle::<M, _>(ptr));
        ptr.cast()
    }));
    result.unwrap_or(null_mut())
}

/// `fmi2FreeInstance`: releases `c`; NULL, foreign, freed or other-model pointers are
/// ignored (they are not in the registry).
pub fn free_instance<M: FmuModel>(c: Fmi2Component) {
    let ptr = c.cast::<Instance<M>>();
    if !registry().instances.remove(&handle::<M, _>(ptr)) {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` was in the registry (so it came from `Box::into_raw` in
        // `instantiate` and was not freed), and removing it makes this the only release.
        drop(unsafe { Box::from_raw(ptr) });
    }));
}

/// `fmi2SetDebugLogging`: all categories when `nCategories == 0`, else the listed ones.
///
/// # Safety
/// `categories` is NULL or valid for `n_categories` reads of NULL or NUL-terminated strings.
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
        // SAFETY: NULL or valid for `n_categories` reads by the contract.
        let Some(names) = (unsafe { slice(categories, n_categories) }) else {
            inst.logger.error("fmi2SetDebugLogging: categories is NULL");
            return Fmi2Status::Error;
        };
        let mut status = Fmi2Status::Ok;
        for &name in names {
            // SAFETY: each entry is NULL or NUL-terminated by the contract.
            match unsafe { c_str(name) } {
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
pub fn setup_experiment<M: FmuModel>(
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
pub fn enter_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2EnterInitializationMode", |inst| {
        inst.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`.
pub fn exit_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2ExitInitializationMode", |inst| {
        inst.exit_initialization_mode()
    })
}

/// `fmi2Terminate`.
pub fn terminate<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Terminate", |inst| inst.terminate())
}

/// `fmi2Reset`.
pub fn reset<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Reset", |inst| inst.reset())
}

/// # Safety
/// `vr` is NULL or valid for `nvr` reads, `value` NULL or valid for `nvr` writes.
unsafe fn get_typed<M: FmuModel, T: FmiValue>(
    function: &str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> Fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice_mut(value, nvr)) } {
            (Some(vrs), Some(out)) => inst.get_values(function, vrs, |i, v| out[i] = v),
            _ => inst.fail(&format!("{function}: NULL array with nvr = {nvr}")),
        }
    })
}

/// # Safety
/// `vr` and `value` are NULL or valid for `nvr` reads.
unsafe fn set_typed<M: FmuModel, T: FmiValue>(
    function: &str,
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
) -> Fmi2Status {
    with_instance::<M>(c, function, |inst| {
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice(value, nvr)) } {
            (Some(vrs), Some(values)) => inst.set_values(function, vrs, |i| values[i]),
            _ => inst.fail(&format!("{function}: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` is NULL or valid for `nvr` reads, `value` NULL or valid for `nvr` writes.
pub unsafe fn get_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { get_typed::<M, f64>("fmi2GetReal", c, vr, nvr, value) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// `vr` is NULL or valid for `nvr` reads, `value` NULL or valid for `nvr` writes.
pub unsafe fn get_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { get_typed::<M, i32>("fmi2GetInteger", c, vr, nvr, value) }
}

/// `fmi2GetBoolean` (values 0/1 as `int`).
///
/// # Safety
/// `vr` is NULL or valid for `nvr` reads, `value` NULL or valid for `nvr` writes.
pub unsafe fn get_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBoolean", |inst| {
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice_mut(value, nvr)) } {
            (Some(vrs), Some(out)) => inst.get_values("fmi2GetBoolean", vrs, |i, v: bool| {
                out[i] = Fmi2Boolean::from(v)
            }),
            _ => inst.fail(&format!("fmi2GetBoolean: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2GetString`: this layer declares no String variables, so every reference is unknown.
///
/// # Safety
/// `vr` is NULL or valid for `nvr` reads, `value` NULL or valid for `nvr` writes.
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
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice_mut(value, nvr)) } {
            (Some([]), _) => Fmi2Status::Ok,
            (Some([first, ..]), Some(_)) => {
                inst.fail(&format!("fmi2GetString: unknown value reference {first}"))
            }
            _ => inst.fail(&format!("fmi2GetString: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// `vr` and `value` are NULL or valid for `nvr` reads.
pub unsafe fn set_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { set_typed::<M, f64>("fmi2SetReal", c, vr, nvr, value) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// `vr` and `value` are NULL or valid for `nvr` reads.
pub unsafe fn set_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: the same contract.
    unsafe { set_typed::<M, i32>("fmi2SetInteger", c, vr, nvr, value) }
}

/// `fmi2SetBoolean` (any non-zero `int` is true).
///
/// # Safety
/// `vr` and `value` are NULL or valid for `nvr` reads.
pub unsafe fn set_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetBoolean", |inst| {
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice(value, nvr)) } {
            (Some(vrs), Some(values)) => {
                inst.set_values("fmi2SetBoolean", vrs, |i| values[i] != FMI2_FALSE)
            }
            _ => inst.fail(&format!("fmi2SetBoolean: NULL array with nvr = {nvr}")),
        }
    })
}

/// `fmi2SetString`: no String variables, so every reference is unknown.
///
/// # Safety
/// `vr` and `value` are NULL or valid for `nvr` reads.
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
        // SAFETY: this function's contract.
        match unsafe { (slice(vr, nvr), slice(value, nvr)) } {
            (Some([]), _) => Fmi2Status::Ok,
            (Some([first, ..]), Some(_)) => {
                inst.fail(&format!("fmi2SetString: unknown value reference {first}"))
            }
            _ => inst.fail(&format!("fmi2SetString: NULL array with nvr = {nvr}")),
        }
    })
}

/// The saved state behind `state`, if it is a live FMU state of model `M` (looked up in
/// the registry, never read through).
fn saved_state_ptr<M: FmuModel>(state: Fmi2FmuState) -> Option<*mut SavedState<M>> {
    let ptr = state.cast::<SavedState<M>>();
    registry()
        .states
        .contains(&handle::<M, _>(ptr))
        .then_some(ptr)
}

/// The saved state behind `state`, borrowed for one call.
///
/// # Safety
/// No other reference to that state may be live (FMI: no concurrent calls on it).
unsafe fn saved_state<'a, M: FmuModel>(state: Fmi2FmuState) -> Option<&'a mut SavedState<M>> {
    // SAFETY: a registered pointer came from `Box::into_raw` and has not been freed;
    // exclusive by this function's contract.
    saved_state_ptr::<M>(state).map(|ptr| unsafe { &mut *ptr })
}

/// Writes `saved` into `*slot`: over the state it holds if that is a live state of `M`,
/// else into a new, registered one.
///
/// # Safety
/// `slot` is non-NULL, aligned and valid for reads and writes of one pointer.
unsafe fn store_state<M: FmuModel>(slot: *mut Fmi2FmuState, saved: SavedState<M>) {
    // SAFETY: `slot` is valid by this function's contract; the state it names is only
    // used if registered (see `saved_state`).
    unsafe {
        match saved_state::<M>(*slot) {
            Some(existing) => *existing = saved,
            None => {
                let ptr = Box::into_raw(Box::new(saved));
                registry().states.insert(handle::<M, _>(ptr));
                *slot = ptr.cast();
            }
        }
    }
}

/// Whether `slot` can be written as an `fmi2FMUstate*`: non-NULL and aligned.
fn usable_slot(slot: *mut Fmi2FmuState) -> bool {
    !slot.is_null() && slot.is_aligned()
}

/// `fmi2GetFMUstate`: saves the instance into `*fmu_state` (reused when it holds a state).
///
/// # Safety
/// `fmu_state` is NULL or valid for reads and writes of one `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", |inst| {
        if !usable_slot(fmu_state) {
            return inst.fail("fmi2GetFMUstate: FMUstate is NULL");
        }
        // SAFETY: checked non-NULL and aligned; valid by the contract.
        unsafe { store_state(fmu_state, inst.save_state()) };
        Fmi2Status::Ok
    })
}

/// `fmi2SetFMUstate`: continues from a state saved by this library.
// `fmu_state` is only dereferenced once found in the registry of live states.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
pub fn set_fmu_state<M: FmuModel>(c: Fmi2Component, fmu_state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", |inst| {
        // SAFETY: registered states are only borrowed for the duration of one call.
        match unsafe { saved_state::<M>(fmu_state) } {
            Some(saved) => {
                inst.restore_state(saved);
                Fmi2Status::Ok
            }
            None => inst.fail("fmi2SetFMUstate: not an FMU state of this FMU"),
        }
    })
}

/// `fmi2FreeFMUstate`: releases `*fmu_state` and sets it to NULL.
///
/// # Safety
/// `fmu_state` is NULL or valid for reads and writes of one `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", |inst| {
        if !usable_slot(fmu_state) {
            return inst.fail("fmi2FreeFMUstate: FMUstate is NULL");
        }
        // SAFETY: checked non-NULL and aligned; valid by the contract.
        let state = unsafe { *fmu_state };
        if state.is_null() {
            return Fmi2Status::Ok;
        }
        let ptr = state.cast::<SavedState<M>>();
        if !registry().states.remove(&handle::<M, _>(ptr)) {
            return inst.fail("fmi2FreeFMUstate: not an FMU state of this FMU");
        }
        // SAFETY: it was registered (from `Box::into_raw`, not freed) and removing it
        // makes this the only release; `fmu_state` is valid for a write (see above).
        unsafe {
            drop(Box::from_raw(ptr));
            *fmu_state = null_mut();
        }
        Fmi2Status::Ok
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `size` is NULL or valid for one write.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
        // SAFETY: registered states are only borrowed for the duration of one call.
        let saved = unsafe { saved_state::<M>(fmu_state) };
        match (saved, size.is_null() || !size.is_aligned()) {
            (Some(saved), false) => match Instance::<M>::serialize(saved) {
                Ok(bytes) => {
                    // SAFETY: checked non-NULL and aligned; valid by the contract.
                    unsafe { *size = bytes.len() };
                    Fmi2Status::Ok
                }
                Err(e) => inst.fail(&format!("fmi2SerializedFMUstateSize: {e}")),
            },
            _ => inst.fail("fmi2SerializedFMUstateSize: invalid FMUstate or NULL size"),
        }
    })
}

/// `fmi2SerializeFMUstate`: writes the versioned byte form into `serialized_state[..size]`.
///
/// # Safety
/// `serialized_state` is NULL or valid for `size` writes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    serialized_state: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", |inst| {
        // SAFETY: registered states are only borrowed for the duration of one call.
        let Some(saved) = (unsafe { saved_state::<M>(fmu_state) }) else {
            return inst.fail("fmi2SerializeFMUstate: not an FMU state of this FMU");
        };
        let bytes = match Instance::<M>::serialize(saved) {
            Ok(bytes) => bytes,
            Err(e) => return inst.fail(&format!("fmi2SerializeFMUstate: {e}")),
        };
        // SAFETY: NULL or valid for `size` writes by the contract.
        match unsafe { slice_mut(serialized_state.cast::<u8>(), size) } {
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
///
/// # Safety
/// `serialized_state` is NULL or valid for `size` reads; `fmu_state` NULL or valid for
/// reads and writes of one `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    serialized_state: *const Fmi2Byte,
    size: usize,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
        // SAFETY: NULL or valid for `size` reads by the contract.
        let Some(bytes) = (unsafe { slice(serialized_state.cast::<u8>(), size) }) else {
            return inst.fail("fmi2DeSerializeFMUstate: serializedState is NULL");
        };
        if !usable_slot(fmu_state) {
            return inst.fail("fmi2DeSerializeFMUstate: FMUstate is NULL");
        }
        match inst.deserialize(bytes) {
            Ok(saved) => {
                // SAFETY: checked non-NULL and aligned; valid by the contract.
                unsafe { store_state(fmu_state, saved) };
                Fmi2Status::Ok
            }
            Err(e) => inst.fail(&format!("fmi2DeSerializeFMUstate: {e}")),
        }
    })
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
pub fn get_directional_derivative<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetDirectionalDerivative", |inst| {
        inst.unsupported("fmi2GetDirectionalDerivative")
    })
}

/// `fmi2SetRealInputDerivatives`: not provided (`canInterpolateInputs="false"`).
pub fn set_real_input_derivatives<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetRealInputDerivatives", |inst| {
        inst.unsupported("fmi2SetRealInputDerivatives")
    })
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
pub fn get_real_output_derivatives<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealOutputDerivatives", |inst| {
        inst.unsupported("fmi2GetRealOutputDerivatives")
    })
}

/// `fmi2DoStep`.
pub fn do_step<M: FmuModel>(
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
pub fn cancel_step<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2CancelStep", |inst| {
        inst.unsupported("fmi2CancelStep (steps are synchronous)")
    })
}

/// `fmi2GetStatus`: only meaningful after `fmi2Pending`, which this FMU never returns.
pub fn get_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStatus", |inst| {
        inst.unsupported("fmi2GetStatus (no asynchronous step)")
    })
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
///
/// # Safety
/// `value` is NULL or valid for one write.
pub unsafe fn get_real_status<M: FmuModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealStatus", |inst| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME || value.is_null() || !value.is_aligned() {
            return inst.unsupported(&format!("fmi2GetRealStatus with kind {kind} or NULL value"));
        }
        match inst.last_successful_time() {
            Ok(t) => {
                // SAFETY: checked non-NULL and aligned; valid by the contract.
                unsafe { *value = t };
                Fmi2Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetIntegerStatus`: no Integer status kind exists in FMI 2.0.
pub fn get_integer_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetIntegerStatus", |inst| {
        inst.unsupported("fmi2GetIntegerStatus")
    })
}

/// `fmi2GetBooleanStatus(fmi2Terminated)`: always false.
///
/// # Safety
/// `value` is NULL or valid for one write.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBooleanStatus", |inst| {
        if kind != FMI2_TERMINATED || value.is_null() || !value.is_aligned() {
            return inst.unsupported(&format!(
                "fmi2GetBooleanStatus with kind {kind} or NULL value"
            ));
        }
        match inst.terminated_status() {
            Ok(t) => {
                // SAFETY: checked non-NULL and aligned; valid by the contract.
                unsafe { *value = Fmi2Boolean::from(t) };
                Fmi2Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetStringStatus(fmi2PendingStatus)`: there is never a pending step.
pub fn get_string_status<M: FmuModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStringStatus", |inst| {
        inst.unsupported("fmi2GetStringStatus (no asynchronous step)")
    })
}
