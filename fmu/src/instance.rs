//! One FMU instance: the state machine, the variable values and the model, and the
//! behaviour of every FMI 2.0 Co-Simulation function on safe Rust arguments.

use crate::fmi2_types::Fmi2Status;
use crate::fmu_state_serialization::{deserialize_state, serialize_state, StateRef};
use crate::logger::{Logger, LOG_EVENTS, LOG_STATUS_WARNING};
use crate::model::FmuModel;
use crate::state_machine::{Call, MachineState};
pub use crate::variable::settable_in;
use crate::variable::{BaseType, ScalarVariable, SetRule, Values, VariableKind};
use std::path::PathBuf;

/// A value of one base type passed to `set_values`.
pub trait FmiValue: Copy {
    /// The base type.
    const BASE_TYPE: BaseType;
    /// Reads the value of `variable` from `values`.
    fn load(values: &Values, slot: usize) -> Self;
    /// Stores into `values`.
    fn store(self, values: &mut Values, slot: usize);
    /// Why `self` is not acceptable for `variable`, if it is not.
    fn rejection(self, variable: &ScalarVariable) -> Option<&'static str>;
    /// Whether `self` is acceptable under `rule` (the same answer as
    /// [`FmiValue::rejection`] on its variable, without the reason).
    fn accepted(self, rule: &SetRule) -> bool;
}

impl FmiValue for f64 {
    const BASE_TYPE: BaseType = BaseType::Real;
    fn load(values: &Values, slot: usize) -> Self {
        values.real.get(slot).copied().unwrap_or(f64::NAN)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(v) = values.real.get_mut(slot) {
            *v = self;
        }
    }
    fn rejection(self, variable: &ScalarVariable) -> Option<&'static str> {
        if !self.is_finite() {
            return Some("is not finite");
        }
        if let VariableKind::Real { min, max, .. } = variable.kind {
            if min.is_some_and(|m| self < m) {
                return Some("is below the minimum");
            }
            if max.is_some_and(|m| self > m) {
                return Some("is above the maximum");
            }
        }
        None
    }
    #[inline]
    fn accepted(self, rule: &SetRule) -> bool {
        // NaN fails both comparisons; ±∞ fails `is_finite`.
        self.is_finite() && self >= rule.min && self <= rule.max
    }
}

impl FmiValue for i32 {
    const BASE_TYPE: BaseType = BaseType::Integer;
    fn load(values: &Values, slot: usize) -> Self {
        values.integer.get(slot).copied().unwrap_or(0)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(v) = values.integer.get_mut(slot) {
            *v = self;
        }
    }
    fn rejection(self, variable: &ScalarVariable) -> Option<&'static str> {
        if let VariableKind::Integer { min, max, .. } = variable.kind {
            if min.is_some_and(|m| self < m) {
                return Some("is below the minimum");
            }
            if max.is_some_and(|m| self > m) {
                return Some("is above the maximum");
            }
        }
        None
    }
    #[inline]
    fn accepted(self, rule: &SetRule) -> bool {
        let value = f64::from(self);
        value >= rule.min && value <= rule.max
    }
}

impl FmiValue for bool {
    const BASE_TYPE: BaseType = BaseType::Boolean;
    fn load(values: &Values, slot: usize) -> Self {
        values.boolean.get(slot).copied().unwrap_or(false)
    }
    fn store(self, values: &mut Values, slot: usize) {
        if let Some(v) = values.boolean.get_mut(slot) {
            *v = self;
        }
    }
    fn rejection(self, _variable: &ScalarVariable) -> Option<&'static str> {
        None
    }
    #[inline]
    fn accepted(self, _rule: &SetRule) -> bool {
        true
    }
}

/// What `fmi2GetFMUstate` saves: everything needed to continue exactly from this point.
#[derive(Clone, Debug)]
pub struct SavedState<M: FmuModel> {
    time: f64,
    machine_state: MachineState,
    outputs_stale: bool,
    values: Values,
    model: M,
}

/// A live FMU instance (what an `fmi2Component` points to; entry points find it in the
/// registry of live instances, never by reading through the pointer).
pub struct Instance<M: FmuModel> {
    /// The importer's logger.
    pub logger: Logger,
    state: MachineState,
    model: M,
    values: Values,
    time: f64,
    stop_time: Option<f64>,
    outputs_stale: bool,
    resource_dir: Option<PathBuf>,
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with start values, in state Instantiated.
    pub fn new(logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        Instance {
            logger,
            state: MachineState::Instantiated,
            model: M::new(),
            values: M::variables().start_values(),
            time: 0.0,
            stop_time: None,
            outputs_stale: true,
            resource_dir,
        }
    }

