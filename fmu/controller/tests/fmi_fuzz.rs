//! Fuzz of the FMI layer on the real controller model: 100,000 seeded random calls of all
//! 34 FMI 2.0 Co-Simulation functions (random value-reference arrays with unknown and
//! wrong-type references, NaN/±Inf/out-of-range values, NULL pointers where the standard
//! lets an FMU detect them, foreign and freed handles, several instances and FMU states,
//! corrupted serialized states, random call order), each status compared with what an
//! independent model of the FMI 2.0 Co-Simulation state machine (FMI 2.0 §4.2.4, Table
//! "state machine of calling sequence") expects. A counting allocator checks that
//! nothing leaks: after every instance and state is freed, the live heap bytes equal
//! the baseline, and the layer's registry holds no handle.
//!
//! The oracle follows the standard, not the implementation: legality of each function
//! per state, the set rules of `fmi2SetXXX` (inputs, `initial="exact"/"approx"`,
//! tunable parameters), finite values within min/max, all-or-nothing sets, and an
//! illegal call or invalid argument moves the instance to the Error state (from which
//! only get, FMU-state, reset, debug-logging and free functions remain). Calls that run
//! the controller itself (exit initialization, step, a get that computes outputs) may
//! legitimately fail on random but valid inputs; the oracle then expects the Error
//! state, and the test requires that most steps succeed.

use fmu::entry_points as ep;
use fmu::fmi2_types::*;
use fmu::{BaseType, Causality, FmuModel, Initial, Variability, VariableTable};
use fmu_controller::ControllerModel;
use std::collections::BTreeMap;
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicUsize, Ordering};

type M = ControllerModel;

#[path = "common/live_bytes_allocator.rs"]
mod live_bytes_allocator;
use live_bytes_allocator::{live_bytes, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// SplitMix64: a small, seeded, portable generator. (Which handle a call picks also
/// depends on heap addresses, so counts vary slightly between environments.)
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

static LOG_MESSAGES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "C" fn count_log(
    _environment: Fmi2ComponentEnvironment,
    _instance: Fmi2String,
    _status: Fmi2Status,
    _category: Fmi2String,
    _format: Fmi2String,
    _argument: Fmi2String,
) {
    LOG_MESSAGES.fetch_add(1, Ordering::Relaxed);
}

type FixedLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    Fmi2String,
);

fn callbacks(with_logger: bool) -> Fmi2CallbackFunctions {
    // SAFETY: the layer always calls the logger with the format "%s" and exactly one
    // string argument, so the fixed-arity function receives what it declares.
    let logger = with_logger.then(|| unsafe {
        std::mem::transmute::<
            FixedLogger,
            unsafe extern "C" fn(
                Fmi2ComponentEnvironment,
                Fmi2String,
                Fmi2Status,
                Fmi2String,
                Fmi2String,
                ...
            ),
        >(count_log)
    });
    Fmi2CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    }
}

/// The oracle's Co-Simulation states (FMI 2.0 §4.2.4; StepFailed is never entered by
/// an FMU without asynchronous or discarded steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
}

/// Legality of a call kind in a state, from the standard's calling-sequence table.
fn legal(kind: Kind, state: State) -> bool {
    use State::*;
    match kind {
        Kind::Setup | Kind::EnterInit => state == Instantiated,
        Kind::ExitInit => state == Initialization,
        Kind::Terminate | Kind::DoStep => state == StepComplete,
        Kind::Get => state != Instantiated,
        Kind::Set => matches!(state, Instantiated | Initialization | StepComplete),
        Kind::Status => matches!(state, StepComplete | Terminated),
    }
}

#[derive(Clone, Copy)]
enum Kind {
    Setup,
    EnterInit,
    ExitInit,
    Terminate,
    DoStep,
    Get,
    Set,
    Status,
}

/// Whether `fmi2SetXXX` may set the variable in `state` (FMI 2.0 §2.2.7 causality /
/// initial rules and the footnotes of the fmi2SetXXX row of the state table).
fn settable(
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    state: State,
) -> bool {
    if variability == Variability::Constant {
        return false;
    }
    let input = causality == Causality::Input;
    match state {
        State::Instantiated => input || matches!(initial, Some(Initial::Exact | Initial::Approx)),
        State::Initialization => input || initial == Some(Initial::Exact),
        State::StepComplete => {
            input || (causality == Causality::Parameter && variability == Variability::Tunable)
        }
        _ => false,
    }
}

struct Instance {
    c: Fmi2Component,
    state: State,
    time: f64,
    stop: Option<f64>,
}

/// One saved FMU state as the oracle sees it.
#[derive(Clone, Copy)]
struct Saved {
    state: State,
    time: f64,
    stop: Option<f64>,
}

#[derive(Default)]
struct Tally {
    calls: usize,
    by_function: BTreeMap<&'static str, usize>,
    ok: usize,
    model_errors: usize,
    successful_steps: usize,
}

struct Fuzzer {
    rng: Rng,
    /// Guided call: valid arguments only, on instance `target`.
    strict: bool,
    target: Option<usize>,
    table: &'static VariableTable,
    guid: CString,
    instances: Vec<Instance>,
    states: BTreeMap<usize, Saved>,
    serialized: Vec<(Vec<u8>, Saved)>,
    freed_instances: Vec<Fmi2Component>,
    freed_states: Vec<Fmi2FmuState>,
    foreign: Vec<u64>,
    tally: Tally,
    real_vrs: Vec<u32>,
    integer_vrs: Vec<u32>,
    boolean_vrs: Vec<u32>,
}

