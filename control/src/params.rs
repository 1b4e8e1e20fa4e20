//! Every gain and option of the controller, as plain `Copy` data with defaults and
//! validation. Field names are the FMU variable names of `docs/architecture.md`.

use robot_model::JointLimit;

use crate::error::ControlError;

/// Control law (FMU `law`). The equations are in `docs/control.md` and in each law's module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// 0: joint PD + gravity, τ = g + K_Pj(q₀ − q) − K_Dj q̇.
    JointPdGravity,
    /// 1: joint computed torque, τ = M(K_Pj(q₀ − q) − K_Dj q̇) + c + g.
    JointComputedTorque,
    /// 2: Cartesian PD + gravity, τ = g + Jᵀ(K_P x̃ + K_D(ẋ_d − Jq̇)).
    CartesianPdGravity,
    /// 3: Cartesian PD + gravity with damping at the joints, τ = g + JᵀK_P x̃ − K_Dj q̇.
    CartesianPdJointDamping,
    /// 4: operational-space inverse dynamics (Khatib), the default.
    OperationalSpaceInverseDynamics,
    /// 5: resolved acceleration + joint computed torque.
    ResolvedAcceleration,
}

impl Law {
    /// Law from its FMU integer; `None` when out of range.
    pub fn from_index(index: i32) -> Option<Law> {
        Some(match index {
            0 => Law::JointPdGravity,
            1 => Law::JointComputedTorque,
            2 => Law::CartesianPdGravity,
            3 => Law::CartesianPdJointDamping,
            4 => Law::OperationalSpaceInverseDynamics,
            5 => Law::ResolvedAcceleration,
            _ => return None,
        })
    }
}

/// Which task-space coordinates are controlled (FMU `task`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskKind {
    /// 0: 6-D pose (position and orientation).
    Pose,
    /// 1: 3-D position only.
    Position,
}

impl TaskKind {
    /// Task from its FMU integer; `None` when out of range.
    pub fn from_index(index: i32) -> Option<TaskKind> {
        match index {
            0 => Some(TaskKind::Pose),
            1 => Some(TaskKind::Position),
            _ => None,
        }
    }
}

/// Source of the desired pose, twist and acceleration (FMU `reference`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceKind {
    /// 0: the inputs `p_d`, `quat_d`, `v_d`, `a_d`.
    External,
    /// 1: minimum-jerk from the start pose to `ref_p`/`ref_quat` over `ref_duration`.
    MinimumJerk,
    /// 2: circle about `ref_center` in the base x–y plane, orientation `ref_quat`.
    Circle,
    /// 3: figure-eight about `ref_center` with an oscillating orientation.
    FigureEight,
}

impl ReferenceKind {
    /// Reference from its FMU integer; `None` when out of range.
    pub fn from_index(index: i32) -> Option<ReferenceKind> {
        Some(match index {
            0 => ReferenceKind::External,
            1 => ReferenceKind::MinimumJerk,
            2 => ReferenceKind::Circle,
            3 => ReferenceKind::FigureEight,
            _ => return None,
        })
    }
}

/// Nullspace projector for the posture torque (FMU `null_projector`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NullProjector {
    /// 0: dynamically consistent, N = I − Jᵀ J̄ᵀ with J̄ = M⁻¹JᵀΛ.
    DynamicallyConsistent,
    /// 1: kinematic, N = I − Jᵀ J#ᵀ with J# = Jᵀ(JJᵀ)⁻¹.
    Kinematic,
}

impl NullProjector {
    /// Projector from its FMU integer; `None` when out of range.
    pub fn from_index(index: i32) -> Option<NullProjector> {
        match index {
            0 => Some(NullProjector::DynamicallyConsistent),
            1 => Some(NullProjector::Kinematic),
            _ => None,
        }
    }
}

