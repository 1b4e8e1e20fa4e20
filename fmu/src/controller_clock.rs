//! The communication-point clock of a controller model evaluated lazily (direct
//! feedthrough), robot- and law-agnostic: after the importer sets inputs or parameters
//! the layer asks for the outputs and the model evaluates one step at the current time
//! from its committed state; `fmi2DoStep(t, h)` commits that evaluation (evaluating
//! first if the values changed since the last one) and advances to t + h, where the
//! outputs wait for the layer's next `calculate_outputs`. A set → get → step cycle thus
//! costs one evaluation.

use crate::model::ModelError;
use crate::variable::Values;

/// Time, step and evaluation status of a lazily evaluating controller model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerClock {
    /// Current communication time as far as the model knows it [s].
    pub time: f64,
    /// False until the first `fmi2DoStep` tells the model the real start time
    /// (`fmi2SetupExperiment` is not passed on to models).
    pub time_known: bool,
    /// Size of the last communication step (the rate limit's dt) [s].
    pub last_step: f64,
    /// Whether the model holds the evaluation of the current values at `time`.
    pub evaluated: bool,
}

/// A controller model driven by a [`ControllerClock`].
pub trait LazyController {
    /// The model's clock.
    fn clock_mut(&mut self) -> &mut ControllerClock;
    /// One evaluation at the clock's time from the committed state, outputs into `values`.
    fn evaluate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError>;
    /// Makes the state after the last evaluation the committed one.
    fn commit(&mut self);
}

impl ControllerClock {
    /// At time 0, start time unknown, nothing evaluated; `default_step` until a step is made.
    pub fn new(default_step: f64) -> Self {
        ControllerClock {
            time: 0.0,
            time_known: false,
            last_step: default_step,
            evaluated: false,
        }
    }

    /// The clock of a restored FMU state (not evaluated), after checking its fields: the
    /// time must be finite and the last step positive and finite.
    pub fn restored(time: f64, time_known: bool, last_step: f64) -> Result<Self, ModelError> {
        if !time.is_finite() {
            return Err(ModelError::InvalidState(format!(
                "controller time {time} is not finite"
            )));
        }
        if !(last_step.is_finite() && last_step > 0.0) {
            return Err(ModelError::InvalidState(format!(
                "controller last_step {last_step} is not positive and finite"
            )));
        }
        Ok(ControllerClock {
            time,
            time_known,
            last_step,
            evaluated: false,
        })
    }

    /// The outputs for the values set so far (`initialize`, `calculate_outputs`): nothing
    /// is committed; after an error the model counts as not evaluated.
    pub fn evaluate<M: LazyController>(
        model: &mut M,
        values: &mut Values,
    ) -> Result<(), ModelError> {
        model.clock_mut().evaluated = false;
        model.evaluate_outputs(values)?;
        model.clock_mut().evaluated = true;
        Ok(())
    }

    /// `fmi2DoStep(time, step)`: the first step sets the start time; the evaluation at
    /// `time` is committed (made first if the values changed since the last one) and the
    /// clock advances to `time + step`, whose outputs are evaluated lazily.
    pub fn do_step<M: LazyController>(
        model: &mut M,
        values: &mut Values,
        time: f64,
        step: f64,
    ) -> Result<(), ModelError> {
        let clock = model.clock_mut();
        if !clock.time_known {
            clock.time_known = true;
            if time != clock.time {
                clock.time = time;
                clock.evaluated = false;
            }
        }
        if !clock.evaluated {
            Self::evaluate(model, values)?;
        }
        model.commit();
        let clock = model.clock_mut();
        clock.time = time + step;
        clock.last_step = step;
        clock.evaluated = false;
        Ok(())
    }
}

/// The [`FmuModel`](crate::FmuModel) methods of a [`LazyController`], for its
/// `impl FmuModel` block: `initialize` and `calculate_outputs` evaluate at the clock's
/// time, `do_step` is [`ControllerClock::do_step`], and the outputs after a step wait for
/// the layer's next `calculate_outputs`.
#[macro_export]
macro_rules! lazy_controller_steps {
    () => {
        /// Outputs for the parameters and inputs set so far (nothing is committed).
        fn initialize(&mut self, values: &mut $crate::Values) -> Result<(), $crate::ModelError> {
            $crate::ControllerClock::evaluate(self, values)
        }

        /// The outputs for the inputs just set (nothing is committed).
        fn calculate_outputs(
            &mut self,
            values: &mut $crate::Values,
        ) -> Result<(), $crate::ModelError> {
            $crate::ControllerClock::evaluate(self, values)
        }

        /// Commits the evaluation at `time` (evaluating first if the values changed since
        /// the last one) and advances to `time + step`; the outputs there are evaluated lazily.
        fn do_step(
            &mut self,
            values: &mut $crate::Values,
            time: f64,
            step: f64,
        ) -> Result<(), $crate::ModelError> {
            $crate::ControllerClock::do_step(self, values, time, step)
        }

        /// The outputs at `time + step` wait for the layer's next `calculate_outputs`.
        fn outputs_deferred_after_step(&self) -> bool {
            true
        }
    };
}
