//! The task-space controller: model terms → reference → task error → law → nullspace →
//! limits, in one allocation-free, panic-free step.

use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3, Vector6};
use robot_model::{RobotModel, Terms};
use serde::{Deserialize, Serialize};

use crate::cholesky::CholeskyFactor;
use crate::damped_least_squares::{damping_squared, SmallestSingularValueTracker};
use crate::damped_pseudo_inverse::DampedPseudoInverse;
use crate::error::ControlError;
use crate::finite_values::{check_finite, finite_residue};
use crate::gram_matrix::row_gram;
use crate::io::{publish_step_outcome, Inputs, Outputs};
use crate::laws;
use crate::limits::{clip_norm, joint_limit_repulsion, limit_torque_rate, saturate_torque};
use crate::nullspace_projection::{
    clamp_nullspace_torque, posture_torque, project_dynamically_consistent, project_kinematic,
};
use crate::operational_space_inertia::OperationalSpaceInertia;
use crate::orientation_error::orientation_error;
use crate::params::{Law, NullProjector, Params, ReferenceKind};
use crate::quaternion::{from_column_major_rotation, normalized_from_wxyz, to_wxyz_positive_w};
use crate::reference::{Circle, FigureEight, MinimumJerk, ReferenceSample};

/// State captured at the first step after construction or [`Controller::reset`].
#[derive(Clone, Copy, Debug)]
struct StartState<const N: usize> {
    posture: [f64; N],
}

/// Start of the internal reference motion: captured at the first step, and again after
/// `set_params` changes the reference kind or its target (the new motion then starts
/// from the current pose at the current time).
#[derive(Clone, Copy, Debug)]
struct MotionStart {
    time: f64,
    minimum_jerk: MinimumJerk,
}

/// Everything a [`Controller`] carries between steps besides its model and parameters:
/// the previous torque (rate limit), the posture q₀, the reference-motion start and the
/// σ_min tracker's warm start. Snapshot with [`Controller::state`], put back with
/// [`Controller::restore`] (FMI get/set FMU state).
///
/// Serialized through serde as a [`ControllerStateRecord`]; deserializing checks every
/// length and value, so a `ControllerState` is always one a controller can continue from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "ControllerStateRecord", try_from = "ControllerStateRecord")]
pub struct ControllerState<const N: usize> {
    previous_tau: Option<[f64; N]>,
    posture: Option<[f64; N]>,
    motion: Option<(f64, MinimumJerk)>,
    sigma_tracker: SmallestSingularValueTracker,
}

/// The serialized form of a [`ControllerState`] (joint arrays as sequences, so that any
/// joint count serializes; their lengths are checked when read back).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerStateRecord {
    /// τ of the last step (N values), absent before the first step.
    pub previous_tau: Option<Vec<f64>>,
    /// Posture target q₀ (N values), absent before the first step.
    pub posture: Option<Vec<f64>>,
    /// Start of the internal reference motion, absent until captured.
    pub motion: Option<MotionStartRecord>,
    /// The σ_min tracker's warm start.
    pub sigma_tracker: SmallestSingularValueTracker,
}

/// Start time and path of the internal reference motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionStartRecord {
    /// t₀ [s].
    pub time: f64,
    /// The minimum-jerk segment from the pose at t₀.
    pub minimum_jerk: MinimumJerk,
}

impl<const N: usize> From<ControllerState<N>> for ControllerStateRecord {
    fn from(state: ControllerState<N>) -> Self {
        ControllerStateRecord {
            previous_tau: state.previous_tau.map(Vec::from),
            posture: state.posture.map(Vec::from),
            motion: state
                .motion
                .map(|(time, minimum_jerk)| MotionStartRecord { time, minimum_jerk }),
            sigma_tracker: state.sigma_tracker,
        }
    }
}

/// `values` as N finite values, or the error naming `field`.
pub(crate) fn joint_array<const N: usize>(
    values: &[f64],
    field: &'static str,
) -> Result<[f64; N], ControlError> {
    let array: [f64; N] = values.try_into().map_err(|_| ControlError::StateLength {
        field,
        expected: N,
        found: values.len(),
    })?;
    if array.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::NonFiniteState(field));
    }
    Ok(array)
}

impl<const N: usize> TryFrom<ControllerStateRecord> for ControllerState<N> {
    type Error = ControlError;

