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
use crate::controller_variables::{
    read_inputs, read_params, start_params, write_outputs, ControllerVariables,
};
use crate::robot::{Model, DOF};
use control::{ControlError, Controller, ControllerState, Outputs};
use fmu::{
    ControllerClock, FmuModel, LazyController, ModelError, ModelInfo, Values, VariableTable,
};
use serde::{Deserialize, Serialize};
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
    /// Whether `values` holds exactly these parameter values (the same bits: one
    /// branch-free pass over the Reals instead of a comparison and a branch per value).
    fn matches(&self, values: &Values) -> bool {
        let Some(real) = values.real.get(parameter_real_slots()) else {
            return false;
        };
        real.len() == self.real.len()
            && real
                .iter()
                .zip(&self.real)
                .fold(0, |differ, (a, b)| differ | (a.to_bits() ^ b.to_bits()))
                == 0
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

/// What a serialized FMU state holds of the controller model besides the variables:
/// the model's time fields and the committed controller state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerModelState {
    /// Current communication time as far as the model knows it [s].
    pub time: f64,
    /// Whether the first `fmi2DoStep` has told the start time.
    pub time_known: bool,
    /// Size of the last communication step [s].
    pub last_step: f64,
    /// The committed controller state (checked when deserialized).
    pub controller: ControllerState<DOF>,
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

    type State = ControllerModelState;

    /// The time fields and the committed controller state.
    fn state(&self) -> ControllerModelState {
        ControllerModelState {
            time: self.clock.time,
            time_known: self.clock.time_known,
            last_step: self.clock.last_step,
            controller: self.committed,
        }
    }

    /// Continues from `state`; the next evaluation starts from its committed state.
    fn restore_state(&mut self, state: ControllerModelState) -> Result<(), ModelError> {
        let clock = ControllerClock::restored(state.time, state.time_known, state.last_step)?;
        *self = ControllerModel::new();
        self.committed = state.controller;
        self.clock = clock;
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

    fn encode<T: Serialize>(value: &T) -> Vec<u8> {
        let mut bytes = Vec::new();
        ciborium::into_writer(value, &mut bytes).expect("encode");
        bytes
    }

    #[test]
    fn the_serialized_model_state_reads_back_to_the_same_state() {
        let model = stepped_model();
        let state: ControllerModelState =
            ciborium::from_reader(&encode(&model.state())[..]).expect("decode");
        assert_eq!(state, model.state());
        assert_eq!(
            (state.time, state.time_known, state.last_step),
            (0.252, true, 2e-3)
        );
        let mut restored = ControllerModel::new();
        restored.restore_state(state).expect("a valid state");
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
    fn invalid_model_states_are_refused_by_name_and_change_nothing() {
        let good = stepped_model().state();
        let mut model = stepped_model();
        let before = model.state();
        for (state, expected) in [
            (
                ControllerModelState {
                    time: f64::NAN,
                    ..good.clone()
                },
                "controller time NaN is not finite",
            ),
            (
                ControllerModelState {
                    last_step: 0.0,
                    ..good.clone()
                },
                "last_step 0 is not positive",
            ),
            (
                ControllerModelState {
                    last_step: f64::INFINITY,
                    ..good.clone()
                },
                "last_step inf is not positive",
            ),
        ] {
            let error = model.restore_state(state).expect_err(expected);
            assert!(error.to_string().contains(expected), "{error}");
            assert_eq!(model.state(), before);
        }
        // The controller part is checked while decoding (lengths, finiteness, unit vectors).
        let tamper = |edit: &dyn Fn(&mut control::ControllerStateRecord)| {
            let mut record = control::ControllerStateRecord::from(good.controller);
            edit(&mut record);
            let mut value = ciborium::Value::serialized(&good).expect("to a CBOR value");
            let controller = value
                .as_map_mut()
                .and_then(|m| {
                    m.iter_mut()
                        .find(|(k, _)| k.as_text() == Some("controller"))
                })
                .expect("a controller field");
            controller.1 = ciborium::Value::serialized(&record).expect("to a CBOR value");
            value
                .deserialized::<ControllerModelState>()
                .expect_err("a tampered controller state")
                .to_string()
        };
        let error = tamper(&|r| {
            r.previous_tau.as_mut().expect("a torque").pop();
        });
        let expected = format!("`previous_tau` has {} values, expected {DOF}", DOF - 1);
        assert!(error.contains(&expected), "{error}");
        let error = tamper(&|r| r.posture.as_mut().expect("q0")[3] = f64::INFINITY);
        assert!(error.contains("`posture` is not finite"), "{error}");
    }
}
