//! The multi-task controller: tree model terms → every task's rows (Jacobian row and
//! ẍ_cmd − J̇q̇) → strict hierarchy ([`crate::prioritized_operational_space`]) → gravity
//! and Coriolis compensation → torque-rate limit and saturation, in one allocation-free
//! step (the workspace is allocated by [`MultiTaskController::new`]).

use nalgebra::{UnitQuaternion, Vector3};
use robot_model::{TreeModel, TreeTerms};
use serde::{Deserialize, Serialize};

use crate::cholesky::CholeskyFactor;
use crate::controller::joint_array;
use crate::error::ControlError;
use crate::finite_values::{check_finite, finite_residue};
use crate::limits::{clip_norm, limit_torque_rate, saturate_torque};
use crate::orientation_error::orientation_error;
use crate::prioritized_operational_space::{
    LevelDamping, LevelReport, PrioritizedOperationalSpace,
};
use crate::quaternion::{from_column_major_rotation, normalized_from_wxyz};
use crate::task_hierarchy::{HierarchyError, HierarchySpec, TaskGains, TaskSpace};

/// Desired motion of one task: frame tasks read the pose, twist and acceleration; joint
/// posture tasks read the joint arrays at their joints' indices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference<const N: usize> {
    /// Desired frame position p_d [m].
    pub position: [f64; 3],
    /// Desired frame orientation (w, x, y, z).
    pub quat: [f64; 4],
    /// Desired twist ẋ_d (linear, angular).
    pub twist: [f64; 6],
    /// Desired acceleration ẍ_d (linear, angular).
    pub acceleration: [f64; 6],
    /// Desired joint positions q_d (posture tasks).
    pub joint_position: [f64; N],
    /// Desired joint velocities q̇_d.
    pub joint_velocity: [f64; N],
    /// Desired joint accelerations q̈_d.
    pub joint_acceleration: [f64; N],
}

impl<const N: usize> Default for TaskReference<N> {
    fn default() -> Self {
        TaskReference {
            position: [0.0; 3],
            quat: [1.0, 0.0, 0.0, 0.0],
            twist: [0.0; 6],
            acceleration: [0.0; 6],
            joint_position: [0.0; N],
            joint_velocity: [0.0; N],
            joint_acceleration: [0.0; N],
        }
    }
}

/// Per-task error of the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TaskError {
    /// ‖p_d − p‖ over the controlled linear axes [m] (frame tasks).
    pub position: f64,
    /// ‖log(q_d q⁻¹)‖ over the controlled angular axes [rad] (frame tasks).
    pub orientation: f64,
    /// ‖q_d − q‖ over the task's joints (posture), or the deepest intrusion into a
    /// joint-limit margin (joint-limit avoidance) [rad or m].
    pub joints: f64,
}

/// Everything a [`MultiTaskController`] carries between steps besides its model,
/// hierarchy and parameters: the previous torque (rate limit) and every level's σ_min
/// warm start. Snapshot with [`MultiTaskController::state`], put back with
/// [`MultiTaskController::restore`] (which checks the lengths against its hierarchy).
///
/// Serialized through serde as a [`MultiTaskStateRecord`]; deserializing checks the torque
/// length and that every value is finite.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "MultiTaskStateRecord", try_from = "MultiTaskStateRecord")]
pub struct MultiTaskState<const N: usize> {
    previous_tau: Option<[f64; N]>,
    sigma_direction: Vec<f64>,
    sigma_warm: Vec<bool>,
}

/// The serialized form of a [`MultiTaskState`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MultiTaskStateRecord {
    /// τ of the last step (N values), absent before the first step.
    pub previous_tau: Option<Vec<f64>>,
    /// σ_min inverse-iteration direction of every stacked task row.
    pub sigma_direction: Vec<f64>,
    /// Whether each level's direction is warm.
    pub sigma_warm: Vec<bool>,
}

impl<const N: usize> From<MultiTaskState<N>> for MultiTaskStateRecord {
    fn from(state: MultiTaskState<N>) -> Self {
        MultiTaskStateRecord {
            previous_tau: state.previous_tau.map(Vec::from),
            sigma_direction: state.sigma_direction,
            sigma_warm: state.sigma_warm,
        }
    }
}