/// All controller parameters. Task-space vectors are (x, y, z, rx, ry, rz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<const N: usize> {
    /// Control law.
    pub law: Law,
    /// Controlled task coordinates.
    pub task: TaskKind,
    /// Extra axis-selection mask on top of `task` (false = axis not controlled).
    pub axis_mask: [bool; 6],
    /// Reference source.
    pub reference: ReferenceKind,
    /// Minimum-jerk target position [m]; circle/figure-eight use `ref_center`.
    pub ref_p: [f64; 3],
    /// Target / constant orientation of the internal references (w, x, y, z).
    pub ref_quat: [f64; 4],
    /// Minimum-jerk duration [s].
    pub ref_duration: f64,
    /// Circle / figure-eight centre [m].
    pub ref_center: [f64; 3],
    /// Circle radius / figure-eight half-width [m].
    pub ref_radius: f64,
    /// Circle / figure-eight frequency [Hz].
    pub ref_frequency: f64,
    /// Figure-eight orientation oscillation amplitude about the tool z axis [rad].
    pub ref_ori_amplitude: f64,
    /// Task stiffness K_P per axis [1/s² for the acceleration-level laws 4, 5; N/m or N·m/rad
    /// for the Cartesian PD laws 2, 3]. The default 400 suits laws 4, 5; for laws 2, 3 on
    /// arm7 at 1 kHz it is too stiff for the wrist (use ≈ 400 N/m, 10 N·m/rad; docs/control.md).
    pub kp: [f64; 6],
    /// Task damping K_D per axis (used when `use_damping_ratio` is false) [1/s for laws 4, 5;
    /// N·s/m, N·m·s/rad for law 2, where the sampled loop needs (JᵀK_D J)_ii Δt / M_ii < 2].
    pub kd: [f64; 6],
    /// Damping ratio ζ per axis (used when `use_damping_ratio` is true).
    pub zeta: [f64; 6],
    /// K_D = 2ζ√K_P when true (critical damping with the default ζ = 1 for laws 4, 5; in
    /// laws 2, 3 K_P is a stiffness, so this is critical only for a unit task inertia).
    pub use_damping_ratio: bool,
    /// Joint stiffness of the joint-space laws.
    pub kp_joint: [f64; N],
    /// Joint damping of the joint-space laws and of law 3 [N·m·s/rad in laws 0, 3; 1/s in
    /// law 1]. The default 20 suits law 1; laws 0, 3 on arm7 at 1 kHz need ≈ 2 on the wrist.
    pub kd_joint: [f64; N],
    /// Posture stiffness K_q of the nullspace task.
    pub kp_null: f64,
    /// Posture damping K_q̇ of the nullspace task.
    pub kd_null: f64,
    /// Nullspace projector.
    pub null_projector: NullProjector,
    /// Largest |component| of the projected nullspace torque [N·m] (scaled as a vector).
    pub tau_null_max: f64,
    /// σ_min below which damped least squares starts damping.
    pub dls_sigma_threshold: f64,
    /// Damping λ at σ_min = 0.
    pub dls_lambda_max: f64,
    /// Joint torque saturation [N·m] (default: URDF effort limits).
    pub tau_max: [f64; N],
    /// Joint torque-rate limit [N·m/s].
    pub tau_rate_max: [f64; N],
    /// Largest position error fed to the law [m].
    pub err_clip_pos: f64,
    /// Largest orientation error fed to the law [rad].
    pub err_clip_ori: f64,
    /// Add gravity compensation g(q).
    pub gravity_comp: bool,
    /// Add Coriolis/centrifugal compensation c(q, q̇).
    pub coriolis_comp: bool,
    /// Stiffness of the repulsive term near joint position limits [N·m/rad].
    pub joint_limit_gain: f64,
    /// Distance from a joint limit where the repulsion starts [rad].
    pub joint_limit_margin: f64,
    /// Use the `q_null` input as posture target q₀ instead of q at start.
    pub use_q_null_input: bool,
}

impl<const N: usize> Default for Params<N> {
    fn default() -> Self {
        Params {
            law: Law::OperationalSpaceInverseDynamics,
            task: TaskKind::Pose,
            axis_mask: [true; 6],
            reference: ReferenceKind::External,
            ref_p: [0.0; 3],
            ref_quat: [1.0, 0.0, 0.0, 0.0],
            ref_duration: 2.0,
            ref_center: [0.0; 3],
            ref_radius: 0.1,
            ref_frequency: 0.2,
            ref_ori_amplitude: 0.3,
            kp: [400.0; 6],
            kd: [40.0; 6],
            zeta: [1.0; 6],
            use_damping_ratio: true,
            kp_joint: [100.0; N],
            kd_joint: [20.0; N],
            kp_null: 10.0,
            kd_null: 5.0,
            null_projector: NullProjector::DynamicallyConsistent,
            tau_null_max: 20.0,
            dls_sigma_threshold: 0.04,
            dls_lambda_max: 0.1,
            tau_max: [f64::INFINITY; N],
            tau_rate_max: [f64::INFINITY; N],
            err_clip_pos: 0.2,
            err_clip_ori: 1.0,
            gravity_comp: true,
            coriolis_comp: true,
            joint_limit_gain: 0.0,
            joint_limit_margin: 0.1,
            use_q_null_input: false,
        }
    }
}

impl<const N: usize> Params<N> {
    /// Defaults with the torque saturation taken from the URDF effort limits.
    pub fn with_effort_limits(limits: &[JointLimit; N]) -> Self {
        let mut params = Params::default();
        for (tau_max, limit) in params.tau_max.iter_mut().zip(limits) {
            *tau_max = if limit.effort > 0.0 {
                limit.effort
            } else {
                f64::INFINITY
            };
        }
        params
    }

    /// Task damping K_D actually used: 2ζ√K_P (damping ratio) or `kd` (direct).
    pub fn effective_kd(&self) -> [f64; 6] {
        if self.use_damping_ratio {
            std::array::from_fn(|axis| 2.0 * self.zeta[axis] * self.kp[axis].max(0.0).sqrt())
        } else {
            self.kd
        }
    }

