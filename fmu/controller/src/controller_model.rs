//! The controller FMU model: `control::Controller` evaluated at communication points.
//!
//! Semantics (direct feedthrough): after the importer sets inputs or parameters, the
//! layer asks for the outputs and the model evaluates one control step at the current
//! time from the committed controller state (restored before every evaluation), so
//! τ(t) reflects q(t) without a step. `fmi2DoStep(t, h)` commits that evaluation (previous torque for the
//! rate limit, start posture and reference start) and advances to t + h; it evaluates
//! nothing more. The outputs at t + h are evaluated lazily, by the layer's next
//! `calculate_outputs` (at the next get, or at the next step if nobody asked), so a
//! set → get → step cycle costs one control step.
//!
//! FMU state (get/set and serialize/deserialize) is the model time fields plus the
//! committed `control::ControllerState` (previous torque, q₀, reference-motion start,
//! σ_min tracker), so a restored FMU continues bit for bit in every output.

use crate::config;
use crate::controller_variables::{start_params, ControllerVariables};
use crate::robot::{Model, DOF};
use crate::signal_mapping::{read_inputs, read_params, write_outputs};
use control::{ControlError, Controller, ControllerState, Outputs};
use fmu::{
    ControllerClock, FmuModel, LazyController, ModelError, ModelInfo, Values, VariableTable,
};
use std::cell::Cell;
use std::sync::LazyLock;

thread_local! {
    static LAW_EVALUATIONS: Cell<u64> = const { Cell::new(0) };
}

/// Control-law evaluations done on the calling thread so far (instrumentation for tests).
pub fn law_evaluations_on_this_thread() -> u64 {
    LAW_EVALUATIONS.with(Cell::get)
}

static VARIABLES: LazyLock<ControllerVariables> = LazyLock::new(ControllerVariables::new);

/// Communication step assumed for the first evaluation, before any `fmi2DoStep` [s].
pub const DEFAULT_STEP_SIZE: f64 = 0.001;

static INFO: LazyLock<ModelInfo> = LazyLock::new(|| ModelInfo {
    model_name: config::MODEL_IDENTIFIER.to_owned(),
    model_identifier: config::MODEL_IDENTIFIER.to_owned(),
    guid: config::GUID.to_owned(),
    description: format!(
        "Task-space controller of {} ({DOF} DOF, {}): six control laws (default operational-space \
         inverse dynamics), nullspace posture task, damped least squares, torque and rate limits",
        config::MODEL_NAME,
        config::MODEL_SOURCE
    ),
    generation_tool: format!("fmu-controller {}", env!("CARGO_PKG_VERSION")),
    default_step_size: DEFAULT_STEP_SIZE,
    default_stop_time: 1.0,
});

/// The variable layout of the controller (shared by every instance).
pub fn controller_variables() -> &'static ControllerVariables {
    &VARIABLES
}

/// Number of f64 values [`ControllerModel`] writes as its serialized state.
pub const SERIALIZED_STATE_LEN: usize = 3 + ControllerState::<DOF>::values_len();

/// The controller model of one FMU instance.
#[derive(Clone, Debug)]
pub struct ControllerModel {
    /// The controller of the last evaluation (its parameters, terms and state after it).
    controller: Controller<Model, DOF>,
    /// The controller state at the current communication point: what the last
    /// `fmi2DoStep` committed. Every evaluation starts from it.
    committed: ControllerState<DOF>,
    /// Outputs of the last evaluation.
    outputs: Outputs<DOF>,
    /// Communication time, last step and whether `controller` holds the evaluation of
    /// the current values at that time.
    clock: ControllerClock,
    /// The parameter values `controller` was configured from: an evaluation with the same
    /// values neither reads nor validates them again (they change rarely, inputs every step).
    configured_from: Option<ParameterValues>,
}

/// The stored values a parameter can live in: the Real parameter slots, and every Integer
/// and Boolean slot (a changed Integer or Boolean output only costs a re-read).
#[derive(Clone, Debug, PartialEq)]
struct ParameterValues {
    real: Vec<f64>,
    integer: Vec<i32>,
    boolean: Vec<bool>,
}