impl<const N: usize> TryFrom<MultiTaskStateRecord> for MultiTaskState<N> {
    type Error = ControlError;

    fn try_from(record: MultiTaskStateRecord) -> Result<Self, ControlError> {
        let previous_tau = record
            .previous_tau
            .map(|tau| joint_array(&tau, "previous_tau"))
            .transpose()?;
        if record.sigma_direction.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteState("sigma_direction"));
        }
        Ok(MultiTaskState {
            previous_tau,
            sigma_direction: record.sigma_direction,
            sigma_warm: record.sigma_warm,
        })
    }
}

/// Parameters of the whole controller (the tasks' gains live in the hierarchy).
#[derive(Clone, Debug, PartialEq)]
pub struct MultiTaskParams<const N: usize> {
    /// DLS schedule of every level (same length as the hierarchy's levels).
    pub damping: Vec<LevelDamping>,
    /// Torque saturation |τ_i| ≤ τ_max,i.
    pub tau_max: [f64; N],
    /// Torque-rate limit |τ̇_i| ≤ τ̇_max,i.
    pub tau_rate_max: [f64; N],
    /// Position error clip per task [m].
    pub err_clip_pos: f64,
    /// Orientation error clip per task [rad].
    pub err_clip_ori: f64,
    /// Add g(q).
    pub gravity_comp: bool,
    /// Add c(q, q̇).
    pub coriolis_comp: bool,
}

impl<const N: usize> MultiTaskParams<N> {
    /// No limits, full compensation, `levels` levels damped below σ 0.01 up to λ 0.05.
    pub fn unlimited(levels: usize) -> Self {
        MultiTaskParams {
            damping: vec![
                LevelDamping {
                    sigma_threshold: 0.01,
                    lambda_max: 0.05,
                };
                levels
            ],
            tau_max: [f64::INFINITY; N],
            tau_rate_max: [f64::INFINITY; N],
            err_clip_pos: f64::INFINITY,
            err_clip_ori: f64::INFINITY,
            gravity_comp: true,
            coriolis_comp: true,
        }
    }

    /// Check every value (the name in the error is the FMU parameter's).
    pub fn validate(&self, levels: usize) -> Result<(), ControlError> {
        let invalid = |name, reason| Err(ControlError::InvalidParameter { name, reason });
        if self.damping.len() != levels {
            return invalid("damping", "one DLS schedule per level");
        }
        for level in &self.damping {
            if !(level.sigma_threshold.is_finite() && level.sigma_threshold >= 0.0) {
                return invalid("dls_sigma_threshold", "must be finite and >= 0");
            }
            if !(level.lambda_max.is_finite() && level.lambda_max >= 0.0) {
                return invalid("dls_lambda_max", "must be finite and >= 0");
            }
        }
        if self.tau_max.iter().any(|v| v.is_nan() || *v <= 0.0) {
            return invalid("tau_max", "must be > 0");
        }
        if self.tau_rate_max.iter().any(|v| v.is_nan() || *v <= 0.0) {
            return invalid("tau_rate_max", "must be > 0");
        }
        if self.err_clip_pos.is_nan() || self.err_clip_pos <= 0.0 {
            return invalid("err_clip_pos", "must be > 0");
        }
        if self.err_clip_ori.is_nan() || self.err_clip_ori <= 0.0 {
            return invalid("err_clip_ori", "must be > 0");
        }
        Ok(())
    }
}

/// Outputs of one step (vectors sized once by [`MultiTaskOutputs::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MultiTaskOutputs<const N: usize> {
    /// Joint torque command.
    pub tau: [f64; N],
    /// Error of every task, in hierarchy order.
    pub task_errors: Vec<TaskError>,
    /// σ_min and damping of every level.
    pub levels: Vec<LevelReport>,
    /// Torque-rate limit or saturation was active.
    pub saturated: bool,
    /// Some level that is not over-determined by design (its rows ≤ the joints left by
    /// the levels above) was damped: it is singular, out of reach or conflicts with a
    /// higher level. Per-level damping is in `levels`.
    pub damped: bool,
    /// 0 ok, else the [`ControlError::status_code`] of the failed step.
    pub status: i32,
}