/// What the oracle expects of a call: a status, and the instance state afterwards.
#[derive(Debug)]
enum Expect {
    Ok,
    /// fmi2Error and the instance moves to the Error state.
    Error,
    /// fmi2Error with the state kept (unsupported function, logging argument errors).
    ErrorKeepState,
    /// The call runs the controller: Ok, or fmi2Error into the Error state.
    ModelDependent,
}

const FUNCTIONS: usize = 34;

impl Fuzzer {
    fn new(seed: u64) -> Self {
        let table = M::variables();
        let of = |base: BaseType| -> Vec<u32> {
            (0..table.variables().len() as u32)
                .filter(|&vr| table.get(vr).is_some_and(|v| v.base_type() == base))
                .collect()
        };
        let mut foreign = vec![0xA5A5_A5A5_A5A5_A5A5u64; 256];
        foreign[0] = 0x5254_5343_464d_5549;
        Fuzzer {
            rng: Rng(seed),
            strict: false,
            target: None,
            table,
            guid: CString::new(M::info().guid.clone()).expect("GUID without NUL"),
            instances: Vec::new(),
            states: BTreeMap::new(),
            serialized: Vec::new(),
            freed_instances: Vec::new(),
            freed_states: Vec::new(),
            foreign,
            tally: Tally::default(),
            real_vrs: of(BaseType::Real),
            integer_vrs: of(BaseType::Integer),
            boolean_vrs: of(BaseType::Boolean),
        }
    }

    /// A live instance (index), or a foreign/freed/NULL handle (None) for the call.
    fn component(&mut self) -> (Option<usize>, Fmi2Component) {
        if let Some(k) = self.target {
            return (Some(k), self.instances[k].c);
        }
        if !self.instances.is_empty() && !self.rng.chance(6) {
            let i = self.rng.below(self.instances.len());
            return (Some(i), self.instances[i].c);
        }
        let c = match self.rng.below(3) {
            0 => null_mut(),
            1 => self.foreign.as_mut_ptr().cast(),
            _ => match self.freed_instances.len() {
                0 => null_mut(),
                n => self.freed_instances[self.rng.below(n)],
            },
        };
        // The allocator may have reused a freed address for a live instance.
        if let Some(i) = self.instances.iter().position(|inst| inst.c == c) {
            return (Some(i), c);
        }
        (None, c)
    }

    /// An FMU-state handle: mostly live, sometimes freed, foreign or NULL.
    fn state_handle(&mut self) -> Fmi2FmuState {
        if !self.states.is_empty() && self.rng.chance(80) {
            let keys: Vec<usize> = self.states.keys().copied().collect();
            return *self.rng.pick(&keys) as Fmi2FmuState;
        }
        match self.rng.below(3) {
            0 => null_mut(),
            1 => self.foreign.as_mut_ptr().wrapping_add(8).cast(),
            _ => match self.freed_states.len() {
                0 => null_mut(),
                n => self.freed_states[self.rng.below(n)],
            },
        }
    }

    /// A value-reference array of `base`: valid ones, sometimes an unknown or a
    /// wrong-type reference; `bad` says whether the oracle must expect a rejection.
    fn vrs(&mut self, base: BaseType) -> (Vec<u32>, bool) {
        let own = match base {
            BaseType::Real => &self.real_vrs,
            BaseType::Integer => &self.integer_vrs,
            BaseType::Boolean => &self.boolean_vrs,
        };
        let n = self.rng.below(7);
        let mut vrs: Vec<u32> = (0..n)
            .map(|_| own[(self.rng.next() % own.len() as u64) as usize])
            .collect();
        let mut bad = false;
        if n > 0 && self.fault(10) {
            let k = self.rng.below(n);
            vrs[k] = if self.rng.chance(50) {
                self.table.variables().len() as u32 + (self.rng.next() % 1000) as u32
            } else {
                let other = (0..self.table.variables().len() as u32)
                    .filter(|&vr| self.table.get(vr).is_some_and(|v| v.base_type() != base))
                    .collect::<Vec<_>>();
                *self.rng.pick(&other)
            };
            bad = true;
        }
        (vrs, bad)
    }

    fn expect_status(&self, expect: &Expect, status: Fmi2Status, what: &str) {
        let good = match expect {
            Expect::Ok => status == Fmi2Status::Ok,
            Expect::Error | Expect::ErrorKeepState => status == Fmi2Status::Error,
            Expect::ModelDependent => matches!(status, Fmi2Status::Ok | Fmi2Status::Error),
        };
        assert!(
            good,
            "call {}: {what}: expected {expect:?}, got {status:?}",
            self.tally.calls
        );
    }

    /// Records the outcome on instance `i` (None: a non-live handle, always fmi2Error).
    fn settle(&mut self, i: Option<usize>, expect: Expect, status: Fmi2Status, what: &'static str) {
        self.tally.calls += 1;
        *self.tally.by_function.entry(what).or_default() += 1;
        let expect = if i.is_none() {
            Expect::ErrorKeepState
        } else {
            expect
        };
        self.expect_status(&expect, status, what);
        if status == Fmi2Status::Ok {
            self.tally.ok += 1;
        }
        if let Some(i) = i {
            match (expect, status) {
                (Expect::Error, _) => self.instances[i].state = State::Error,
                (Expect::ModelDependent, Fmi2Status::Error) => {
                    self.tally.model_errors += 1;
                    self.instances[i].state = State::Error;
                }
                _ => {}
            }
        }
    }