    /// Current state-machine state.
    pub fn state(&self) -> MachineState {
        self.state
    }

    /// Current communication time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The resource directory from `fmuResourceLocation`, if one was given and valid.
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }

    /// Logs `message` as an error, moves to the Error state and returns `fmi2Error`.
    pub fn fail(&mut self, message: &str) -> Fmi2Status {
        self.logger.error(message);
        self.state = MachineState::Error;
        Fmi2Status::Error
    }

    /// Checks that `call` (named `function`) is legal now; logs and fails if not.
    pub fn check_state(&mut self, call: Call, function: &str) -> Result<(), Fmi2Status> {
        if self.state.allows(call) {
            Ok(())
        } else {
            let message = format!("{function} is not allowed in state {:?}", self.state);
            Err(self.fail(&message))
        }
    }

    fn transition(&mut self, to: MachineState) {
        if self.logger.is_enabled(LOG_EVENTS) {
            self.logger.log(
                LOG_EVENTS,
                Fmi2Status::Ok,
                &format!("{:?} -> {to:?}", self.state),
            );
        }
        self.state = to;
    }

    /// `fmi2SetupExperiment`: start time and optional stop time (tolerance is not used).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::SetupExperiment, "fmi2SetupExperiment") {
            return s;
        }
        if !start_time.is_finite() || stop_time.is_some_and(|t| t < start_time || !t.is_finite()) {
            return self.fail(&format!(
                "fmi2SetupExperiment: invalid times start={start_time} stop={stop_time:?}"
            ));
        }
        self.time = start_time;
        self.stop_time = stop_time;
        Fmi2Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Fmi2Status {
        if let Err(s) =
            self.check_state(Call::EnterInitializationMode, "fmi2EnterInitializationMode")
        {
            return s;
        }
        self.outputs_stale = true;
        self.transition(MachineState::InitializationMode);
        Fmi2Status::Ok
    }

    /// `fmi2ExitInitializationMode`: computes the initial unknowns and starts stepping.
    pub fn exit_initialization_mode(&mut self) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::ExitInitializationMode, "fmi2ExitInitializationMode")
        {
            return s;
        }
        if let Err(e) = self.model.initialize(&mut self.values) {
            return self.fail(&format!("initialization failed: {e}"));
        }
        self.outputs_stale = false;
        self.transition(MachineState::StepComplete);
        Fmi2Status::Ok
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::Terminate, "fmi2Terminate") {
            return s;
        }
        self.transition(MachineState::Terminated);
        Fmi2Status::Ok
    }

    /// `fmi2Reset`: back to Instantiated with every start value.
    pub fn reset(&mut self) -> Fmi2Status {
        self.model = M::new();
        self.values = M::variables().start_values();
        self.time = 0.0;
        self.stop_time = None;
        self.outputs_stale = true;
        self.transition(MachineState::Instantiated);
        Fmi2Status::Ok
    }

    fn refresh_outputs(&mut self) -> Result<(), Fmi2Status> {
        if !self.outputs_stale {
            return Ok(());
        }
        let result = match self.state {
            MachineState::InitializationMode => self.model.initialize(&mut self.values),
            // Terminated: a model that defers its outputs after a step computes them here.
            MachineState::StepComplete | MachineState::Terminated => {
                self.model.calculate_outputs(&mut self.values)
            }
            _ => return Ok(()),
        };
        match result {
            Ok(()) => {
                self.outputs_stale = false;
                Ok(())
            }
            Err(e) => Err(self.fail(&format!("computing outputs failed: {e}"))),
        }
    }

    /// `fmi2Get{Real,Integer,Boolean}`: `sink(i, value of vrs[i])` for every i.
    pub fn get_values<T: FmiValue>(
        &mut self,
        function: &str,
        vrs: &[u32],
        mut sink: impl FnMut(usize, T),
    ) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::GetValues, function) {
            return s;
        }
        if let Err(s) = self.refresh_outputs() {
            return s;
        }
        let table = M::variables();
        for (i, vr) in vrs.iter().enumerate() {
            match table.get(*vr) {
                Some(v) if v.base_type() == T::BASE_TYPE => sink(i, T::load(&self.values, v.slot)),
                Some(v) => {
                    return self.fail(&format!(
                        "{function}: value reference {vr} ({}) is not of type {:?}",
                        v.name,
                        T::BASE_TYPE
                    ))
                }
                None => return self.fail(&format!("{function}: unknown value reference {vr}")),
            }
        }
        Fmi2Status::Ok
    }

    /// `fmi2Set{Real,Integer,Boolean}`: all-or-nothing, after checking every reference,
    /// the state rules and finiteness/min/max of every value `source(i)` for `vrs[i]`.
    pub fn set_values<T: FmiValue>(
        &mut self,
        function: &str,
        vrs: &[u32],
        source: impl Fn(usize) -> T,
    ) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::SetValues, function) {
            return s;
        }
        let table = M::variables();
        // Every value against its packed rule first; only a refused one is looked at
        // again, in full, for the error message.
        let state = self.state.bit();
        for (i, &vr) in vrs.iter().enumerate() {
            let accepted = table.set_rule(vr).is_some_and(|rule| {
                rule.base_type == T::BASE_TYPE
                    && rule.settable_states & state != 0
                    && source(i).accepted(rule)
            });
            if !accepted {
                let message = self.set_refusal(function, vr, source(i));
                return self.fail(&message);
            }
        }
        for (i, &vr) in vrs.iter().enumerate() {
            if let Some(rule) = table.set_rule(vr) {
                source(i).store(&mut self.values, rule.slot);
            }
        }
        self.outputs_stale = true;
        Fmi2Status::Ok
    }

    /// Why `fmi2Set*` refuses `value` for `vr` (the first rule it breaks, in the order
    /// reference, type, state, value).
    #[cold]
    fn set_refusal<T: FmiValue>(&self, function: &str, vr: u32, value: T) -> String {
        let Some(v) = M::variables().get(vr) else {
            return format!("{function}: unknown value reference {vr}");
        };
        if v.base_type() != T::BASE_TYPE {
            return format!(
                "{function}: value reference {vr} ({}) is not of type {:?}",
                v.name,
                T::BASE_TYPE
            );
        }
        if !settable_in(v, self.state) {
            return format!(
                "{function}: {} ({:?}, {:?}) cannot be set in state {:?}",
                v.name, v.causality, v.variability, self.state
            );
        }
        match value.rejection(v) {
            Some(reason) => format!("{function}: value for {} {reason}", v.name),
            None => format!("{function}: value for {} refused", v.name),
        }
    }

    /// `fmi2DoStep` from `current` over `step` seconds.
    pub fn do_step(&mut self, current: f64, step: f64) -> Fmi2Status {
        if let Err(s) = self.check_state(Call::DoStep, "fmi2DoStep") {
            return s;
        }
        if step <= 0.0 || !step.is_finite() {
            return self.fail(&format!(
                "fmi2DoStep: communication step size {step} is not positive and finite"
            ));
        }
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > tolerance {
            return self.fail(&format!(
                "fmi2DoStep: communication point {current} differs from the FMU time {}",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time {
            if current + step > stop + tolerance {
                return self.fail(&format!(
                    "fmi2DoStep: step to {} passes the stop time {stop}",
                    current + step
                ));
            }
        }
        if let Err(s) = self.refresh_outputs() {
            return s;
        }
        match self.model.do_step(&mut self.values, current, step) {
            Ok(()) => {
                self.time = current + step;
                self.outputs_stale = self.model.outputs_deferred_after_step();
                Fmi2Status::Ok
            }
            Err(e) => {
                let message = format!("fmi2DoStep at t = {current}: {e}");
                self.fail(&message)
            }
        }
    }

    /// `fmi2GetRealStatus`: only `fmi2LastSuccessfulTime` is supported.
    pub fn last_successful_time(&mut self) -> Result<f64, Fmi2Status> {
        self.check_state(Call::GetStatus, "fmi2GetRealStatus")?;
        Ok(self.time)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: the FMU never requests termination.
    pub fn terminated_status(&mut self) -> Result<bool, Fmi2Status> {
        self.check_state(Call::GetStatus, "fmi2GetBooleanStatus")?;
        Ok(false)
    }

    /// Logs that `function` is not supported and returns `fmi2Error` (the state is kept).
    pub fn unsupported(&self, function: &str) -> Fmi2Status {
        self.logger
            .error(&format!("{function} is not supported by this FMU"));
        Fmi2Status::Error
    }

    /// Logs a warning.
    pub fn warn(&self, message: &str) {
        self.logger
            .log(LOG_STATUS_WARNING, Fmi2Status::Warning, message);
    }

    /// `fmi2GetFMUstate`: a copy of everything that determines the continuation.
    pub fn save_state(&self) -> SavedState<M> {
        SavedState {
            time: self.time,
            machine_state: self.state,
            outputs_stale: self.outputs_stale,
            values: self.values.clone(),
            model: self.model.clone(),
        }
    }

    /// `fmi2SetFMUstate`: continues exactly from `saved`.
    pub fn restore_state(&mut self, saved: &SavedState<M>) {
        self.time = saved.time;
        self.state = saved.machine_state;
        self.outputs_stale = saved.outputs_stale;
        self.values.clone_from(&saved.values);
        self.model = saved.model.clone();
    }

    /// `fmi2SerializeFMUstate`: the versioned byte form of `saved`
    /// ([`crate::fmu_state_serialization`]).
    pub fn serialize(saved: &SavedState<M>) -> Result<Vec<u8>, String> {
        let model = saved.model.state();
        let state = StateRef {
            time: saved.time,
            machine_state: saved.machine_state,
            outputs_stale: saved.outputs_stale,
            values: &saved.values,
            model: &model,
        };
        serialize_state(&M::info().guid, M::variables(), &state).map_err(|e| e.to_string())
    }

    /// `fmi2DeSerializeFMUstate`: parses bytes written by [`Instance::serialize`] into a
    /// new saved state, checking everything (this instance is not touched).
    pub fn deserialize(&self, bytes: &[u8]) -> Result<SavedState<M>, String> {
        let decoded = deserialize_state::<M::State>(&M::info().guid, M::variables(), bytes)
            .map_err(|e| e.to_string())?;
        let mut model = M::new();
        model
            .restore_state(decoded.model)
            .map_err(|e| format!("serialized FMU state: {e}"))?;
        Ok(SavedState {
            time: decoded.time,
            machine_state: decoded.machine_state,
            outputs_stale: decoded.outputs_stale,
            values: decoded.values,
            model,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_machine::MachineState;
    use crate::variable::{Attributes, Causality, Initial, Variability, VariableTable};

    /// The packed rule answers what the full variable answers, for every combination of
    /// causality, variability and initial, every state, and values inside, at and beyond
    /// the bounds.
    #[test]
    fn set_rules_agree_with_the_variables_they_are_derived_from() {
        let causalities = [
            Causality::Parameter,
            Causality::CalculatedParameter,
            Causality::Input,
            Causality::Output,
            Causality::Local,
        ];
        let variabilities = [
            Variability::Constant,
            Variability::Fixed,
            Variability::Tunable,
            Variability::Discrete,
            Variability::Continuous,
        ];
        let initials = [
            None,
            Some(Initial::Exact),
            Some(Initial::Approx),
            Some(Initial::Calculated),
        ];
        let mut table = VariableTable::new();
        for causality in causalities {
            for variability in variabilities {
                for initial in initials {
                    for (min, max) in [(None, None), (Some(-1.5), Some(2.0)), (Some(0.0), None)] {
                        let attributes = Attributes {
                            min,
                            max,
                            initial,
                            ..Attributes::default()
                        };
                        table.add_real("x", causality, variability, 0.0, &attributes);
                        let bounds = min.zip(max).map(|(a, b)| (a as i32, b as i32));
                        table.add_integer("n", causality, variability, 0, bounds, &attributes);
                        table.add_boolean("b", causality, variability, false, &attributes);
                    }
                }
            }
        }
        let reals = [
            0.0,
            -1.5,
            2.0,
            -1.5000001,
            2.0000001,
            1e300,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let integers = [0, -1, 2, -2, 3, i32::MIN, i32::MAX];
        let mut checked = 0;
        for (index, variable) in table.variables().iter().enumerate() {
            let vr = u32::try_from(index).expect("small table");
            let Some(rule) = table.set_rule(vr) else {
                panic!("no rule for {vr}");
            };
            assert_eq!(rule.slot, variable.slot);
            assert_eq!(rule.base_type, variable.base_type());
            for state in MachineState::ALL {
                assert_eq!(
                    rule.settable_states & state.bit() != 0,
                    settable_in(variable, state),
                    "{} ({:?}, {:?}, {:?}) in {state:?}",
                    variable.name,
                    variable.causality,
                    variable.variability,
                    variable.initial
                );
            }
            match variable.base_type() {
                BaseType::Real => {
                    for value in reals {
                        assert_eq!(value.accepted(rule), value.rejection(variable).is_none());
                        checked += 1;
                    }
                }
                BaseType::Integer => {
                    for value in integers {
                        assert_eq!(value.accepted(rule), value.rejection(variable).is_none());
                        checked += 1;
                    }
                }
                BaseType::Boolean => {
                    for value in [false, true] {
                        assert_eq!(value.accepted(rule), value.rejection(variable).is_none());
                        checked += 1;
                    }
                }
            }
        }
        assert!(table
            .set_rule(u32::try_from(table.variables().len()).expect("small"))
            .is_none());
        assert!(checked > 2000, "{checked} values checked");
    }
}