impl ParameterValues {
    /// Whether `values` holds exactly these parameter values.
    fn matches(&self, values: &Values) -> bool {
        values.real.get(parameter_real_slots()) == Some(&self.real[..])
            && values.integer == self.integer
            && values.boolean == self.boolean
    }

    /// Copies the parameter values out of `values` (no allocation once sized).
    fn store(cache: &mut Option<ParameterValues>, values: &Values) {
        let real = values.real.get(parameter_real_slots()).unwrap_or(&[]);
        match cache {
            Some(cached)
                if cached.real.len() == real.len()
                    && cached.integer.len() == values.integer.len()
                    && cached.boolean.len() == values.boolean.len() =>
            {
                cached.real.copy_from_slice(real);
                cached.integer.copy_from_slice(&values.integer);
                cached.boolean.copy_from_slice(&values.boolean);
            }
            _ => {
                *cache = Some(ParameterValues {
                    real: real.to_vec(),
                    integer: values.integer.clone(),
                    boolean: values.boolean.clone(),
                })
            }
        }
    }
}

/// The Real slots from the first to the last Real parameter of the table.
fn parameter_real_slots() -> std::ops::Range<usize> {
    static SLOTS: LazyLock<std::ops::Range<usize>> = LazyLock::new(|| {
        let slots = controller_variables()
            .table
            .variables()
            .iter()
            .filter(|v| {
                v.causality == fmu::Causality::Parameter && v.base_type() == fmu::BaseType::Real
            })
            .map(|v| v.slot);
        let (first, last) = slots.fold((usize::MAX, 0), |(lo, hi), s| (lo.min(s), hi.max(s)));
        if first > last {
            0..0
        } else {
            first..last + 1
        }
    });
    SLOTS.clone()
}

/// A control error as the layer's error type (allocates only on this error path).
fn model_error(error: ControlError) -> ModelError {
    match error {
        ControlError::InvalidParameter { name, reason } => ModelError::InvalidParameter {
            name: name.to_owned(),
            reason: reason.to_owned(),
        },
        other => ModelError::InvalidParameter {
            name: "controller".to_owned(),
            reason: other.to_string(),
        },
    }
}

/// A serialized state the model cannot use (allocates only on this error path).
fn corrupt_state(reason: String) -> ModelError {
    ModelError::InvalidParameter {
        name: "serialized controller state".to_owned(),
        reason,
    }
}

impl LazyController for ControllerModel {
    fn clock_mut(&mut self) -> &mut ControllerClock {
        &mut self.clock
    }

    /// One control step at the clock's time from the committed state; control errors
    /// other than invalid parameters are published through `status` (τ held), not raised.
    ///
    /// The parameters are set before the committed state is restored: `reference` and
    /// `ref_*` are fixed variables, so a committed reference motion always belongs to the
    /// current parameters (also after deserialization into a fresh controller).
    fn evaluate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let v = controller_variables();
        if !self
            .configured_from
            .as_ref()
            .is_some_and(|cached| cached.matches(values))
        {
            let params = read_params(v, values)?;
            // The controller holds validated parameters only: unchanged ones need no check.
            if params != *self.controller.params() {
                self.controller.set_params(params).map_err(model_error)?;
            }
            ParameterValues::store(&mut self.configured_from, values);
        }
        let inputs = read_inputs(v, values);
        self.controller.restore(&self.committed);
        LAW_EVALUATIONS.with(|count| count.set(count.get() + 1));
        let result = self.controller.step(
            self.clock.time,
            self.clock.last_step,
            &inputs,
            &mut self.outputs,
        );
        if let Err(error @ ControlError::InvalidParameter { .. }) = result {
            return Err(model_error(error));
        }
        write_outputs(v, values, &self.outputs);
        Ok(())
    }

    /// Keeps the previous torque, start posture and reference start of the evaluation.
    fn commit(&mut self) {
        self.committed = self.controller.state();
    }
}

impl FmuModel for ControllerModel {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static VariableTable {
        &controller_variables().table
    }

    fn new() -> Self {
        let controller = Controller::new(Model, start_params())
            .expect("the start parameters are valid (checked by a unit test)");
        ControllerModel {
            committed: controller.state(),
            controller,
            outputs: Outputs::default(),
            clock: ControllerClock::new(DEFAULT_STEP_SIZE),
            configured_from: None,
        }
    }