    /// A fault injection with probability `percent` (never in a guided call).
    fn fault(&mut self, percent: u64) -> bool {
        !self.strict && self.rng.chance(percent)
    }

    /// A call with valid arguments that moves a random live instance along the
    /// standard's sequence (so that stepping is reached often), checked like any other.
    fn guided(&mut self) {
        let k = self.rng.below(self.instances.len());
        self.strict = true;
        self.target = Some(k);
        let roll = self.rng.below(10);
        match self.instances[k].state {
            State::Instantiated if roll < 4 => self.setup_experiment(),
            State::Instantiated => self.transition(0),
            State::Initialization if roll < 5 => self.set_values(BaseType::Real),
            State::Initialization => self.transition(1),
            State::StepComplete if roll < 7 => self.do_step(),
            State::StepComplete if roll < 9 => self.set_values(BaseType::Real),
            State::StepComplete => self.get_values(BaseType::Real),
            State::Terminated | State::Error => self.reset(),
        }
        self.strict = false;
        self.target = None;
    }

    fn state_of(&self, i: Option<usize>) -> State {
        i.map_or(State::Error, |i| self.instances[i].state)
    }

    /// An expectation from legality alone: Ok if legal (and `valid`), else Error.
    fn by_legality(&self, i: Option<usize>, kind: Kind, valid: bool) -> Expect {
        if legal(kind, self.state_of(i)) && valid {
            Expect::Ok
        } else {
            Expect::Error
        }
    }

    fn real_value(&mut self, vr: u32) -> (f64, bool) {
        let Some(fmu::variable::VariableKind::Real { min, max, .. }) =
            self.table.get(vr).map(|v| v.kind.clone())
        else {
            return (0.0, true);
        };
        match self.rng.below(12) + if self.strict { 5 } else { 0 } {
            0 => (f64::NAN, false),
            1 => (f64::INFINITY, false),
            2 => (f64::NEG_INFINITY, false),
            3 if max.is_some() => (max.unwrap_or(0.0) + 1.0 + self.rng.unit(), false),
            4 if min.is_some() => (min.unwrap_or(0.0) - 1.0 - self.rng.unit(), false),
            _ => {
                let lo = min.unwrap_or(-2.0).max(-2.0);
                let hi = max.unwrap_or(2.0).min(2.0);
                (lo + (hi - lo) * self.rng.unit(), true)
            }
        }
    }

    fn integer_value(&mut self, vr: u32) -> (i32, bool) {
        let Some(fmu::variable::VariableKind::Integer { min, max, .. }) =
            self.table.get(vr).map(|v| v.kind.clone())
        else {
            return (0, true);
        };
        let value = match self.rng.below(4) + usize::from(self.strict) {
            0 => self.rng.next() as i32,
            _ => {
                let lo = min.unwrap_or(-3);
                let hi = max.unwrap_or(3);
                lo + (self.rng.next() % (hi - lo + 1).max(1) as u64) as i32
            }
        };
        let valid = min.is_none_or(|m| value >= m) && max.is_none_or(|m| value <= m);
        (value, valid)
    }

    fn settable_now(&self, vr: u32, state: State) -> bool {
        self.table
            .get(vr)
            .is_some_and(|v| settable(v.causality, v.variability, v.effective_initial(), state))
    }

    fn instantiate(&mut self) {
        let case = self.rng.below(10);
        let name = CString::new(format!("fuzz{}", self.tally.calls)).expect("name");
        let wrong_guid = c"{00000000-0000-0000-0000-000000000000}";
        let with_logger = case != 1;
        let functions = callbacks(with_logger);
        let (name_ptr, fmu_type, guid_ptr, functions_ptr): (
            *const c_char,
            _,
            *const c_char,
            *const _,
        ) = match case {
            0 => (
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                null(),
            ),
            2 => (null(), FMI2_CO_SIMULATION, self.guid.as_ptr(), &functions),
            3 => (
                c"".as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                &functions,
            ),
            4 => (
                name.as_ptr(),
                FMI2_MODEL_EXCHANGE,
                self.guid.as_ptr(),
                &functions,
            ),
            5 => (
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                wrong_guid.as_ptr(),
                &functions,
            ),
            6 => (name.as_ptr(), FMI2_CO_SIMULATION, null(), &functions),
            _ => (
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                self.guid.as_ptr(),
                &functions,
            ),
        };
        let valid = !matches!(case, 0..=6);
        let resources = if self.rng.chance(50) {
            c"file:///tmp/resources/".as_ptr()
        } else {
            c"not a URI".as_ptr()
        };
        // SAFETY: every pointer is NULL or valid; the callbacks are copied by the layer.
        let c = unsafe {
            ep::instantiate::<M>(
                name_ptr,
                fmu_type,
                guid_ptr,
                resources,
                functions_ptr,
                FMI2_FALSE,
                Fmi2Boolean::from(self.rng.chance(20)),
            )
        };
        self.tally.calls += 1;
        *self.tally.by_function.entry("fmi2Instantiate").or_default() += 1;
        assert_eq!(!c.is_null(), valid, "fmi2Instantiate case {case}");
        if valid {
            self.instances.push(Instance {
                c,
                state: State::Instantiated,
                time: 0.0,
                stop: None,
            });
        }
    }