    fn try_from(record: ControllerStateRecord) -> Result<Self, ControlError> {
        let previous_tau = record
            .previous_tau
            .map(|tau| joint_array(&tau, "previous_tau"))
            .transpose()?;
        let posture = record
            .posture
            .map(|q| joint_array(&q, "posture"))
            .transpose()?;
        let motion = match record.motion {
            Some(motion) if !motion.time.is_finite() => {
                return Err(ControlError::NonFiniteState("motion.time"))
            }
            Some(motion) => Some((motion.time, motion.minimum_jerk)),
            None => None,
        };
        Ok(ControllerState {
            previous_tau,
            posture,
            motion,
            sigma_tracker: record.sigma_tracker,
        })
    }
}

/// Task-space controller for a robot model `R` with `N` joints.
#[derive(Clone, Debug)]
pub struct Controller<R: RobotModel<N>, const N: usize> {
    model: R,
    params: Params<N>,
    terms: Terms<N>,
    previous_tau: Option<[f64; N]>,
    start: Option<StartState<N>>,
    motion: Option<MotionStart>,
    sigma_tracker: SmallestSingularValueTracker,
}

#[inline(always)]
fn check_model<const N: usize>(terms: &Terms<N>) -> Result<(), ControlError> {
    // Every term finite (the common case) in one pass; only a failing step looks for
    // the term to name.
    let residue = finite_residue(&terms.position)
        + finite_residue(terms.rotation.as_flattened())
        + finite_residue(terms.jacobian.as_flattened())
        + finite_residue(&terms.jacobian_dot_qdot)
        + finite_residue(terms.mass_matrix.as_flattened())
        + finite_residue(&terms.coriolis)
        + finite_residue(&terms.gravity);
    if residue == 0.0 {
        return Ok(());
    }
    let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
    if !finite(&terms.position) || !terms.rotation.iter().all(|c| finite(c)) {
        return Err(ControlError::NonFiniteModel("forward_kinematics"));
    }
    if !terms.jacobian.iter().all(|c| finite(c)) || !finite(&terms.jacobian_dot_qdot) {
        return Err(ControlError::NonFiniteModel("jacobian"));
    }
    if !terms.mass_matrix.iter().all(|c| finite(c)) {
        return Err(ControlError::NonFiniteModel("mass_matrix"));
    }
    if !finite(&terms.coriolis) || !finite(&terms.gravity) {
        return Err(ControlError::NonFiniteModel("coriolis/gravity"));
    }
    Ok(())
}

impl<R: RobotModel<N>, const N: usize> Controller<R, N> {
    /// Controller with validated parameters; q₀ and the start pose are taken at the first step.
    pub fn new(model: R, params: Params<N>) -> Result<Self, ControlError> {
        params.validate()?;
        Ok(Controller {
            model,
            params,
            terms: Terms::default(),
            previous_tau: None,
            start: None,
            motion: None,
            sigma_tracker: SmallestSingularValueTracker::default(),
        })
    }

    /// Current parameters.
    pub fn params(&self) -> &Params<N> {
        &self.params
    }

    /// Replace the parameters (tunable at run time); rejected sets leave the old ones.
    ///
    /// Changing `reference`, `ref_p`, `ref_quat` or `ref_duration` restarts the internal
    /// reference motion from the pose and time of the next step.
    pub fn set_params(&mut self, params: Params<N>) -> Result<(), ControlError> {
        params.validate()?;
        let old = &self.params;
        if params.reference != old.reference
            || params.ref_p != old.ref_p
            || params.ref_quat != old.ref_quat
            || params.ref_duration != old.ref_duration
        {
            self.motion = None;
        }
        self.params = params;
        Ok(())
    }

    /// The wrapped robot model.
    pub fn model(&self) -> &R {
        &self.model
    }

    /// Forget the previous torque, the start posture q₀ and the reference start.
    pub fn reset(&mut self) {
        self.previous_tau = None;
        self.start = None;
        self.motion = None;
        self.sigma_tracker.reset();
    }

    /// Seed the torque the rate limit starts from (bumpless transfer from another
    /// controller holding `tau`); without it the first step after new/reset starts from zero.
    /// Non-finite values are rejected and leave the state unchanged.
    pub fn set_previous_torque(&mut self, tau: &[f64; N]) -> Result<(), ControlError> {
        check_finite(tau, "previous torque")?;
        self.previous_tau = Some(*tau);
        Ok(())
    }

    /// Posture target q₀ captured at the first step (None before it).
    pub fn start_posture(&self) -> Option<[f64; N]> {
        self.start.map(|start| start.posture)
    }

