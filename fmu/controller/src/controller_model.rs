//! The controller FMU model: `control::Controller` evaluated at communication points.
//!
//! Semantics (direct feedthrough): after the importer sets inputs or parameters, the
//! layer asks for the outputs and the model evaluates one control step at the current
//! time on a scratch copy of the committed controller state, so τ(t) reflects q(t)
//! without a step. `fmi2DoStep(t, h)` commits that evaluation (previous torque for the
//! rate limit, start posture and reference start) and advances to t + h; it evaluates
//! nothing more. The outputs at t + h are evaluated lazily, by the layer's next
//! `calculate_outputs` (at the next get, or at the next step if nobody asked), so a
//! set → get → step cycle costs one control step.

use crate::config;
use crate::controller_state_replay::{ReplayState, REPLAY_STATE_LEN};
use crate::controller_variables::{start_params, ControllerVariables};
use crate::robot::{Model, DOF};
use crate::signal_mapping::{read_inputs, read_params, write_outputs};
use control::{ControlError, Controller, Outputs};
use fmu::{FmuModel, ModelError, ModelInfo, Values, VariableTable};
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

/// A controller with what this crate tracks of it (the controller hides its start time).
#[derive(Clone, Debug)]
struct Evaluation {
    controller: Controller<Model, DOF>,
    start_time: Option<f64>,
    previous_tau: Option<[f64; DOF]>,
    outputs: Outputs<DOF>,
}

impl Evaluation {
    fn new(controller: Controller<Model, DOF>) -> Self {
        Evaluation {
            controller,
            start_time: None,
            previous_tau: None,
            outputs: Outputs::default(),
        }
    }
}

/// The controller model of one FMU instance.
#[derive(Clone, Debug)]
pub struct ControllerModel {
    /// Two evaluations, used in turn: the committed one (the controller state at the
    /// current communication point) and the scratch one (the committed one plus one
    /// evaluation at `time` with the current values). Committing flips the index.
    evaluations: [Evaluation; 2],
    /// Which of `evaluations` is committed.
    committed: usize,
    /// Whether the scratch evaluation is that of the current values at `time`.
    scratch_current: bool,
    /// Current communication time as far as the model knows it [s].
    time: f64,
    /// False until the first `fmi2DoStep` tells the model the real start time.
    time_known: bool,
    /// Size of the last communication step (the rate limit's dt) [s].
    last_step: f64,
    /// A deserialized state not yet replayed (replay needs the parameter values).
    pending_restore: Option<ReplayState>,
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

impl ControllerModel {
    /// One control step at `self.time` on a copy of the committed state; control errors
    /// other than invalid parameters are published through `status` (τ held), not raised.
    fn evaluate(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let v = controller_variables();
        let params = read_params(v, values)?;
        if let Some(restore) = self.pending_restore {
            let committed = &mut self.evaluations[self.committed];
            committed.controller = restore.replay(params, self.last_step)?;
            committed.start_time = restore.start.map(|(time, _)| time);
            committed.previous_tau = restore.previous_tau;
            self.pending_restore = None;
        }
        let inputs = read_inputs(v, values);
        self.scratch_current = false;
        let [first, second] = &mut self.evaluations;
        let (committed, scratch) = if self.committed == 0 {
            (&*first, second)
        } else {
            (&*second, first)
        };
        scratch.clone_from(committed);
        scratch.controller.set_params(params).map_err(model_error)?;
        LAW_EVALUATIONS.with(|count| count.set(count.get() + 1));
        match scratch
            .controller
            .step(self.time, self.last_step, &inputs, &mut scratch.outputs)
        {
            Ok(()) => scratch.previous_tau = Some(scratch.outputs.tau),
            Err(error @ ControlError::InvalidParameter { .. }) => return Err(model_error(error)),
            Err(_) => {}
        }
        if scratch.start_time.is_none() && scratch.controller.start_posture().is_some() {
            scratch.start_time = Some(self.time);
        }
        write_outputs(v, values, &scratch.outputs);
        self.scratch_current = true;
        Ok(())
    }

    fn replay_state(&self) -> ReplayState {
        if let Some(pending) = self.pending_restore {
            return pending;
        }
        let committed = &self.evaluations[self.committed];
        ReplayState {
            start: committed
                .start_time
                .zip(committed.controller.start_posture()),
            previous_tau: committed.previous_tau,
        }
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
        let evaluation = Evaluation::new(controller);
        ControllerModel {
            evaluations: [evaluation.clone(), evaluation],
            committed: 0,
            scratch_current: false,
            time: 0.0,
            time_known: false,
            last_step: DEFAULT_STEP_SIZE,
            pending_restore: None,
        }
    }

    /// Outputs from the parameters and inputs set so far (nothing is committed).
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.evaluate(values)
    }

    /// τ(t) and the other outputs for the inputs just set (nothing is committed).
    fn calculate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.evaluate(values)
    }

    /// Commits the evaluation at `time` (evaluating first if the values changed since the
    /// last one) and advances to `time + step`; the outputs there are evaluated lazily.
    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError> {
        if !self.time_known {
            // The first step tells the start time (fmi2SetupExperiment is not passed on).
            self.time_known = true;
            if time != self.time {
                self.time = time;
                self.scratch_current = false;
            }
        }
        if !self.scratch_current {
            self.evaluate(values)?;
        }
        self.committed = 1 - self.committed;
        self.time = time + step;
        self.last_step = step;
        self.scratch_current = false;
        Ok(())
    }

    /// The outputs at `time + step` wait for the layer's next `calculate_outputs`.
    fn outputs_deferred_after_step(&self) -> bool {
        true
    }

    /// `[time, time_known, last_step]` then the [`ReplayState`] of the committed controller.
    fn write_state(&self, out: &mut Vec<f64>) {
        out.push(self.time);
        out.push(if self.time_known { 1.0 } else { 0.0 });
        out.push(self.last_step);
        self.replay_state().write(out);
    }

    fn read_state(&mut self, data: &[f64]) -> Result<(), ModelError> {
        if data.len() != 3 + REPLAY_STATE_LEN {
            return Err(ModelError::StateLength {
                expected: 3 + REPLAY_STATE_LEN,
                found: data.len(),
            });
        }
        let (time, known, last_step) = (data[0], data[1], data[2]);
        let step_valid = last_step.is_finite() && last_step > 0.0;
        if !time.is_finite() || !step_valid || !(known == 0.0 || known == 1.0) {
            return Err(ModelError::InvalidParameter {
                name: "serialized controller state".to_owned(),
                reason: format!("time {time} or step {last_step} out of range"),
            });
        }
        let restore = ReplayState::read(&data[3..])?;
        *self = ControllerModel::new();
        self.time = time;
        self.time_known = known == 1.0;
        self.last_step = last_step;
        self.pending_restore = Some(restore);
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
}