    fn free_instance(&mut self) {
        let (i, c) = self.component();
        ep::free_instance::<M>(c);
        self.tally.calls += 1;
        *self
            .tally
            .by_function
            .entry("fmi2FreeInstance")
            .or_default() += 1;
        if let Some(i) = i {
            self.instances.swap_remove(i);
            self.freed_instances.push(c);
        }
    }

    fn get_values(&mut self, base: BaseType) {
        let (i, c) = self.component();
        let (vrs, bad) = self.vrs(base);
        let null_array = !vrs.is_empty() && self.fault(5);
        let state = self.state_of(i);
        let expect = if null_array || bad || !legal(Kind::Get, state) {
            Expect::Error
        } else if vrs.is_empty() || state == State::Error {
            Expect::Ok
        } else {
            Expect::ModelDependent
        };
        let n = vrs.len();
        let vr_ptr = if null_array && self.rng.chance(50) {
            null()
        } else {
            vrs.as_ptr()
        };
        let (status, what) = match base {
            BaseType::Real => {
                let mut out = vec![0.0; n];
                let out_ptr = if null_array && vr_ptr == vrs.as_ptr() {
                    null_mut()
                } else {
                    out.as_mut_ptr()
                };
                // SAFETY: arrays valid for n elements, or NULL.
                (
                    unsafe { ep::get_real::<M>(c, vr_ptr, n, out_ptr) },
                    "fmi2GetReal",
                )
            }
            BaseType::Integer => {
                let mut out = vec![0; n];
                let out_ptr = if null_array && vr_ptr == vrs.as_ptr() {
                    null_mut()
                } else {
                    out.as_mut_ptr()
                };
                // SAFETY: as above.
                (
                    unsafe { ep::get_integer::<M>(c, vr_ptr, n, out_ptr) },
                    "fmi2GetInteger",
                )
            }
            BaseType::Boolean => {
                let mut out = vec![0; n];
                let out_ptr = if null_array && vr_ptr == vrs.as_ptr() {
                    null_mut()
                } else {
                    out.as_mut_ptr()
                };
                // SAFETY: as above.
                (
                    unsafe { ep::get_boolean::<M>(c, vr_ptr, n, out_ptr) },
                    "fmi2GetBoolean",
                )
            }
        };
        self.settle(i, expect, status, what);
    }

    fn set_values(&mut self, base: BaseType) {
        let (i, c) = self.component();
        let (mut vrs, bad) = self.vrs(base);
        let state = self.state_of(i);
        if self.strict {
            vrs.retain(|&vr| self.settable_now(vr, state));
        }
        let null_array = !vrs.is_empty() && self.fault(5);
        let mut valid = !bad && !null_array && legal(Kind::Set, state);
        if valid {
            valid = vrs.iter().all(|&vr| self.settable_now(vr, state));
        }
        let n = vrs.len();
        let status = match base {
            BaseType::Real => {
                let mut values = Vec::with_capacity(n);
                for &vr in &vrs {
                    let (v, ok) = self.real_value(vr);
                    valid &= ok;
                    values.push(v);
                }
                let ptr = if null_array { null() } else { values.as_ptr() };
                // SAFETY: arrays valid for n elements, or NULL.
                unsafe { ep::set_real::<M>(c, vrs.as_ptr(), n, ptr) }
            }
            BaseType::Integer => {
                let mut values = Vec::with_capacity(n);
                for &vr in &vrs {
                    let (v, ok) = self.integer_value(vr);
                    valid &= ok;
                    values.push(v);
                }
                let ptr = if null_array { null() } else { values.as_ptr() };
                // SAFETY: as above.
                unsafe { ep::set_integer::<M>(c, vrs.as_ptr(), n, ptr) }
            }
            BaseType::Boolean => {
                let values: Vec<Fmi2Boolean> = (0..n).map(|_| self.rng.next() as i32 % 3).collect();
                let ptr = if null_array { null() } else { values.as_ptr() };
                // SAFETY: as above.
                unsafe { ep::set_boolean::<M>(c, vrs.as_ptr(), n, ptr) }
            }
        };
        let what = match base {
            BaseType::Real => "fmi2SetReal",
            BaseType::Integer => "fmi2SetInteger",
            BaseType::Boolean => "fmi2SetBoolean",
        };
        // An empty set in a legal state is Ok; in an illegal one, Error.
        let expect = if valid || (n == 0 && legal(Kind::Set, state)) {
            Expect::Ok
        } else {
            Expect::Error
        };
        self.settle(i, expect, status, what);
    }

    fn string_call(&mut self, set: bool) {
        let (i, c) = self.component();
        let n = self.rng.below(3);
        let vrs: Vec<u32> = (0..n).map(|_| self.rng.next() as u32).collect();
        let state = self.state_of(i);
        let kind = if set { Kind::Set } else { Kind::Get };
        let expect = if legal(kind, state) && n == 0 {
            Expect::Ok
        } else {
            Expect::Error
        };
        let status = if set {
            let values: Vec<Fmi2String> = (0..n).map(|_| c"x".as_ptr()).collect();
            // SAFETY: arrays valid for n elements.
            unsafe { ep::set_string::<M>(c, vrs.as_ptr(), n, values.as_ptr()) }
        } else {
            let mut values: Vec<Fmi2String> = vec![null(); n];
            // SAFETY: as above.
            unsafe { ep::get_string::<M>(c, vrs.as_ptr(), n, values.as_mut_ptr()) }
        };
        self.settle(
            i,
            expect,
            status,
            if set {
                "fmi2SetString"
            } else {
                "fmi2GetString"
            },
        );
    }

