//! The multi-task controller FMU model: `control::MultiTaskController` evaluated at
//! communication points, with the semantics of the single-task controller FMU (direct
//! feedthrough, lazy evaluation): after the importer sets inputs or parameters the layer
//! asks for the outputs and the model evaluates one step at the current time from the
//! committed controller state; `fmi2DoStep(t, h)` commits that evaluation (previous
//! torque, σ_min warm starts) and advances to t + h. FMU state: the model time fields and
//! the committed controller state, so a restored FMU continues bit for bit.

use crate::config;
use crate::hierarchy_variables::{describe_space, HierarchyVariables};
use crate::robot::{Model, DOF, FRAMES};
use control::quaternion::{from_column_major_rotation, to_wxyz_positive_w};
use control::{
    ControlError, LevelDamping, MultiTaskController, MultiTaskOutputs, MultiTaskParams,
    MultiTaskState, TaskGains, TaskSpace,
};
use fmu::limit_from_fmu;
use fmu::{
    read_real_array, ControllerClock, FmuModel, LazyController, ModelError, ModelInfo, Values,
    VariableTable,
};
use serde::{Deserialize, Serialize};
use std::sync::LazyLock;

static VARIABLES: LazyLock<HierarchyVariables> =
    LazyLock::new(|| HierarchyVariables::new(&crate::spec::hierarchy_spec()));

/// Communication step assumed before the first `fmi2DoStep` [s].
pub const DEFAULT_STEP_SIZE: f64 = 0.001;

