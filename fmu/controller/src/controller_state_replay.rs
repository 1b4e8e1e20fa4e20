//! Serialized controller state and its reconstruction by replay.
//!
//! `control::Controller` keeps three pieces of state between steps, none of which it
//! exposes for restoring: the start (posture q₀ and the reference motion's start time and
//! minimum-jerk segment), the previous torque (for the rate limit) and the warm start of
//! the σ_min tracker. A serialized FMU state therefore stores the start time, q₀ and the
//! previous torque, and a fresh controller is driven into that state by two replay steps
//! that leave `reference` and `ref_*` unchanged (changing them restarts the motion):
//! 1. a step at the start time with q = q₀: the start is captured from q₀ exactly as the
//!    first real step did; with an external reference a zero `quat_d` then fails the step,
//!    so no previous torque is recorded;
//! 2. a joint-PD step τ = 0 + 1·(q_null − 0) − 0·0 with q_null = τ_prev and every limit off,
//!    whose result, exactly τ_prev, becomes the previous torque.
//!
//! The σ_min tracker is then warm from step 2 instead of from the saved run: σ_min after a
//! restore agrees to the inverse iteration's convergence, not bit for bit (τ is unaffected
//! while σ_min is above `dls_sigma_threshold`, where the damping is exactly zero). A state
//! whose first step failed after capturing the start is restorable only with reference = 0.

use crate::robot::{Model, DOF};
use control::{ControlError, Controller, Inputs, Law, Outputs, Params, ReferenceKind};
use fmu::ModelError;

/// Number of values [`ReplayState::write`] appends besides the model time fields.
pub const REPLAY_STATE_LEN: usize = 3 + 2 * DOF;

/// What a serialized state keeps of the controller: enough to rebuild it by replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplayState {
    /// Time and posture q₀ captured at the first step, if it happened.
    pub start: Option<(f64, [f64; DOF])>,
    /// The torque of the last successful step (the rate limit's previous torque).
    pub previous_tau: Option<[f64; DOF]>,
}

fn flag(value: bool) -> f64 {
    if value {
        1.0
    } else {
        0.0
    }
}

fn corrupt(reason: &str) -> ModelError {
    ModelError::InvalidParameter {
        name: "serialized controller state".to_owned(),
        reason: reason.to_owned(),
    }
}

fn read_flag(value: f64) -> Result<bool, ModelError> {
    if value == 1.0 {
        Ok(true)
    } else if value == 0.0 {
        Ok(false)
    } else {
        Err(corrupt("flag is neither 0 nor 1"))
    }
}

fn read_finite(values: &[f64]) -> Result<[f64; DOF], ModelError> {
    let mut out = [0.0; DOF];
    if values.len() != DOF || !values.iter().all(|v| v.is_finite()) {
        return Err(corrupt("joint vector is not finite"));
    }
    out.copy_from_slice(values);
    Ok(out)
}

/// The message of a control error that happened during replay.
fn replay_error(error: ControlError) -> ModelError {
    ModelError::InvalidParameter {
        name: "restored controller state".to_owned(),
        reason: error.to_string(),
    }
}

impl ReplayState {
    /// Appends `[has_start, start_time, q₀ (DOF), has_tau, τ_prev (DOF)]`.
    pub fn write(&self, out: &mut Vec<f64>) {
        let (start_time, posture) = self.start.unwrap_or((0.0, [0.0; DOF]));
        out.push(flag(self.start.is_some()));
        out.push(start_time);
        out.extend_from_slice(&posture);
        out.push(flag(self.previous_tau.is_some()));
        out.extend_from_slice(&self.previous_tau.unwrap_or([0.0; DOF]));
    }

    /// Parses what [`ReplayState::write`] wrote (exactly [`REPLAY_STATE_LEN`] values).
    pub fn read(data: &[f64]) -> Result<Self, ModelError> {
        if data.len() != REPLAY_STATE_LEN {
            return Err(ModelError::StateLength {
                expected: REPLAY_STATE_LEN,
                found: data.len(),
            });
        }
        let has_start = read_flag(data[0])?;
        let start_time = data[1];
        let posture = read_finite(&data[2..2 + DOF])?;
        let has_tau = read_flag(data[2 + DOF])?;
        let tau = read_finite(&data[3 + DOF..])?;
        if !start_time.is_finite() {
            return Err(corrupt("start time is not finite"));
        }
        if has_tau && !has_start {
            return Err(corrupt("a previous torque without a start"));
        }
        Ok(ReplayState {
            start: has_start.then_some((start_time, posture)),
            previous_tau: has_tau.then_some(tau),
        })
    }