    fn setup_experiment(&mut self) {
        let (i, c) = self.component();
        let start = match self.rng.below(8) + if self.strict { 2 } else { 0 } {
            0 => f64::NAN,
            1 => f64::INFINITY,
            _ => (self.rng.below(3) as f64) * 0.5,
        };
        let stop_defined = self.fault(30);
        let stop = match self.rng.below(6) {
            0 => start - 1.0,
            1 => f64::NAN,
            _ => start + 0.01 + self.rng.unit(),
        };
        let valid = start.is_finite() && (!stop_defined || (stop.is_finite() && stop >= start));
        let expect = self.by_legality(i, Kind::Setup, valid);
        let status = ep::setup_experiment::<M>(
            c,
            FMI2_FALSE,
            0.0,
            start,
            Fmi2Boolean::from(stop_defined),
            stop,
        );
        if let (Some(k), Expect::Ok) = (i, &expect) {
            self.instances[k].time = start;
            self.instances[k].stop = stop_defined.then_some(stop);
        }
        self.settle(i, expect, status, "fmi2SetupExperiment");
    }

    fn transition(&mut self, which: usize) {
        let (i, c) = self.component();
        let (kind, next, function) = match which {
            0 => (
                Kind::EnterInit,
                State::Initialization,
                "fmi2EnterInitializationMode",
            ),
            1 => (
                Kind::ExitInit,
                State::StepComplete,
                "fmi2ExitInitializationMode",
            ),
            _ => (Kind::Terminate, State::Terminated, "fmi2Terminate"),
        };
        let legal_now = legal(kind, self.state_of(i));
        let expect = match (legal_now, which) {
            (false, _) => Expect::Error,
            (true, 1) => Expect::ModelDependent,
            _ => Expect::Ok,
        };
        let status = match which {
            0 => ep::enter_initialization_mode::<M>(c),
            1 => ep::exit_initialization_mode::<M>(c),
            _ => ep::terminate::<M>(c),
        };
        let moved = legal_now && status == Fmi2Status::Ok;
        self.settle(i, expect, status, function);
        if let (Some(k), true) = (i, moved) {
            self.instances[k].state = next;
        }
    }

    fn reset(&mut self) {
        let (i, c) = self.component();
        let status = ep::reset::<M>(c);
        self.settle(i, Expect::Ok, status, "fmi2Reset");
        if let Some(k) = i {
            self.instances[k] = Instance {
                c,
                state: State::Instantiated,
                time: 0.0,
                stop: None,
            };
        }
    }

    fn do_step(&mut self) {
        let (i, c) = self.component();
        let (time, stop) = i.map_or((0.0, None), |k| {
            (self.instances[k].time, self.instances[k].stop)
        });
        let step = match self.rng.below(12) + if self.strict { 4 } else { 0 } {
            0 => 0.0,
            1 => -1e-3,
            2 => f64::NAN,
            3 => f64::INFINITY,
            _ => 1e-3,
        };
        let current = match self.rng.below(10) + if self.strict { 2 } else { 0 } {
            0 => time + 0.5,
            1 => f64::NAN,
            _ => time,
        };
        let tolerance = 1e-9 * time.abs().max(1.0);
        let valid = step > 0.0
            && step.is_finite()
            && current.is_finite()
            && (current - time).abs() <= tolerance
            && stop.is_none_or(|s| current + step <= s + tolerance);
        let expect = match (legal(Kind::DoStep, self.state_of(i)), valid) {
            (true, true) => Expect::ModelDependent,
            _ => Expect::Error,
        };
        let status = ep::do_step::<M>(c, current, step, FMI2_TRUE);
        let stepped = matches!(expect, Expect::ModelDependent) && status == Fmi2Status::Ok;
        self.settle(i, expect, status, "fmi2DoStep");
        if let (Some(k), true) = (i, stepped) {
            self.instances[k].time = current + step;
            self.tally.successful_steps += 1;
        }
    }

    fn get_fmu_state(&mut self) {
        let (i, c) = self.component();
        let mut slot: Fmi2FmuState = if self.rng.chance(30) {
            self.state_handle()
        } else {
            null_mut()
        };
        let null_slot = self.rng.chance(5);
        let slot_ptr: *mut Fmi2FmuState = if null_slot { null_mut() } else { &mut slot };
        let expect = if null_slot { Expect::Error } else { Expect::Ok };
        let before = slot;
        // SAFETY: `slot_ptr` is NULL or points to a local.
        let status = unsafe { ep::get_fmu_state::<M>(c, slot_ptr) };
        let saved = i.map(|k| {
            let inst = &self.instances[k];
            Saved {
                state: inst.state,
                time: inst.time,
                stop: inst.stop,
            }
        });
        self.settle(i, expect, status, "fmi2GetFMUstate");
        if let (Some(saved), Fmi2Status::Ok) = (saved, status) {
            let reused = self.states.contains_key(&(before as usize));
            if reused {
                assert_eq!(slot, before, "a live state must be reused in place");
            }
            assert!(!slot.is_null());
            self.states.insert(slot as usize, saved);
        }
    }