    /// Snapshot of the state carried between steps.
    pub fn state(&self) -> ControllerState<N> {
        ControllerState {
            previous_tau: self.previous_tau,
            posture: self.start.map(|start| start.posture),
            motion: self.motion.map(|motion| (motion.time, motion.minimum_jerk)),
            sigma_tracker: self.sigma_tracker,
        }
    }

    /// Put back a snapshot taken by [`Controller::state`] (or deserialized, which checked
    /// it): the next step continues exactly as it would have after the snapshot
    /// (parameters are not part of the state). Infallible: every `ControllerState` is valid.
    pub fn restore(&mut self, state: &ControllerState<N>) {
        self.previous_tau = state.previous_tau;
        self.start = state.posture.map(|posture| StartState { posture });
        self.motion = state
            .motion
            .map(|(time, minimum_jerk)| MotionStart { time, minimum_jerk });
        self.sigma_tracker = state.sigma_tracker;
    }

    /// Model terms of the last step (for telemetry and tests).
    pub fn terms(&self) -> &Terms<N> {
        &self.terms
    }

    /// One control step at time `t` with step `dt` (used by the torque-rate limit).
    ///
    /// On error `out.tau` holds the previous torque (zero before the first good step),
    /// `out.status` the error code, and every output stays finite.
    pub fn step(
        &mut self,
        t: f64,
        dt: f64,
        input: &Inputs<N>,
        out: &mut Outputs<N>,
    ) -> Result<(), ControlError> {
        #[cfg(target_arch = "x86_64")]
        if crate::encoding::has_avx2() {
            // SAFETY: the CPU has AVX2 (checked at run time just above), the one feature
            // `try_step_avx2` is compiled for.
            let result = unsafe { self.try_step_avx2(t, dt, input, out) };
            return publish_step_outcome(result, self.previous_tau, out);
        }
        self.step_baseline(t, dt, input, out)
    }

    /// [`Self::step`] in the baseline x86-64 encoding whatever the CPU has: the same
    /// results bit for bit (`control/tests/encodings.rs`), for tests and for callers that
    /// must pin the encoding.
    pub fn step_baseline(
        &mut self,
        t: f64,
        dt: f64,
        input: &Inputs<N>,
        out: &mut Outputs<N>,
    ) -> Result<(), ControlError> {
        let result = self.try_step(t, dt, input, out);
        publish_step_outcome(result, self.previous_tau, out)
    }