    /// A controller with `params` whose start and previous torque are this state's
    /// (replay steps 1 and 2 of the module documentation); `dt` is the last step size.
    /// The replay never changes `reference` or `ref_*`, which would restart the motion.
    pub fn replay(
        &self,
        params: Params<DOF>,
        dt: f64,
    ) -> Result<Controller<Model, DOF>, ModelError> {
        let mut controller = Controller::new(Model, params).map_err(replay_error)?;
        let mut out = Outputs::default();
        let Some((start_time, posture)) = self.start else {
            return Ok(controller);
        };
        let external = params.reference == ReferenceKind::External;
        let capture = Inputs {
            q: posture,
            // A zero desired quaternion stops an external-reference step after the capture.
            quat_d: if external {
                [0.0; 4]
            } else {
                [1.0, 0.0, 0.0, 0.0]
            },
            ..Inputs::default()
        };
        let recorded_torque = controller.step(start_time, dt, &capture, &mut out).is_ok();
        if recorded_torque && self.previous_tau.is_none() {
            return Err(corrupt(
                "a start without a previous torque is only restorable with reference = 0",
            ));
        }
        if controller.start_posture() != Some(posture) {
            return Err(corrupt("the start replay did not capture the posture"));
        }
        if let Some(previous_tau) = self.previous_tau {
            controller
                .set_params(Params {
                    law: Law::JointPdGravity,
                    kp_joint: [1.0; DOF],
                    kd_joint: [0.0; DOF],
                    gravity_comp: false,
                    joint_limit_gain: 0.0,
                    tau_max: [f64::INFINITY; DOF],
                    tau_rate_max: [f64::INFINITY; DOF],
                    use_q_null_input: true,
                    ..params
                })
                .map_err(replay_error)?;
            let torque = Inputs {
                q_null: previous_tau,
                ..Inputs::default()
            };
            controller
                .step(start_time, dt, &torque, &mut out)
                .map_err(replay_error)?;
            if out.tau.iter().zip(&previous_tau).any(|(a, b)| a != b) {
                return Err(corrupt(
                    "the torque replay step did not reproduce the torque",
                ));
            }
        }
        controller.set_params(params).map_err(replay_error)?;
        Ok(controller)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller_variables::start_params;

    fn state() -> ReplayState {
        ReplayState {
            start: Some((0.25, std::array::from_fn(|i| 0.1 * i as f64 - 0.3))),
            previous_tau: Some(std::array::from_fn(|i| 2.5 - i as f64)),
        }
    }

    #[test]
    fn write_then_read_is_the_identity() {
        for original in [
            state(),
            ReplayState {
                previous_tau: None,
                ..state()
            },
            ReplayState {
                start: None,
                previous_tau: None,
            },
        ] {
            let mut data = Vec::new();
            original.write(&mut data);
            assert_eq!(data.len(), REPLAY_STATE_LEN);
            assert_eq!(ReplayState::read(&data), Ok(original));
        }
    }

    #[test]
    fn corrupt_data_is_rejected() {
        let mut data = Vec::new();
        state().write(&mut data);
        let mut bad_flag = data.clone();
        bad_flag[0] = 0.5;
        assert!(ReplayState::read(&bad_flag).is_err());
        let mut nan_posture = data.clone();
        nan_posture[3] = f64::NAN;
        assert!(ReplayState::read(&nan_posture).is_err());
        let mut torque_without_start = data.clone();
        torque_without_start[0] = 0.0;
        assert!(ReplayState::read(&torque_without_start).is_err());
        assert!(matches!(
            ReplayState::read(&data[1..]),
            Err(ModelError::StateLength { .. })
        ));
    }

    #[test]
    fn replay_reproduces_start_posture_and_previous_torque() {
        let original = state();
        let controller = original
            .replay(start_params(), 1e-3)
            .expect("replay with valid parameters");
        assert_eq!(
            controller.start_posture(),
            original.start.map(|(_, posture)| posture)
        );
        assert_eq!(controller.params(), &start_params());
        // The previous torque shows through the rate limit: with |dτ/dt| ≤ 1 N·m/s and
        // dt = 1 ms, the next torque is within 1e-3 of τ_prev on every joint.
        let mut controller = controller;
        let params = Params {
            tau_rate_max: [1.0; DOF],
            ..start_params()
        };
        controller.set_params(params).expect("valid parameters");
        let mut out = Outputs::default();
        let inputs = Inputs {
            q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
            p_d: [0.3, 0.0, 0.5],
            quat_d: [0.0, 1.0, 0.0, 0.0],
            ..Inputs::default()
        };
        controller
            .step(0.3, 1e-3, &inputs, &mut out)
            .expect("a regular step");
        let previous = original.previous_tau.expect("has a torque");
        for (tau, last) in out.tau.iter().zip(&previous) {
            assert!((tau - last).abs() <= 1e-3 + 1e-15, "{tau} vs {last}");
        }
        assert!(out.saturated, "the rate limit was active");
    }
}
