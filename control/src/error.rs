//! Typed errors of the control library and their numeric status codes.

use thiserror::Error;

/// Everything that can make a control step, a parameter set or an IK call fail.
///
/// Each variant maps to a stable integer [`ControlError::status_code`] that the FMU
/// publishes as its `status` output (0 means ok).
#[derive(Clone, Copy, Debug, Error, PartialEq)]
pub enum ControlError {
    /// An input signal is NaN or infinite.
    #[error("input `{0}` is not finite")]
    NonFiniteInput(&'static str),
    /// A quaternion input has (near) zero norm, so it names no orientation.
    #[error("quaternion `{0}` has zero norm")]
    ZeroQuaternion(&'static str),
    /// A parameter is out of its admissible range.
    #[error("parameter `{name}` is invalid: {reason}")]
    InvalidParameter {
        /// FMU variable name of the parameter.
        name: &'static str,
        /// What the admissible range is.
        reason: &'static str,
    },
    /// The mass matrix M(q) is not symmetric positive definite (Cholesky failed).
    #[error("mass matrix is not positive definite")]
    MassMatrixNotPositiveDefinite,
    /// The (damped) task-space mobility matrix J M⁻¹ Jᵀ + λ²I could not be inverted.
    #[error("task-space inertia is singular; increase dls_lambda_max")]
    TaskInertiaSingular,
    /// The time step is not positive and finite.
    #[error("time step dt = {0} must be positive and finite")]
    InvalidTimeStep(f64),
    /// The model produced a non-finite value (bad robot model or extreme state).
    #[error("model term `{0}` is not finite")]
    NonFiniteModel(&'static str),
    /// A saved controller state holds an invalid value.
    #[error("saved controller state is invalid: {0}")]
    InvalidState(&'static str),
    /// A saved controller state holds a NaN or infinite value.
    #[error("saved controller state: `{0}` is not finite")]
    NonFiniteState(&'static str),
    /// An array of a saved controller state has the wrong length for this controller.
    #[error("saved controller state: `{field}` has {found} values, expected {expected}")]
    StateLength {
        /// Which array.
        field: &'static str,
        /// Length this controller needs.
        expected: usize,
        /// Length found.
        found: usize,
    },
}

impl ControlError {
    /// Integer status published by the FMU (`status` output); 0 is reserved for "ok".
    pub fn status_code(&self) -> i32 {
        match self {
            ControlError::NonFiniteInput(_) => 1,
            ControlError::ZeroQuaternion(_) => 2,
            ControlError::InvalidParameter { .. } => 3,
            ControlError::MassMatrixNotPositiveDefinite => 4,
            ControlError::TaskInertiaSingular => 5,
            ControlError::InvalidTimeStep(_) => 6,
            ControlError::NonFiniteModel(_) => 7,
            ControlError::InvalidState(_)
            | ControlError::NonFiniteState(_)
            | ControlError::StateLength { .. } => 8,
        }
    }
}