impl<const N: usize> MultiTaskOutputs<N> {
    /// Outputs for `tasks` tasks in `levels` levels.
    pub fn new(tasks: usize, levels: usize) -> Self {
        MultiTaskOutputs {
            tau: [0.0; N],
            task_errors: vec![TaskError::default(); tasks],
            levels: vec![LevelReport::default(); levels],
            saturated: false,
            damped: false,
            status: 0,
        }
    }
}

/// One task as the step evaluates it (spec flattened, rows located).
#[derive(Clone, Debug)]
struct CompiledTask {
    space: TaskSpace,
    gains: TaskGains,
    /// √weight, the row scale.
    row_scale: f64,
    /// First stacked row.
    first_row: usize,
}

/// Prioritised multi-task controller for a tree model `R` with `N` joints, `F` frames.
#[derive(Clone, Debug)]
pub struct MultiTaskController<R: TreeModel<N, F>, const N: usize, const F: usize> {
    model: R,
    spec: HierarchySpec,
    params: MultiTaskParams<N>,
    tasks: Vec<CompiledTask>,
    references: Vec<TaskReference<N>>,
    hierarchy: PrioritizedOperationalSpace<N>,
    terms: TreeTerms<N, F>,
    /// The factor of M, refactored in place every step inside the tree's envelope.
    mass_factor: CholeskyFactor<N>,
    jacobian_rows: Vec<f64>,
    rhs: Vec<f64>,
    active: Vec<bool>,
    previous_tau: Option<[f64; N]>,
}

#[inline(always)]
fn check_model<const N: usize, const F: usize>(
    terms: &TreeTerms<N, F>,
) -> Result<(), ControlError> {
    // Every term finite (the common case) in one pass; only a failing step looks for
    // the term to name.
    let mut residue = finite_residue(terms.mass_matrix.as_flattened())
        + finite_residue(&terms.coriolis)
        + finite_residue(&terms.gravity)
        + finite_residue(terms.jacobian_dot_qdot.as_flattened());
    for frame in 0..F {
        let pose = &terms.poses[frame];
        residue += finite_residue(&pose.position)
            + finite_residue(pose.rotation.as_flattened())
            + finite_residue(terms.jacobians[frame].as_flattened());
    }
    if residue == 0.0 {
        return Ok(());
    }
    let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
    for pose in &terms.poses {
        if !finite(&pose.position) || !pose.rotation.iter().all(|c| finite(c)) {
            return Err(ControlError::NonFiniteModel("forward_kinematics"));
        }
    }
    for frame in 0..F {
        if !terms.jacobians[frame].iter().all(|c| finite(c))
            || !finite(&terms.jacobian_dot_qdot[frame])
        {
            return Err(ControlError::NonFiniteModel("jacobian"));
        }
    }
    if !terms.mass_matrix.iter().all(|c| finite(c)) {
        return Err(ControlError::NonFiniteModel("mass_matrix"));
    }
    if !finite(&terms.coriolis) || !finite(&terms.gravity) {
        return Err(ControlError::NonFiniteModel("coriolis/gravity"));
    }
    Ok(())
}