    fn set_fmu_state(&mut self) {
        let (i, c) = self.component();
        let handle = self.state_handle();
        let saved = self.states.get(&(handle as usize)).copied();
        let expect = if saved.is_some() {
            Expect::Ok
        } else {
            Expect::Error
        };
        let status = ep::set_fmu_state::<M>(c, handle);
        self.settle(i, expect, status, "fmi2SetFMUstate");
        if let (Some(k), Some(saved), Fmi2Status::Ok) = (i, saved, status) {
            let inst = &mut self.instances[k];
            inst.state = saved.state;
            inst.time = saved.time;
            inst.stop = saved.stop;
        }
    }

    fn free_fmu_state(&mut self) {
        let (i, c) = self.component();
        let mut slot = if self.rng.chance(10) {
            null_mut()
        } else {
            self.state_handle()
        };
        let null_slot = self.rng.chance(5);
        let live = self.states.contains_key(&(slot as usize));
        let expect = if null_slot || (!slot.is_null() && !live) {
            Expect::Error
        } else {
            Expect::Ok
        };
        let before = slot;
        let slot_ptr: *mut Fmi2FmuState = if null_slot { null_mut() } else { &mut slot };
        // SAFETY: `slot_ptr` is NULL or points to a local.
        let status = unsafe { ep::free_fmu_state::<M>(c, slot_ptr) };
        self.settle(i, expect, status, "fmi2FreeFMUstate");
        if i.is_some() && status == Fmi2Status::Ok && live {
            assert!(
                slot.is_null(),
                "fmi2FreeFMUstate must set the state to NULL"
            );
            self.states.remove(&(before as usize));
            self.freed_states.push(before);
        }
    }

    fn serialize(&mut self) {
        let (i, c) = self.component();
        let handle = self.state_handle();
        let saved = self.states.get(&(handle as usize)).copied();
        let mut size = 0usize;
        let null_size = self.rng.chance(5);
        let size_ptr: *mut usize = if null_size { null_mut() } else { &mut size };
        // SAFETY: `size_ptr` is NULL or points to a local.
        let status = unsafe { ep::serialized_fmu_state_size::<M>(c, handle, size_ptr) };
        let expect = if saved.is_some() && !null_size {
            Expect::Ok
        } else {
            Expect::Error
        };
        self.settle(i, expect, status, "fmi2SerializedFMUstateSize");
        let (Some(k), Some(saved)) = (i, saved) else {
            return;
        };
        let _ = k;
        let needed = if status == Fmi2Status::Ok { size } else { 64 };
        let (capacity, null_buffer) = match self.rng.below(8) {
            0 => (needed.saturating_sub(1), false),
            1 => (needed, true),
            _ => (needed + self.rng.below(3), false),
        };
        let mut buffer = vec![0u8; capacity];
        let buffer_ptr: *mut Fmi2Byte = if null_buffer {
            null_mut()
        } else {
            buffer.as_mut_ptr().cast()
        };
        let ok = status == Fmi2Status::Ok && capacity >= needed && !null_buffer;
        // A failed size query moved the instance to Error, which the serialization keeps.
        let c_now = self.instances.get(k).map_or(c, |inst| inst.c);
        // SAFETY: `buffer_ptr` is NULL or valid for `capacity` bytes.
        let status = unsafe { ep::serialize_fmu_state::<M>(c_now, handle, buffer_ptr, capacity) };
        self.settle(
            Some(k),
            if ok { Expect::Ok } else { Expect::Error },
            status,
            "fmi2SerializeFMUstate",
        );
        if status == Fmi2Status::Ok {
            buffer.truncate(needed);
            if self.serialized.len() < 16 {
                self.serialized.push((buffer, saved));
            } else {
                let slot = self.rng.below(16);
                self.serialized[slot] = (buffer, saved);
            }
        }
    }

    fn deserialize(&mut self) {
        let (i, c) = self.component();
        if self.serialized.is_empty() {
            let status = ep::get_directional_derivative::<M>(c);
            self.settle(
                i,
                Expect::ErrorKeepState,
                status,
                "fmi2GetDirectionalDerivative",
            );
            return;
        }
        let (mut bytes, saved) = self.rng.pick(&self.serialized).clone();
        let corruption = self.rng.below(6);
        match corruption {
            0 => bytes[self.rng.below(8)] ^= 0x5A,
            1 => bytes.truncate(self.rng.below(bytes.len())),
            _ => {}
        }
        let valid_bytes = corruption > 1;
        let mut slot: Fmi2FmuState = if self.rng.chance(30) {
            self.state_handle()
        } else {
            null_mut()
        };
        let null_slot = self.rng.chance(5);
        let before = slot;
        let slot_ptr: *mut Fmi2FmuState = if null_slot { null_mut() } else { &mut slot };
        let expect = if valid_bytes && !null_slot {
            Expect::Ok
        } else {
            Expect::Error
        };
        // SAFETY: `bytes` is valid for its length; `slot_ptr` is NULL or a local.
        let status = unsafe {
            ep::deserialize_fmu_state::<M>(c, bytes.as_ptr().cast(), bytes.len(), slot_ptr)
        };
        self.settle(i, expect, status, "fmi2DeSerializeFMUstate");
        if i.is_some() && status == Fmi2Status::Ok {
            if self.states.contains_key(&(before as usize)) {
                assert_eq!(slot, before, "a live state must be reused in place");
            }
            self.states.insert(slot as usize, saved);
        }
    }