    /// [`Self::try_step`] in the AVX2 encoding (VEX three-operand forms; the same
    /// operations in the same order, so the same bits: docs/codegen.md §4).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn try_step_avx2(
        &mut self,
        t: f64,
        dt: f64,
        input: &Inputs<N>,
        out: &mut Outputs<N>,
    ) -> Result<(), ControlError> {
        self.try_step(t, dt, input, out)
    }

    #[inline(always)]
    fn reference(
        &self,
        t: f64,
        input: &Inputs<N>,
        motion: &MotionStart,
    ) -> Result<ReferenceSample, ControlError> {
        let params = &self.params;
        let elapsed = t - motion.time;
        let orientation = || normalized_from_wxyz(&params.ref_quat, "ref_quat");
        Ok(match params.reference {
            ReferenceKind::External => {
                check_finite(&input.p_d, "p_d")?;
                check_finite(&input.v_d, "v_d")?;
                check_finite(&input.a_d, "a_d")?;
                ReferenceSample {
                    position: Vector3::from(input.p_d),
                    orientation: normalized_from_wxyz(&input.quat_d, "quat_d")?,
                    twist: Vector6::from(input.v_d),
                    acceleration: Vector6::from(input.a_d),
                }
            }
            ReferenceKind::MinimumJerk => motion.minimum_jerk.sample(elapsed),
            ReferenceKind::Circle => Circle {
                center: Vector3::from(params.ref_center),
                radius: params.ref_radius,
                frequency: params.ref_frequency,
                orientation: orientation()?,
            }
            .sample(elapsed),
            ReferenceKind::FigureEight => FigureEight {
                center: Vector3::from(params.ref_center),
                radius: params.ref_radius,
                frequency: params.ref_frequency,
                orientation: orientation()?,
                amplitude: params.ref_ori_amplitude,
            }
            .sample(elapsed),
        })
    }

    #[inline(always)]
    fn try_step(
        &mut self,
        t: f64,
        dt: f64,
        input: &Inputs<N>,
        out: &mut Outputs<N>,
    ) -> Result<(), ControlError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::InvalidTimeStep(dt));
        }
        check_finite(&[t], "t")?;
        check_finite(&input.q, "q")?;
        check_finite(&input.dq, "dq")?;
        if self.params.use_q_null_input {
            check_finite(&input.q_null, "q_null")?;
        }
        self.model.terms(&input.q, &input.dq, &mut self.terms);
        check_model(&self.terms)?;
        let params = &self.params;
        let terms = &self.terms;

        let position = Vector3::from(terms.position);
        let orientation: UnitQuaternion<f64> = from_column_major_rotation(&terms.rotation);
        let start = match self.start {
            Some(start) => start,
            None => {
                let start = StartState { posture: input.q };
                self.start = Some(start);
                start
            }
        };
        let motion = match self.motion {
            Some(motion) => motion,
            None => {
                let motion = MotionStart {
                    time: t,
                    minimum_jerk: MinimumJerk::new(
                        position,
                        orientation,
                        Vector3::from(params.ref_p),
                        normalized_from_wxyz(&params.ref_quat, "ref_quat")?,
                        params.ref_duration,
                    ),
                };
                self.motion = Some(motion);
                motion
            }
        };
        let reference = self.reference(t, input, &motion)?;

        // Task error e = (p_d − p, log(q_d q⁻¹)) and its rate ė = ẋ_d − Jq̇, clipped, selected.
        let q = SVector::<f64, N>::from(input.q);
        let dq = SVector::<f64, N>::from(input.dq);
        let posture = SVector::<f64, N>::from(if params.use_q_null_input {
            input.q_null
        } else {
            start.posture
        });
        let selection = params.selection();
        // S J: the unselected rows zeroed (one pass over the model's column-major Jacobian).
        let selected_jacobian = SMatrix::<f64, 6, N>::from_fn(|row, col| {
            if selection[row] == 0.0 {
                0.0
            } else {
                terms.jacobian[col][row]
            }
        });
        let selection_vector = Vector6::from(selection);
        let mut position_error = reference.position - position;
        let mut orientation_err = orientation_error(&reference.orientation, &orientation);
        out.err_pos = position_error.norm();
        out.err_ori = orientation_err.norm();
        clip_norm(&mut position_error, params.err_clip_pos);
        clip_norm(&mut orientation_err, params.err_clip_ori);
        let error = crate::reference::stack(position_error, orientation_err)
            .component_mul(&selection_vector);
        let error_rate =
            (reference.twist - selected_jacobian * dq).component_mul(&selection_vector);
        let desired_acceleration = reference.acceleration.component_mul(&selection_vector);
        let jacobian_dot_qdot =
            Vector6::from(terms.jacobian_dot_qdot).component_mul(&selection_vector);

        // Singularity robustness: σ_min of S J and the DLS damping λ²(σ_min).
        let gram = row_gram(&selected_jacobian);
        let sigma_min = self.sigma_tracker.update(&gram, &selection);
        let lambda_squared =
            damping_squared(sigma_min, params.dls_sigma_threshold, params.dls_lambda_max);

        let mass = SMatrix::<f64, N, N>::from_fn(|row, col| terms.mass_matrix[col][row]);
        let gravity = if params.gravity_comp {
            SVector::<f64, N>::from(terms.gravity)
        } else {
            SVector::zeros()
        };
        let coriolis = if params.coriolis_comp {
            SVector::<f64, N>::from(terms.coriolis)
        } else {
            SVector::zeros()
        };
        let kp = Vector6::from(params.kp);
        let kd = Vector6::from(params.effective_kd());
        let kp_joint = SVector::<f64, N>::from(params.kp_joint);
        let kd_joint = SVector::<f64, N>::from(params.kd_joint);
        let acceleration_command =
            laws::task_acceleration_command(&desired_acceleration, &error, &error_rate, &kp, &kd);

        let needs_inertia = !matches!(
            params.law,
            Law::JointPdGravity | Law::JointComputedTorque | Law::ResolvedAcceleration
        ) && (params.law == Law::OperationalSpaceInverseDynamics
            || params.null_projector == NullProjector::DynamicallyConsistent);
        let needs_pseudo_inverse = params.law == Law::ResolvedAcceleration
            || (params.null_projector == NullProjector::Kinematic
                && !matches!(params.law, Law::JointPdGravity | Law::JointComputedTorque));
        let mass_cholesky = if needs_inertia {
            Some(CholeskyFactor::new(&mass).ok_or(ControlError::MassMatrixNotPositiveDefinite)?)
        } else {
            None
        };
        let inertia = match &mass_cholesky {
            Some(mass_cholesky) => Some(OperationalSpaceInertia::compute(
                mass_cholesky,
                &selected_jacobian,
                &selection,
                lambda_squared,
            )?),
            None => None,
        };
        let pseudo_inverse = if needs_pseudo_inverse {
            Some(DampedPseudoInverse::new(&gram, &selection, lambda_squared)?)
        } else {
            None
        };

        let tau0 = posture_torque(&q, &dq, &posture, params.kp_null, params.kd_null);
        let project = |tau0: &SVector<f64, N>| -> SVector<f64, N> {
            let mut projected = match (params.null_projector, &inertia, &pseudo_inverse) {
                (NullProjector::DynamicallyConsistent, Some(inertia), _) => {
                    project_dynamically_consistent(&selected_jacobian, inertia, tau0)
                }
                (NullProjector::Kinematic, _, Some(pseudo_inverse)) => {
                    project_kinematic(&selected_jacobian, pseudo_inverse, tau0)
                }
                _ => SVector::zeros(),
            };
            clamp_nullspace_torque(&mut projected, params.tau_null_max);
            projected
        };
        let tau = match params.law {
            Law::JointPdGravity => {
                laws::joint_pd_gravity(&q, &dq, &posture, &kp_joint, &kd_joint, &gravity)
            }
            Law::JointComputedTorque => laws::joint_computed_torque(
                &q, &dq, &posture, &kp_joint, &kd_joint, &mass, &coriolis, &gravity,
            ),
            Law::CartesianPdGravity => {
                laws::cartesian_pd_gravity(
                    &selected_jacobian,
                    &error,
                    &error_rate,
                    &kp,
                    &kd,
                    &gravity,
                ) + project(&tau0)
            }
            Law::CartesianPdJointDamping => {
                laws::cartesian_pd_joint_damping(
                    &selected_jacobian,
                    &error,
                    &kp,
                    &dq,
                    &kd_joint,
                    &gravity,
                ) + project(&tau0)
            }
            Law::OperationalSpaceInverseDynamics => match &inertia {
                Some(inertia) if params.null_projector == NullProjector::DynamicallyConsistent => {
                    // Law and projector share the factors of M and Λ⁻¹ and their substitutions.
                    let (task, mut null) = laws::operational_space_inverse_dynamics_with_posture(
                        &selected_jacobian,
                        inertia,
                        &acceleration_command,
                        &jacobian_dot_qdot,
                        &coriolis,
                        &gravity,
                        &tau0,
                    );
                    clamp_nullspace_torque(&mut null, params.tau_null_max);
                    task + null
                }
                Some(inertia) => {
                    laws::operational_space_inverse_dynamics(
                        &selected_jacobian,
                        inertia,
                        &acceleration_command,
                        &jacobian_dot_qdot,
                        &coriolis,
                        &gravity,
                    ) + project(&tau0)
                }
                None => return Err(ControlError::TaskInertiaSingular),
            },
            Law::ResolvedAcceleration => match &pseudo_inverse {
                Some(pseudo_inverse) => {
                    let posture_acceleration =
                        posture_torque(&q, &dq, &posture, params.kp_null, params.kd_null);
                    let (task, mut null) = laws::resolved_acceleration(
                        &selected_jacobian,
                        pseudo_inverse,
                        &acceleration_command,
                        &jacobian_dot_qdot,
                        &posture_acceleration,
                        &mass,
                        &coriolis,
                        &gravity,
                    );
                    clamp_nullspace_torque(&mut null, params.tau_null_max);
                    task + null
                }
                None => return Err(ControlError::TaskInertiaSingular),
            },
        };

        let mut tau: [f64; N] = tau.into();
        joint_limit_repulsion(
            &input.q,
            &R::JOINT_LIMITS,
            params.joint_limit_gain,
            params.joint_limit_margin,
            &mut tau,
        );
        // Before the first good step after new/reset the torque was zero (the value the
        // error path holds, and the plant's input before the controller's first output),
        // so the first step is rate-limited from zero unless `set_previous_torque` seeded it.
        let previous = self.previous_tau.unwrap_or([0.0; N]);
        let rate_limited = limit_torque_rate(&mut tau, &previous, &params.tau_rate_max, dt);
        let saturated = saturate_torque(&mut tau, &params.tau_max);
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteModel("tau"));
        }

        out.tau = tau;
        out.p = terms.position;
        out.quat = to_wxyz_positive_w(&orientation);
        out.p_ref = reference.position.into();
        out.quat_ref = to_wxyz_positive_w(&reference.orientation);
        out.sigma_min = sigma_min;
        out.saturated = saturated || rate_limited;
        self.previous_tau = Some(tau);
        Ok(())
    }
}