impl<R: TreeModel<N, F>, const N: usize, const F: usize> MultiTaskController<R, N, F> {
    /// Controller for a validated hierarchy and parameters.
    pub fn new(
        model: R,
        spec: HierarchySpec,
        params: MultiTaskParams<N>,
    ) -> Result<Self, HierarchyError> {
        spec.validate(N, F)?;
        params
            .validate(spec.levels.len())
            .map_err(|error| HierarchyError::BadValue {
                task: "controller parameters".to_owned(),
                what: match error {
                    ControlError::InvalidParameter { reason, .. } => reason,
                    _ => "invalid",
                },
            })?;
        let hierarchy = PrioritizedOperationalSpace::new(&spec.level_rows()).map_err(|_| {
            HierarchyError::NoLevels // unreachable after validate: levels and rows exist
        })?;
        let mut tasks = Vec::new();
        let mut row = 0;
        for task in spec.tasks() {
            tasks.push(CompiledTask {
                space: task.space.clone(),
                gains: task.gains,
                row_scale: task.weight.sqrt(),
                first_row: row,
            });
            row += task.space.rows();
        }
        let rows = hierarchy.rows();
        let mut jacobian_rows = vec![0.0; rows * N];
        let mut active = vec![false; rows];
        // Where each row's nonzeros can be: a joint task's row at its joint, a frame
        // task's anywhere.
        let mut row_supports = vec![(0, N); rows];
        for task in &tasks {
            if let TaskSpace::JointPosture { joints }
            | TaskSpace::JointLimitAvoidance { joints, .. } = &task.space
            {
                for (offset, &joint) in joints.iter().enumerate() {
                    let row = task.first_row + offset;
                    row_supports[row] = (joint, joint + 1);
                    if matches!(task.space, TaskSpace::JointPosture { .. }) {
                        jacobian_rows[row * N + joint] = task.row_scale;
                        active[row] = true;
                    }
                }
            }
        }
        let mut hierarchy = hierarchy;
        hierarchy
            .set_row_supports(&row_supports)
            .map_err(|_| HierarchyError::NoLevels)?; // unreachable: one support per row
        Ok(MultiTaskController {
            model,
            references: vec![TaskReference::default(); tasks.len()],
            tasks,
            spec,
            params,
            hierarchy,
            terms: TreeTerms::default(),
            mass_factor: CholeskyFactor::identity_in_envelope(&CholeskyFactor::<N>::tree_envelope(
                &R::JOINT_PARENTS,
            )),
            jacobian_rows,
            rhs: vec![0.0; rows],
            active,
            previous_tau: None,
        })
    }

    /// The hierarchy this controller runs.
    pub fn spec(&self) -> &HierarchySpec {
        &self.spec
    }

    /// Outputs sized for this hierarchy.
    pub fn new_outputs(&self) -> MultiTaskOutputs<N> {
        MultiTaskOutputs::new(self.tasks.len(), self.hierarchy.levels())
    }

    /// Current parameters.
    pub fn params(&self) -> &MultiTaskParams<N> {
        &self.params
    }

    /// Replace the parameters; rejected sets leave the old ones.
    pub fn set_params(&mut self, params: MultiTaskParams<N>) -> Result<(), ControlError> {
        params.validate(self.hierarchy.levels())?;
        self.params = params;
        Ok(())
    }

    /// Tune the gains of task `task` (hierarchy order); rejected gains leave the old ones.
    pub fn set_gains(&mut self, task: usize, gains: TaskGains) -> Result<(), ControlError> {
        let finite = gains
            .kp
            .iter()
            .chain(&gains.kd)
            .all(|g| g.is_finite() && *g >= 0.0);
        match self.tasks.get_mut(task) {
            Some(compiled) if finite => {
                compiled.gains = gains;
                Ok(())
            }
            Some(_) => Err(ControlError::InvalidParameter {
                name: "kp/kd",
                reason: "gains must be finite and non-negative",
            }),
            None => Err(ControlError::InvalidParameter {
                name: "task",
                reason: "no task with this index",
            }),
        }
    }

    /// Gains of task `task`.
    pub fn gains(&self, task: usize) -> Option<TaskGains> {
        self.tasks.get(task).map(|t| t.gains)
    }

    /// The references of every task (hierarchy order), written by the caller each step.
    pub fn references_mut(&mut self) -> &mut [TaskReference<N>] {
        &mut self.references
    }

    /// The references of every task.
    pub fn references(&self) -> &[TaskReference<N>] {
        &self.references
    }

    /// The hierarchy's workspace (per-level torques of the last step, for tests).
    pub fn hierarchy(&self) -> &PrioritizedOperationalSpace<N> {
        &self.hierarchy
    }

    /// Model terms of the last step.
    pub fn terms(&self) -> &TreeTerms<N, F> {
        &self.terms
    }

    /// The wrapped model.
    pub fn model(&self) -> &R {
        &self.model
    }

    /// Forget the previous torque and the σ_min warm starts.
    pub fn reset(&mut self) {
        self.previous_tau = None;
        self.hierarchy.reset();
    }