    fn status_call(&mut self, which: usize) {
        let (i, c) = self.component();
        let state = self.state_of(i);
        match which {
            0 => {
                let kind = if self.rng.chance(85) {
                    FMI2_LAST_SUCCESSFUL_TIME
                } else {
                    FMI2_DO_STEP_STATUS
                };
                let null_value = self.rng.chance(5);
                let mut value = f64::NAN;
                let ptr: *mut f64 = if null_value { null_mut() } else { &mut value };
                let expect = if kind != FMI2_LAST_SUCCESSFUL_TIME || null_value {
                    Expect::ErrorKeepState
                } else if legal(Kind::Status, state) {
                    Expect::Ok
                } else {
                    Expect::Error
                };
                // SAFETY: `ptr` is NULL or a local.
                let status = unsafe { ep::get_real_status::<M>(c, kind, ptr) };
                if let (Some(k), Fmi2Status::Ok) = (i, status) {
                    assert_eq!(value, self.instances[k].time, "fmi2LastSuccessfulTime");
                }
                self.settle(i, expect, status, "fmi2GetRealStatus");
            }
            1 => {
                let kind = if self.rng.chance(85) {
                    FMI2_TERMINATED
                } else {
                    FMI2_PENDING_STATUS
                };
                let null_value = self.rng.chance(5);
                let mut value = -1;
                let ptr: *mut Fmi2Boolean = if null_value { null_mut() } else { &mut value };
                let expect = if kind != FMI2_TERMINATED || null_value {
                    Expect::ErrorKeepState
                } else if legal(Kind::Status, state) {
                    Expect::Ok
                } else {
                    Expect::Error
                };
                // SAFETY: `ptr` is NULL or a local.
                let status = unsafe { ep::get_boolean_status::<M>(c, kind, ptr) };
                if status == Fmi2Status::Ok {
                    assert_eq!(value, FMI2_FALSE);
                }
                self.settle(i, expect, status, "fmi2GetBooleanStatus");
            }
            2 => {
                let mut value = Fmi2Status::Ok;
                let status = ep::get_status::<M>(c, FMI2_DO_STEP_STATUS, &mut value);
                self.settle(i, Expect::ErrorKeepState, status, "fmi2GetStatus");
            }
            3 => {
                let mut value = 0;
                let status = ep::get_integer_status::<M>(c, FMI2_DO_STEP_STATUS, &mut value);
                self.settle(i, Expect::ErrorKeepState, status, "fmi2GetIntegerStatus");
            }
            _ => {
                let mut value: Fmi2String = null();
                let status = ep::get_string_status::<M>(c, FMI2_PENDING_STATUS, &mut value);
                self.settle(i, Expect::ErrorKeepState, status, "fmi2GetStringStatus");
            }
        }
    }

    fn unsupported(&mut self, which: usize) {
        let (i, c) = self.component();
        let (status, what) = match which {
            0 => (
                ep::get_directional_derivative::<M>(c),
                "fmi2GetDirectionalDerivative",
            ),
            1 => (
                ep::set_real_input_derivatives::<M>(c),
                "fmi2SetRealInputDerivatives",
            ),
            2 => (
                ep::get_real_output_derivatives::<M>(c),
                "fmi2GetRealOutputDerivatives",
            ),
            _ => (ep::cancel_step::<M>(c), "fmi2CancelStep"),
        };
        self.settle(i, Expect::ErrorKeepState, status, what);
    }

    fn debug_logging(&mut self) {
        let (i, c) = self.component();
        let names = [
            c"logStatusError".as_ptr(),
            c"logFmiCalls".as_ptr(),
            c"logEvents".as_ptr(),
            c"noSuchCategory".as_ptr(),
            null(),
        ];
        let n = self.rng.below(3);
        let chosen: Vec<Fmi2String> = (0..n).map(|_| *self.rng.pick(&names)).collect();
        let null_array = n > 0 && self.rng.chance(10);
        let all_known = chosen.iter().all(|&p| !p.is_null() && p != names[3]);
        let expect = if n == 0 || (!null_array && all_known) {
            Expect::Ok
        } else {
            Expect::ErrorKeepState
        };
        let ptr = if null_array { null() } else { chosen.as_ptr() };
        // Keep logging mostly off: the messages are counted, not stored.
        let on = Fmi2Boolean::from(self.rng.chance(20));
        // SAFETY: `ptr` is NULL or valid for n NUL-terminated (or NULL) strings.
        let status = unsafe { ep::set_debug_logging::<M>(c, on, n, ptr) };
        self.settle(i, expect, status, "fmi2SetDebugLogging");
    }

    fn version_calls(&mut self) {
        // SAFETY: both return pointers to static NUL-terminated strings.
        let (platform, version) = unsafe {
            (
                std::ffi::CStr::from_ptr(ep::get_types_platform()),
                std::ffi::CStr::from_ptr(ep::get_version()),
            )
        };
        assert_eq!(
            (platform.to_bytes(), version.to_bytes()),
            (&b"default"[..], &b"2.0"[..])
        );
        for what in ["fmi2GetTypesPlatform", "fmi2GetVersion"] {
            self.tally.calls += 1;
            *self.tally.by_function.entry(what).or_default() += 1;
        }
    }

