//! The trait one FMU model implements: its description, its variable table, and the
//! code computing its variables. Everything FMI-specific is done by the generic layer.

use crate::variable::{SlotRange, Values, VariableTable};
use serde::de::DeserializeOwned;
use serde::Serialize;
use thiserror::Error;

/// Fixed facts about one FMU, written into modelDescription.xml and checked at instantiation.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: String,
    /// `modelIdentifier` (the binary's file name without extension).
    pub model_identifier: String,
    /// `guid`, also compared with the `fmuGUID` argument of `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: String,
    /// `generationTool`.
    pub generation_tool: String,
    /// `DefaultExperiment/@stepSize` [s].
    pub default_step_size: f64,
    /// `DefaultExperiment/@stopTime` [s].
    pub default_stop_time: f64,
}

/// Why a model computation failed (reported to the importer through the logger).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ModelError {
    /// A parameter value the model cannot work with.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// Variable name.
        name: String,
        /// Why it is invalid.
        reason: String,
    },
    /// A computed quantity is NaN or infinite.
    #[error("non-finite {quantity}")]
    NonFinite {
        /// What was computed.
        quantity: &'static str,
    },
    /// A numerical method failed.
    #[error("numerical failure: {reason}")]
    Numerical {
        /// Which and why.
        reason: &'static str,
    },
    /// A saved internal state (from a deserialized FMU state) this model cannot continue from.
    #[error("saved model state is invalid: {0}")]
    InvalidState(String),
}

/// One FMU model: a variable table plus the code that computes the variables.
///
/// The layer owns the [`Values`] (inputs, parameters, outputs) and calls these hooks;
/// the model keeps only what is not a variable (e.g. a filter state). In-memory FMU states
/// (`fmi2GetFMUstate`) are clones of the model; a serialized FMU state carries the
/// model's [`FmuModel::State`], a serde type of the model's choosing
/// ([`crate::fmu_state_serialization`]).
pub trait FmuModel: Clone + Send + 'static {
    /// Description and GUID of this FMU.
    fn info() -> &'static ModelInfo;
    /// The variable table (value reference = row index).
    fn variables() -> &'static VariableTable;
    /// A fresh model, as after `fmi2Instantiate`.
    fn new() -> Self;
    /// Computes initial unknowns from parameters and start values (initialization mode;
    /// also called by `fmi2ExitInitializationMode`).
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError>;
    /// Recomputes the direct-feedthrough outputs after inputs changed at a communication point.
    fn calculate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError>;
    /// Advances from `time` by `step` seconds, updating every output to `time + step`
    /// (or leaving that to the next [`FmuModel::calculate_outputs`], see
    /// [`FmuModel::outputs_deferred_after_step`]).
    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError>;
    /// True if `do_step` only advances and the outputs at `time + step` are computed by
    /// the next `calculate_outputs`, which the layer then calls before the next get or
    /// step (default false: `do_step` updates every output itself).
    fn outputs_deferred_after_step(&self) -> bool {
        false
    }
    /// The internal state that is not held in [`Values`], as written into a serialized
    /// FMU state (`()` for a model without one).
    type State: Serialize + DeserializeOwned;
    /// The internal state now (what [`FmuModel::restore_state`] continues from exactly).
    fn state(&self) -> Self::State;
    /// Continues from `state` (deserialized, so from anywhere): checks it completely and
    /// returns [`ModelError::InvalidState`] naming the bad part, leaving `self` unchanged.
    fn restore_state(&mut self, state: Self::State) -> Result<(), ModelError>;
}

/// Copies the Reals of `slots` into a fixed-size array (missing elements stay 0).
pub fn read_real_array<const N: usize>(values: &Values, slots: SlotRange) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(values.reals(slots)) {
        *o = *v;
    }
    out
}

/// Writes `data` into the Reals of `slots` (extra elements on either side are ignored).
pub fn write_real_array(values: &mut Values, slots: SlotRange, data: &[f64]) {
    for (o, v) in values.reals_mut(slots).iter_mut().zip(data) {
        *o = *v;
    }
}