    /// Snapshot of the state carried between steps (previous torque, σ_min warm starts).
    pub fn state(&self) -> MultiTaskState<N> {
        let (directions, warm) = self.hierarchy.warm_start();
        MultiTaskState {
            previous_tau: self.previous_tau,
            sigma_direction: directions.to_vec(),
            sigma_warm: warm.to_vec(),
        }
    }

    /// [`MultiTaskController::state`] into `state`, allocation-free once `state` has this
    /// controller's sizes (the FMU commits a state every step).
    pub fn state_into(&self, state: &mut MultiTaskState<N>) {
        let (directions, warm) = self.hierarchy.warm_start();
        state.previous_tau = self.previous_tau;
        state.sigma_direction.clear();
        state.sigma_direction.extend_from_slice(directions);
        state.sigma_warm.clear();
        state.sigma_warm.extend_from_slice(warm);
    }

    /// Put back a snapshot of [`MultiTaskController::state`]: the next step continues
    /// exactly as after the snapshot. The snapshot's lengths must fit this controller's
    /// hierarchy (a deserialized one may come from another); on error nothing changes.
    pub fn restore(&mut self, state: &MultiTaskState<N>) -> Result<(), ControlError> {
        self.hierarchy
            .restore_warm_start(&state.sigma_direction, &state.sigma_warm)?;
        self.previous_tau = state.previous_tau;
        Ok(())
    }

    /// One control step at time `t` with step `dt` (the torque-rate limit's).
    ///
    /// On error `out.tau` holds the previous torque (zero before the first good step),
    /// `out.status` the error code, and every output stays finite.
    pub fn step(
        &mut self,
        dt: f64,
        q: &[f64; N],
        dq: &[f64; N],
        out: &mut MultiTaskOutputs<N>,
    ) -> Result<(), ControlError> {
        #[cfg(target_arch = "x86_64")]
        if crate::encoding::has_avx2() {
            // SAFETY: the CPU has AVX2 (checked at run time just above), the one feature
            // `try_step_avx2` is compiled for.
            let result = unsafe { self.try_step_avx2(dt, q, dq, out) };
            return crate::io::publish_step_outcome(result, self.previous_tau, out);
        }
        self.step_baseline(dt, q, dq, out)
    }

    /// [`Self::step`] in the baseline x86-64 encoding whatever the CPU has: the same
    /// results bit for bit (`control/tests/encodings.rs`), for tests and for callers that
    /// must pin the encoding.
    pub fn step_baseline(
        &mut self,
        dt: f64,
        q: &[f64; N],
        dq: &[f64; N],
        out: &mut MultiTaskOutputs<N>,
    ) -> Result<(), ControlError> {
        let result = self.try_step(dt, q, dq, out);
        crate::io::publish_step_outcome(result, self.previous_tau, out)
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
        dt: f64,
        q: &[f64; N],
        dq: &[f64; N],
        out: &mut MultiTaskOutputs<N>,
    ) -> Result<(), ControlError> {
        self.try_step(dt, q, dq, out)
    }

