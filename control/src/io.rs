//! Inputs and outputs of one control step (the FMU's input/output variables).

use crate::error::ControlError;

/// Signals read by [`crate::Controller::step`]. Task vectors are (linear, angular).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs<const N: usize> {
    /// Joint positions q [rad].
    pub q: [f64; N],
    /// Joint velocities q̇ [rad/s].
    pub dq: [f64; N],
    /// Desired position p_d [m] (external reference).
    pub p_d: [f64; 3],
    /// Desired orientation (w, x, y, z), normalised internally (external reference).
    pub quat_d: [f64; 4],
    /// Desired twist (v, ω) (external reference, feed-forward).
    pub v_d: [f64; 6],
    /// Desired acceleration (v̇, ω̇) (external reference, feed-forward).
    pub a_d: [f64; 6],
    /// Posture target q₀ (used when `Params::use_q_null_input`).
    pub q_null: [f64; N],
}

impl<const N: usize> Default for Inputs<N> {
    fn default() -> Self {
        Inputs {
            q: [0.0; N],
            dq: [0.0; N],
            p_d: [0.0; 3],
            quat_d: [1.0, 0.0, 0.0, 0.0],
            v_d: [0.0; 6],
            a_d: [0.0; 6],
            q_null: [0.0; N],
        }
    }
}

/// Signals written by [`crate::Controller::step`]; always finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs<const N: usize> {
    /// Joint torque command τ [N·m].
    pub tau: [f64; N],
    /// Measured tip position p(q) [m].
    pub p: [f64; 3],
    /// Measured tip orientation (w, x, y, z), w ≥ 0.
    pub quat: [f64; 4],
    /// Reference position used this step [m].
    pub p_ref: [f64; 3],
    /// Reference orientation used this step (w, x, y, z), w ≥ 0.
    pub quat_ref: [f64; 4],
    /// ‖p_ref − p‖ before clipping [m].
    pub err_pos: f64,
    /// Rotation angle between reference and measured orientation, before clipping [rad].
    pub err_ori: f64,
    /// Smallest singular value of the selected task Jacobian.
    pub sigma_min: f64,
    /// True when torque saturation or the rate limit was active.
    pub saturated: bool,
    /// 0 = ok, otherwise [`crate::ControlError::status_code`].
    pub status: i32,
}

impl<const N: usize> Default for Outputs<N> {
    fn default() -> Self {
        Outputs {
            tau: [0.0; N],
            p: [0.0; 3],
            quat: [1.0, 0.0, 0.0, 0.0],
            p_ref: [0.0; 3],
            quat_ref: [1.0, 0.0, 0.0, 0.0],
            err_pos: 0.0,
            err_ori: 0.0,
            sigma_min: 0.0,
            saturated: false,
            status: 0,
        }
    }
}

/// The outputs in which a control step publishes its outcome.
pub(crate) trait StepOutcome<const N: usize> {
    /// The torque command, the saturation flag and the status.
    fn outcome_mut(&mut self) -> (&mut [f64; N], &mut bool, &mut i32);
}

impl<const N: usize> StepOutcome<N> for Outputs<N> {
    fn outcome_mut(&mut self) -> (&mut [f64; N], &mut bool, &mut i32) {
        (&mut self.tau, &mut self.saturated, &mut self.status)
    }
}

impl<const N: usize> StepOutcome<N> for crate::MultiTaskOutputs<N> {
    fn outcome_mut(&mut self) -> (&mut [f64; N], &mut bool, &mut i32) {
        (&mut self.tau, &mut self.saturated, &mut self.status)
    }
}

/// Publishes the outcome of one control step: `status` 0 on success; on error the previous
/// torque held (zero before the first good step), `saturated` cleared and `status` the
/// error's [`ControlError::status_code`]. The result is passed on unchanged.
pub(crate) fn publish_step_outcome<const N: usize>(
    result: Result<(), ControlError>,
    previous_tau: Option<[f64; N]>,
    out: &mut impl StepOutcome<N>,
) -> Result<(), ControlError> {
    let (tau, saturated, status) = out.outcome_mut();
    match result {
        Ok(()) => *status = 0,
        Err(error) => {
            *tau = previous_tau.unwrap_or([0.0; N]);
            *saturated = false;
            *status = error.status_code();
        }
    }
    result
}