    /// Diagonal of the selection matrix S (1 = controlled axis) from `task` and `axis_mask`.
    pub fn selection(&self) -> [f64; 6] {
        std::array::from_fn(|axis| {
            let in_task = match self.task {
                TaskKind::Pose => true,
                TaskKind::Position => axis < 3,
            };
            if in_task && self.axis_mask[axis] {
                1.0
            } else {
                0.0
            }
        })
    }

    /// Check every range; the first violation is returned as a typed error.
    pub fn validate(&self) -> Result<(), ControlError> {
        fn non_negative(name: &'static str, values: &[f64]) -> Result<(), ControlError> {
            if values.iter().all(|v| v.is_finite() && *v >= 0.0) {
                Ok(())
            } else {
                Err(ControlError::InvalidParameter {
                    name,
                    reason: "must be finite and >= 0",
                })
            }
        }
        fn positive_or_infinite(name: &'static str, values: &[f64]) -> Result<(), ControlError> {
            if values.iter().all(|v| !v.is_nan() && *v > 0.0) {
                Ok(())
            } else {
                Err(ControlError::InvalidParameter {
                    name,
                    reason: "must be > 0 (infinity disables the limit)",
                })
            }
        }
        fn finite(name: &'static str, values: &[f64]) -> Result<(), ControlError> {
            if values.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(ControlError::InvalidParameter {
                    name,
                    reason: "must be finite",
                })
            }
        }
        non_negative("kp", &self.kp)?;
        non_negative("kd", &self.kd)?;
        non_negative("zeta", &self.zeta)?;
        non_negative("kp_joint", &self.kp_joint)?;
        non_negative("kd_joint", &self.kd_joint)?;
        non_negative("kp_null", &[self.kp_null])?;
        non_negative("kd_null", &[self.kd_null])?;
        if self.tau_null_max.is_nan() || self.tau_null_max < 0.0 {
            return Err(ControlError::InvalidParameter {
                name: "tau_null_max",
                reason: "must be >= 0 (infinity disables the clamp)",
            });
        }
        positive_or_infinite("dls_sigma_threshold", &[self.dls_sigma_threshold])?;
        non_negative("dls_lambda_max", &[self.dls_lambda_max])?;
        positive_or_infinite("tau_max", &self.tau_max)?;
        positive_or_infinite("tau_rate_max", &self.tau_rate_max)?;
        positive_or_infinite("err_clip_pos", &[self.err_clip_pos])?;
        positive_or_infinite("err_clip_ori", &[self.err_clip_ori])?;
        non_negative("joint_limit_gain", &[self.joint_limit_gain])?;
        non_negative("joint_limit_margin", &[self.joint_limit_margin])?;
        finite("ref_p", &self.ref_p)?;
        finite("ref_center", &self.ref_center)?;
        finite("ref_quat", &self.ref_quat)?;
        non_negative("ref_radius", &[self.ref_radius])?;
        non_negative("ref_frequency", &[self.ref_frequency])?;
        finite("ref_ori_amplitude", &[self.ref_ori_amplitude])?;
        if !(self.ref_duration.is_finite() && self.ref_duration > 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "ref_duration",
                reason: "must be finite and > 0",
            });
        }
        let quat_norm_squared: f64 = self.ref_quat.iter().map(|c| c * c).sum();
        if quat_norm_squared.sqrt() < crate::quaternion::MIN_QUATERNION_NORM {
            return Err(ControlError::InvalidParameter {
                name: "ref_quat",
                reason: "must be a non-zero quaternion",
            });
        }
        if self.selection().iter().all(|s| *s == 0.0) {
            return Err(ControlError::InvalidParameter {
                name: "axis_mask",
                reason: "selects no task axis",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_critically_damped() {
        let params = Params::<7>::default();
        assert_eq!(params.validate(), Ok(()));
        assert_eq!(params.effective_kd(), [40.0; 6]);
    }

    #[test]
    fn bad_values_are_rejected_by_name() {
        let mut params = Params::<2>::default();
        params.kp[3] = -1.0;
        assert!(matches!(
            params.validate(),
            Err(ControlError::InvalidParameter { name: "kp", .. })
        ));
        let mut params = Params::<2>::default();
        params.tau_max[1] = f64::NAN;
        assert!(matches!(
            params.validate(),
            Err(ControlError::InvalidParameter {
                name: "tau_max",
                ..
            })
        ));
        let params = Params::<2> {
            ref_quat: [0.0; 4],
            ..Default::default()
        };
        assert!(matches!(
            params.validate(),
            Err(ControlError::InvalidParameter {
                name: "ref_quat",
                ..
            })
        ));
    }

    #[test]
    fn position_task_selects_linear_axes() {
        let mut params = Params::<2> {
            task: TaskKind::Position,
            ..Default::default()
        };
        params.axis_mask[2] = false;
        assert_eq!(params.selection(), [1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn effort_limits_become_saturation() {
        let limit = JointLimit {
            lower: -1.0,
            upper: 1.0,
            effort: 87.0,
            velocity: 2.0,
        };
        assert_eq!(
            Params::<2>::with_effort_limits(&[limit; 2]).tau_max,
            [87.0; 2]
        );
    }
}