    /// Fill the stacked rows of every task (J row scaled, ẍ_cmd − J̇q̇ scaled, activity).
    #[inline(always)]
    fn task_rows(
        &mut self,
        q: &[f64; N],
        dq: &[f64; N],
        out: &mut MultiTaskOutputs<N>,
    ) -> Result<(), ControlError> {
        let terms = &self.terms;
        for (index, task) in self.tasks.iter().enumerate() {
            let reference = &self.references[index];
            let scale = task.row_scale;
            let mut row = task.first_row;
            let mut report = TaskError::default();
            match &task.space {
                TaskSpace::Pose { .. }
                | TaskSpace::Position { .. }
                | TaskSpace::Orientation { .. } => {
                    let Some((frame, mask)) = task.space.frame_axes() else {
                        continue;
                    };
                    check_finite(&reference.position, "p_d")?;
                    check_finite(&reference.twist, "v_d")?;
                    check_finite(&reference.acceleration, "a_d")?;
                    let pose = &terms.poses[frame];
                    let jacobian = &terms.jacobians[frame];
                    let mut position_error =
                        Vector3::from(reference.position) - Vector3::from(pose.position);
                    let mut orientation_err = if mask[3..].iter().any(|&m| m) {
                        let desired = normalized_from_wxyz(&reference.quat, "quat_d")?;
                        let actual: UnitQuaternion<f64> =
                            from_column_major_rotation(&pose.rotation);
                        orientation_error(&desired, &actual)
                    } else {
                        Vector3::zeros()
                    };
                    let masked_norm = |v: &Vector3<f64>, offset: usize| {
                        (0..3)
                            .filter(|&a| mask[offset + a])
                            .map(|a| v[a] * v[a])
                            .sum::<f64>()
                            .sqrt()
                    };
                    report.position = masked_norm(&position_error, 0);
                    report.orientation = masked_norm(&orientation_err, 3);
                    clip_norm(&mut position_error, self.params.err_clip_pos);
                    clip_norm(&mut orientation_err, self.params.err_clip_ori);
                    for axis in (0..6).filter(|&a| mask[a]) {
                        let jacobian_row = &mut self.jacobian_rows[row * N..(row + 1) * N];
                        let mut velocity = 0.0;
                        for (joint, value) in jacobian_row.iter_mut().enumerate() {
                            let element = jacobian[joint][axis];
                            velocity += element * dq[joint];
                            *value = scale * element;
                        }
                        let error = if axis < 3 {
                            position_error[axis]
                        } else {
                            orientation_err[axis - 3]
                        };
                        let command = reference.acceleration[axis]
                            + task.gains.kd[axis] * (reference.twist[axis] - velocity)
                            + task.gains.kp[axis] * error;
                        self.rhs[row] = scale * (command - terms.jacobian_dot_qdot[frame][axis]);
                        self.active[row] = true;
                        row += 1;
                    }
                }
                TaskSpace::JointPosture { joints } => {
                    // The rows (√weight at the joint) and their activity are constant: set
                    // once by `new`.
                    let mut squared = 0.0;
                    for &joint in joints {
                        let error = reference.joint_position[joint] - q[joint];
                        squared += error * error;
                        let command = reference.joint_acceleration[joint]
                            + task.gains.kd[0] * (reference.joint_velocity[joint] - dq[joint])
                            + task.gains.kp[0] * error;
                        if !command.is_finite() {
                            return Err(ControlError::NonFiniteInput("q_d"));
                        }
                        self.rhs[row] = scale * command;
                        row += 1;
                    }
                    report.joints = squared.sqrt();
                }
                TaskSpace::JointLimitAvoidance { joints, margin } => {
                    let mut deepest: f64 = 0.0;
                    for &joint in joints {
                        let limit = R::JOINT_LIMITS[joint];
                        let lower = limit.lower + margin;
                        let upper = limit.upper - margin;
                        // The boundary the joint is pushed back to, when inside a margin.
                        let boundary = if q[joint] < lower {
                            Some(lower)
                        } else if q[joint] > upper {
                            Some(upper)
                        } else {
                            None
                        };
                        let jacobian_row = &mut self.jacobian_rows[row * N..(row + 1) * N];
                        jacobian_row.iter_mut().for_each(|v| *v = 0.0);
                        match boundary {
                            Some(boundary) if boundary.is_finite() => {
                                let intrusion = boundary - q[joint];
                                deepest = deepest.max(intrusion.abs());
                                jacobian_row[joint] = scale;
                                self.rhs[row] = scale
                                    * (task.gains.kp[0] * intrusion - task.gains.kd[0] * dq[joint]);
                                self.active[row] = true;
                            }
                            _ => {
                                self.rhs[row] = 0.0;
                                self.active[row] = false;
                            }
                        }
                        row += 1;
                    }
                    report.joints = deepest;
                }
            }
            out.task_errors[index] = report;
        }
        Ok(())
    }