/// The hierarchy in one line per level, for the description and documentation.
pub fn hierarchy_summary() -> String {
    crate::spec::hierarchy_spec()
        .levels
        .iter()
        .enumerate()
        .map(|(level, tasks)| {
            format!(
                "level {}: {}",
                level + 1,
                tasks
                    .iter()
                    .map(|t| format!(
                        "{} = {} (weight {})",
                        t.name,
                        describe_space(&t.space),
                        t.weight
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

static INFO: LazyLock<ModelInfo> = LazyLock::new(|| ModelInfo {
    model_name: config::MODEL_IDENTIFIER.to_owned(),
    model_identifier: config::MODEL_IDENTIFIER.to_owned(),
    guid: config::GUID.to_owned(),
    description: format!(
        "Multi-task controller of {} ({DOF} DOF, {FRAMES} task frames, {}): strict task \
         hierarchy in the dynamically consistent prioritised operational-space formulation, \
         per-level damped least squares, torque and rate limits. {}{}",
        config::MODEL_NAME,
        config::MODEL_SOURCE,
        hierarchy_summary(),
        if crate::spec::DESCRIPTION.is_empty() {
            String::new()
        } else {
            format!(" ({})", crate::spec::DESCRIPTION)
        }
    ),
    generation_tool: format!("fmu-hierarchy {}", env!("CARGO_PKG_VERSION")),
    default_step_size: DEFAULT_STEP_SIZE,
    default_stop_time: 1.0,
});

/// The variable layout (shared by every instance).
pub fn hierarchy_variables() -> &'static HierarchyVariables {
    &VARIABLES
}

/// The model of one FMU instance.
#[derive(Clone, Debug)]
pub struct HierarchyModel {
    controller: MultiTaskController<Model, DOF, FRAMES>,
    /// The parameters read from the values (compared with the controller's, so that
    /// unchanged parameters cost no validation and no allocation).
    params: MultiTaskParams<DOF>,
    /// The committed controller state, every evaluation starts from it.
    committed: MultiTaskState<DOF>,
    outputs: MultiTaskOutputs<DOF>,
    /// Communication time, last step and whether the outputs are current.
    clock: ControllerClock,
}

fn real(values: &Values, slot: usize) -> f64 {
    values.real.get(slot).copied().unwrap_or(f64::NAN)
}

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

impl HierarchyModel {
    /// Reads the parameters and gains into the controller (allocation-free unless changed).
    fn apply_parameters(&mut self, values: &Values) -> Result<(), ModelError> {
        let v = hierarchy_variables();
        let tau_max: [f64; DOF] = read_real_array(values, v.tau_max);
        let tau_rate_max: [f64; DOF] = read_real_array(values, v.tau_rate_max);
        self.params.tau_max = tau_max.map(limit_from_fmu);
        self.params.tau_rate_max = tau_rate_max.map(limit_from_fmu);
        self.params.err_clip_pos = limit_from_fmu(real(values, v.err_clip_pos));
        self.params.err_clip_ori = limit_from_fmu(real(values, v.err_clip_ori));
        let damping = LevelDamping {
            sigma_threshold: real(values, v.dls_sigma_threshold),
            lambda_max: real(values, v.dls_lambda_max),
        };
        self.params.damping.iter_mut().for_each(|d| *d = damping);
        self.params.gravity_comp = values.boolean.get(v.gravity_comp).copied().unwrap_or(true);
        self.params.coriolis_comp = values.boolean.get(v.coriolis_comp).copied().unwrap_or(true);
        if self.params != *self.controller.params() {
            self.controller
                .set_params(self.params.clone())
                .map_err(model_error)?;
        }
        for (index, slots) in v.tasks.iter().enumerate() {
            let mut gains = TaskGains {
                kp: [0.0; 6],
                kd: [0.0; 6],
            };
            for (k, value) in values.reals(slots.kp).iter().enumerate() {
                gains.kp[slots.gain_offset + k] = *value;
            }
            for (k, value) in values.reals(slots.kd).iter().enumerate() {
                gains.kd[slots.gain_offset + k] = *value;
            }
            if self.controller.gains(index) != Some(gains) {
                self.controller.set_gains(index, gains).map_err(|_| {
                    ModelError::InvalidParameter {
                        name: format!(
                            "{}.kp/kd",
                            self.controller
                                .spec()
                                .tasks()
                                .nth(index)
                                .map_or("task", |t| t.name.as_str())
                        ),
                        reason: "gains must be finite and non-negative".to_owned(),
                    }
                })?;
            }
        }
        Ok(())
    }

    /// Copies the task inputs into the controller's references.
    fn apply_inputs(&mut self, values: &Values) {
        let v = hierarchy_variables();
        for (index, slots) in v.tasks.iter().enumerate() {
            let joints: &[usize] = match self.controller.spec().tasks().nth(index).map(|t| &t.space)
            {
                Some(TaskSpace::JointPosture { joints }) => joints,
                _ => &[],
            };
            let mut reference = self.controller.references()[index];
            if let Some(p_d) = slots.p_d {
                reference.position = read_real_array(values, p_d);
            }
            if let Some(quat_d) = slots.quat_d {
                reference.quat = read_real_array(values, quat_d);
            }
            if let Some(v_d) = slots.v_d {
                for (k, value) in values.reals(v_d).iter().enumerate() {
                    reference.twist[slots.twist_offset + k] = *value;
                }
            }
            if let Some(a_d) = slots.a_d {
                for (k, value) in values.reals(a_d).iter().enumerate() {
                    reference.acceleration[slots.twist_offset + k] = *value;
                }
            }
            for (target, slots) in [
                (&mut reference.joint_position, slots.q_d),
                (&mut reference.joint_velocity, slots.dq_d),
                (&mut reference.joint_acceleration, slots.ddq_d),
            ] {
                if let Some(slots) = slots {
                    for (k, value) in values.reals(slots).iter().enumerate() {
                        if let Some(&joint) = joints.get(k) {
                            target[joint] = *value;
                        }
                    }
                }
            }
            self.controller.references_mut()[index] = reference;
        }
    }

    fn write_outputs(&self, values: &mut Values) {
        let v = hierarchy_variables();
        let out = &self.outputs;
        values.reals_mut(v.tau).copy_from_slice(&out.tau);
        let terms = self.controller.terms();
        for ((slots, error), task) in v
            .tasks
            .iter()
            .zip(&out.task_errors)
            .zip(self.controller.spec().tasks())
        {
            let set = |values: &mut Values, slot: Option<usize>, value: f64| {
                if let Some(slot) = slot {
                    values.real[slot] = value;
                }
            };
            set(values, slots.err_pos, error.position);
            set(values, slots.err_ori, error.orientation);
            set(values, slots.err_joint, error.joints);
            if let (Some(p), Some(quat), Some((frame, _))) =
                (slots.p, slots.quat, task.space.frame_axes())
            {
                values
                    .reals_mut(p)
                    .copy_from_slice(&terms.poses[frame].position);
                let orientation = from_column_major_rotation(&terms.poses[frame].rotation);
                values
                    .reals_mut(quat)
                    .copy_from_slice(&to_wxyz_positive_w(&orientation));
            }
        }
        for (k, level) in out.levels.iter().enumerate() {
            values.real[v.level_sigma_min.start + k] = level.sigma_min;
            values.boolean[v.level_damped.start + k] = level.damping_squared > 0.0;
        }
        values.boolean[v.saturated] = out.saturated;
        values.boolean[v.damped] = out.damped;
        values.integer[v.status] = out.status;
    }
}

impl LazyController for HierarchyModel {
    fn clock_mut(&mut self) -> &mut ControllerClock {
        &mut self.clock
    }

    /// One step at the clock's time from the committed state; control errors other than
    /// invalid parameters are published through `status` (torque held), not raised.
    fn evaluate_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let v = hierarchy_variables();
        self.apply_parameters(values)?;
        self.apply_inputs(values);
        self.controller
            .restore(&self.committed)
            .map_err(model_error)?;
        let q: [f64; DOF] = read_real_array(values, v.q);
        let dq: [f64; DOF] = read_real_array(values, v.dq);
        let result = self
            .controller
            .step(self.clock.last_step, &q, &dq, &mut self.outputs);
        if let Err(error @ ControlError::InvalidParameter { .. }) = result {
            return Err(model_error(error));
        }
        self.write_outputs(values);
        Ok(())
    }

    /// Keeps the previous torque and the σ_min warm starts of the evaluation.
    fn commit(&mut self) {
        self.controller.state_into(&mut self.committed);
    }
}

/// What a serialized FMU state holds of the multi-task controller model besides the
/// variables: the model's time fields and the committed controller state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HierarchyModelState {
    /// Current communication time as far as the model knows it [s].
    pub time: f64,
    /// Whether the first `fmi2DoStep` has told the start time.
    pub time_known: bool,
    /// Size of the last communication step [s].
    pub last_step: f64,
    /// The committed controller state (its lengths are checked against the hierarchy).
    pub controller: MultiTaskState<DOF>,
}

impl FmuModel for HierarchyModel {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static VariableTable {
        &hierarchy_variables().table
    }

    fn new() -> Self {
        let spec = crate::spec::hierarchy_spec();
        let levels = spec.levels.len();
        let mut params = MultiTaskParams::unlimited(levels);
        params.damping = vec![crate::spec::DAMPING; levels];
        let controller = MultiTaskController::new(Model, spec, params.clone())
            .expect("the task file was validated at build time (checked by a unit test)");
        let committed = controller.state();
        HierarchyModel {
            outputs: controller.new_outputs(),
            controller,
            params,
            committed,
            clock: ControllerClock::new(DEFAULT_STEP_SIZE),
        }
    }

    // initialize, calculate_outputs (τ(t) for the inputs just set), do_step (commit, advance).
    fmu::lazy_controller_steps!();

    type State = HierarchyModelState;

    fn state(&self) -> HierarchyModelState {
        HierarchyModelState {
            time: self.clock.time,
            time_known: self.clock.time_known,
            last_step: self.clock.last_step,
            controller: self.committed.clone(),
        }
    }

    fn restore_state(&mut self, state: HierarchyModelState) -> Result<(), ModelError> {
        let clock = ControllerClock::restored(state.time, state.time_known, state.last_step)?;
        let mut fresh = HierarchyModel::new();
        fresh
            .controller
            .restore(&state.controller)
            .map_err(|e| ModelError::InvalidState(e.to_string()))?;
        fresh.committed = state.controller;
        fresh.clock = clock;
        *self = fresh;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_time_hierarchy_is_valid_and_the_table_names_its_tasks() {
        let spec = crate::spec::hierarchy_spec();
        assert_eq!(spec.validate(DOF, FRAMES), Ok(()));
        let table = &hierarchy_variables().table;
        for task in spec.tasks() {
            assert!(
                table
                    .variables()
                    .iter()
                    .any(|v| v.name.starts_with(&format!("{}.", task.name))),
                "no variable of task {}",
                task.name
            );
        }
        let mut model = HierarchyModel::new();
        let mut values = table.start_values();
        model
            .do_step(&mut values, 0.0, 1e-3)
            .expect("a step from the start values");
        let mut restored = HierarchyModel::new();
        restored.restore_state(model.state()).expect("valid state");
        assert_eq!(restored.committed, model.committed);
        assert_eq!(restored.state(), model.state());
        let bad = HierarchyModelState {
            last_step: -1.0,
            ..model.state()
        };
        let error = restored.restore_state(bad).expect_err("a negative step");
        assert!(
            error.to_string().contains("last_step -1 is not positive"),
            "{error}"
        );
        assert_eq!(
            restored.state(),
            model.state(),
            "a refused state changed the model"
        );
    }
}