    // initialize, calculate_outputs (τ(t) for the inputs just set), do_step (commit, advance).
    fmu::lazy_controller_steps!();

    /// `[time, time_known, last_step]` then the committed `ControllerState` (flat form).
    fn write_state(&self, out: &mut Vec<f64>) {
        let start = out.len();
        out.push(self.clock.time);
        out.push(if self.clock.time_known { 1.0 } else { 0.0 });
        out.push(self.clock.last_step);
        out.resize(start + SERIALIZED_STATE_LEN, 0.0);
        if self.committed.write_values(&mut out[start + 3..]).is_err() {
            // Unreachable (the slice has values_len()); a short state is then refused on read.
            out.truncate(start);
        }
    }

    /// Restores what `write_state` wrote; the next evaluation starts from that state.
    fn read_state(&mut self, data: &[f64]) -> Result<(), ModelError> {
        if data.len() != SERIALIZED_STATE_LEN {
            return Err(ModelError::StateLength {
                expected: SERIALIZED_STATE_LEN,
                found: data.len(),
            });
        }
        let (time, known, last_step) = (data[0], data[1], data[2]);
        let step_valid = last_step.is_finite() && last_step > 0.0;
        if !time.is_finite() || !step_valid || !(known == 0.0 || known == 1.0) {
            return Err(corrupt_state(format!(
                "time {time}, step {last_step} or start-time flag {known} out of range"
            )));
        }
        let committed = ControllerState::<DOF>::read_values(&data[3..])
            .map_err(|error| corrupt_state(error.to_string()))?;
        *self = ControllerModel::new();
        self.committed = committed;
        self.clock.time = time;
        self.clock.time_known = known == 1.0;
        self.clock.last_step = last_step;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_parameters_are_valid() {
        assert_eq!(start_params().validate(), Ok(()));
    }

    #[test]
    fn table_start_values_map_back_to_the_start_parameters() {
        let v = controller_variables();
        let values = v.table.start_values();
        let params = read_params(v, &values).expect("start values are enumerated");
        assert_eq!(params, start_params());
        assert_eq!(read_inputs(v, &values), control::Inputs::default());
    }

    /// A model that has evaluated and committed one step (q₀, τ_prev, tracker set).
    fn stepped_model() -> ControllerModel {
        let v = controller_variables();
        let mut values = v.table.start_values();
        values
            .reals_mut(v.q)
            .copy_from_slice(&[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        values.reals_mut(v.p_d).copy_from_slice(&[0.35, 0.05, 0.45]);
        values
            .reals_mut(v.quat_d)
            .copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        let mut model = ControllerModel::new();
        model
            .do_step(&mut values, 0.25, 2e-3)
            .expect("a regular step");
        model
    }

    #[test]
    fn written_state_reads_back_to_the_same_state() {
        let model = stepped_model();
        let mut data = vec![7.0];
        model.write_state(&mut data);
        assert_eq!(data.len(), 1 + SERIALIZED_STATE_LEN);
        assert_eq!(&data[1..4], &[0.252, 1.0, 2e-3]);
        let mut restored = ControllerModel::new();
        restored.read_state(&data[1..]).expect("a valid state");
        assert_eq!(restored.committed, model.committed);
        assert_ne!(restored.committed, ControllerModel::new().committed);
        assert_eq!(
            (
                restored.clock.time,
                restored.clock.time_known,
                restored.clock.last_step
            ),
            (
                model.clock.time,
                model.clock.time_known,
                model.clock.last_step
            )
        );
    }

    #[test]
    fn malformed_states_are_rejected() {
        let mut data = Vec::new();
        stepped_model().write_state(&mut data);
        let mut model = ControllerModel::new();
        assert!(matches!(
            model.read_state(&data[1..]),
            Err(ModelError::StateLength { .. })
        ));
        for (index, bad) in [
            (0, f64::NAN),
            (1, 0.5),
            (2, 0.0),
            (2, -1e-3),
            (4, f64::INFINITY),
        ] {
            let mut corrupt = data.clone();
            corrupt[index] = bad;
            assert!(
                model.read_state(&corrupt).is_err(),
                "value {bad} at {index} accepted"
            );
        }
    }
}