    #[inline(always)]
    fn try_step(
        &mut self,
        dt: f64,
        q: &[f64; N],
        dq: &[f64; N],
        out: &mut MultiTaskOutputs<N>,
    ) -> Result<(), ControlError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::InvalidTimeStep(dt));
        }
        check_finite(q, "q")?;
        check_finite(dq, "dq")?;
        if out.task_errors.len() != self.tasks.len() || out.levels.len() != self.hierarchy.levels()
        {
            return Err(ControlError::InvalidParameter {
                name: "outputs",
                reason: "outputs not sized for this hierarchy (use new_outputs)",
            });
        }
        self.model.tree_terms(q, dq, &mut self.terms);
        check_model(&self.terms)?;
        self.task_rows(q, dq, out)?;
        // Factored inside M's envelope: branches that meet at the fixed base cost nothing.
        // Refactored in place inside M's envelope (a chain: dense; a tree: block by block
        // at fixed sizes), so branches that meet at the fixed base cost nothing between
        // them and no factor is copied.
        if !self
            .mass_factor
            .refactor_from_columns(&self.terms.mass_matrix)
        {
            return Err(ControlError::MassMatrixNotPositiveDefinite);
        }
        let task_torque = self.hierarchy.solve(
            &self.mass_factor,
            &self.jacobian_rows,
            &self.rhs,
            &self.active,
            &self.params.damping,
        )?;
        let mut tau: [f64; N] = std::array::from_fn(|i| {
            let mut value = task_torque[i];
            if self.params.gravity_comp {
                value += self.terms.gravity[i];
            }
            if self.params.coriolis_comp {
                value += self.terms.coriolis[i];
            }
            value
        });
        let previous = self.previous_tau.unwrap_or([0.0; N]);
        let rate_limited = limit_torque_rate(&mut tau, &previous, &self.params.tau_rate_max, dt);
        let saturated = saturate_torque(&mut tau, &self.params.tau_max);
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteModel("tau"));
        }
        out.tau = tau;
        out.levels.copy_from_slice(self.hierarchy.reports());
        // A level counts as degraded when it is damped although it has no more rows than
        // the joints its higher levels leave (a whole-body posture below two 6-D tasks is
        // rank-deficient by design and is not reported).
        let mut remaining = N;
        out.damped = false;
        for (level, report) in out.levels.iter().enumerate() {
            let rows = self.hierarchy.level_range(level).len();
            if report.damping_squared > 0.0 && rows <= remaining {
                out.damped = true;
            }
            remaining = remaining.saturating_sub(rows);
        }
        out.saturated = saturated || rate_limited;
        self.previous_tau = Some(tau);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_one_pass_finiteness_check_names_the_same_term() {
        let mut terms = TreeTerms::<3, 2>::default();
        terms.poses[1].rotation[2][1] = 0.5;
        terms.mass_matrix[1][2] = 2.0;
        assert_eq!(check_model(&terms), Ok(()));
        let named = |mutate: &dyn Fn(&mut TreeTerms<3, 2>)| {
            let mut bad = terms;
            mutate(&mut bad);
            check_model(&bad)
        };
        let model = |name| Err(ControlError::NonFiniteModel(name));
        assert_eq!(
            named(&|t| t.poses[1].position[0] = f64::NAN),
            model("forward_kinematics")
        );
        assert_eq!(
            named(&|t| t.poses[0].rotation[1][1] = f64::INFINITY),
            model("forward_kinematics")
        );
        assert_eq!(
            named(&|t| t.jacobians[1][2][5] = f64::NEG_INFINITY),
            model("jacobian")
        );
        assert_eq!(
            named(&|t| t.jacobian_dot_qdot[0][3] = f64::NAN),
            model("jacobian")
        );
        assert_eq!(
            named(&|t| t.mass_matrix[2][0] = f64::NAN),
            model("mass_matrix")
        );
        assert_eq!(
            named(&|t| t.coriolis[1] = f64::INFINITY),
            model("coriolis/gravity")
        );
        assert_eq!(
            named(&|t| t.gravity[2] = f64::NAN),
            model("coriolis/gravity")
        );
        assert_eq!(check_finite(&[1.0, -0.0, 1e308], "q"), Ok(()));
        assert_eq!(
            check_finite(&[1.0, f64::INFINITY], "q"),
            Err(ControlError::NonFiniteInput("q"))
        );
    }
}