    /// One random call; instance creation is favoured while few instances live.
    fn step(&mut self) {
        if !self.instances.is_empty() && self.rng.chance(45) {
            return self.guided();
        }
        if self.instances.len() < 2 && self.rng.chance(30) {
            return self.instantiate();
        }
        // Weighted so the sequences reach initialization and stepping often.
        match self.rng.below(100) {
            0..=1 => self.instantiate(),
            2 => self.free_instance(),
            3..=6 => self.setup_experiment(),
            7..=12 => self.transition(0),
            13..=20 => self.transition(1),
            21..=22 => self.transition(2),
            23..=24 => self.reset(),
            25..=42 => self.do_step(),
            43..=50 => {
                let base = *self.rng.pick(&[
                    BaseType::Real,
                    BaseType::Real,
                    BaseType::Integer,
                    BaseType::Boolean,
                ]);
                self.get_values(base)
            }
            51..=62 => {
                let base = *self.rng.pick(&[
                    BaseType::Real,
                    BaseType::Real,
                    BaseType::Integer,
                    BaseType::Boolean,
                ]);
                self.set_values(base)
            }
            63..=64 => {
                let set = self.rng.chance(50);
                self.string_call(set)
            }
            65..=68 => self.get_fmu_state(),
            69..=71 => self.set_fmu_state(),
            72..=74 => self.free_fmu_state(),
            75..=77 => self.serialize(),
            78..=80 => self.deserialize(),
            81..=88 => {
                let which = self.rng.below(5);
                self.status_call(which)
            }
            89..=93 => {
                let which = self.rng.below(4);
                self.unsupported(which)
            }
            94..=97 => self.debug_logging(),
            _ => self.version_calls(),
        }
    }

    fn free_everything(&mut self) {
        if self.instances.is_empty() && !self.states.is_empty() {
            // FMU states are freed through an instance: make one for that.
            let functions = callbacks(true);
            // SAFETY: valid strings and callbacks (copied by the layer).
            let c = unsafe {
                ep::instantiate::<M>(
                    c"cleanup".as_ptr(),
                    FMI2_CO_SIMULATION,
                    self.guid.as_ptr(),
                    null(),
                    &functions,
                    FMI2_FALSE,
                    FMI2_FALSE,
                )
            };
            assert!(!c.is_null());
            self.instances.push(Instance {
                c,
                state: State::Instantiated,
                time: 0.0,
                stop: None,
            });
        }
        let keys: Vec<usize> = self.states.keys().copied().collect();
        if let Some(first) = self.instances.first().map(|inst| inst.c) {
            for key in keys {
                let mut slot = key as Fmi2FmuState;
                // SAFETY: `slot` is a local holding a live state.
                let status = unsafe { ep::free_fmu_state::<M>(first, &mut slot) };
                assert_eq!(status, Fmi2Status::Ok);
            }
            self.states.clear();
        }
        for inst in self.instances.drain(..) {
            ep::free_instance::<M>(inst.c);
        }
    }
}

#[test]
fn random_calls_follow_the_fmi_state_machine_and_leak_nothing() {
    let calls: usize = std::env::var("FMI_FUZZ_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    // Warm-up: lazily built tables and the registry's root nodes stay allocated.
    let mut warm = Fuzzer::new(1);
    while warm.tally.calls < 5_000 {
        warm.step();
    }
    warm.free_everything();
    drop(warm);
    assert_eq!(
        ep::live_handles::<M>(),
        (0, 0),
        "handles outlived the warm-up"
    );
    let baseline = live_bytes();

    let mut fuzzer = Fuzzer::new(0x1405_2026);
    while fuzzer.tally.calls < calls {
        fuzzer.step();
    }
    fuzzer.free_everything();
    let tally = std::mem::take(&mut fuzzer.tally);
    drop(fuzzer);
    // Measured before anything is printed (the test harness captures output on the heap);
    // the tally's own heap is subtracted.
    let held = live_bytes() - baseline;
    let summary = format!(
        "{} calls ({} Ok, {} controller errors, {} successful steps, {} log messages) over {} functions: {:?}",
        tally.calls,
        tally.ok,
        tally.model_errors,
        tally.successful_steps,
        LOG_MESSAGES.load(Ordering::Relaxed),
        tally.by_function.len(),
        tally.by_function
    );
    let functions_called = tally.by_function.len();
    let least_called = tally.by_function.values().copied().min().unwrap_or(0);
    let (calls_made, ok, successful_steps, model_errors) = (
        tally.calls,
        tally.ok,
        tally.successful_steps,
        tally.model_errors,
    );
    let live_handles = ep::live_handles::<M>();
    let before = live_bytes();
    drop(tally);
    let leaked = held - (before - live_bytes());
    println!("{summary}");
    println!("leaked {leaked} bytes; live handles {live_handles:?}");
    fmu_conformance::figures::record_figures(
        "fmi fuzz",
        "arm7",
        &[
            ("calls", calls_made as f64),
            ("ok", ok as f64),
            ("successful_steps", successful_steps as f64),
            ("controller_errors", model_errors as f64),
            ("leaked_bytes", leaked as f64),
        ],
    );
    assert_eq!(
        functions_called, FUNCTIONS,
        "not every FMI function was called"
    );
    assert!(
        least_called >= 100,
        "a function was called only {least_called} times"
    );
    assert!(
        successful_steps >= 5_000,
        "only {successful_steps} steps succeeded"
    );
    assert!(
        model_errors * 20 < successful_steps,
        "{model_errors} controller errors"
    );
    assert_eq!(live_handles, (0, 0), "handles left in the registry");
    assert_eq!(leaked, 0, "{leaked} bytes leaked");
}
