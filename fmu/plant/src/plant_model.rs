//! The plant FMU model: robot forward dynamics integrated by RK4 sub-steps in `fmi2DoStep`.

use crate::config;
use crate::forward_dynamics::{forward_dynamics, Payload};
use crate::plant_variables::PlantVariables;
use crate::rk4::rk4_step;
use crate::robot::{Model, DOF};
use crate::rotation_to_quaternion::rotation_to_quaternion;
use fmu::{
    read_real_array, write_real_array, FmuModel, ModelError, ModelInfo, Values, VariableTable,
};
use robot_model::{Pose, RobotModel};
use std::sync::LazyLock;

static VARIABLES: LazyLock<PlantVariables> = LazyLock::new(PlantVariables::new);

static INFO: LazyLock<ModelInfo> = LazyLock::new(|| {
    ModelInfo {
    model_name: config::MODEL_IDENTIFIER.to_owned(),
    model_identifier: config::MODEL_IDENTIFIER.to_owned(),
    guid: config::GUID.to_owned(),
    description: format!("Rigid-body plant of {} ({DOF} DOF, {}): q'' = M^-1 (tau - c - g - friction dq) with a tip payload, RK4", config::MODEL_NAME, config::MODEL_SOURCE),
    generation_tool: format!("fmu-plant {}", env!("CARGO_PKG_VERSION")),
    default_step_size: 0.001,
    default_stop_time: 1.0,
}
});

/// The variable layout of the plant (shared by every instance).
pub fn plant_variables() -> &'static PlantVariables {
    &VARIABLES
}

/// The plant model; all of its state (q, q̇) lives in the FMU variables.
#[derive(Clone, Copy, Debug, Default)]
pub struct PlantModel;

/// Writes p and the quaternion of the tip at `q` into the outputs.
fn write_tip_pose(values: &mut Values, q: &[f64; DOF]) -> Result<(), ModelError> {
    let v = plant_variables();
    let mut pose = Pose::default();
    Model.forward_kinematics(q, &mut pose);
    let quat = rotation_to_quaternion(&pose.rotation);
    if !(pose.position.iter().chain(&quat).all(|x| x.is_finite())) {
        return Err(ModelError::NonFinite {
            quantity: "tip pose",
        });
    }
    write_real_array(values, v.p, &pose.position);
    write_real_array(values, v.quat, &quat);
    Ok(())
}

impl FmuModel for PlantModel {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static VariableTable {
        &plant_variables().table
    }

    fn new() -> Self {
        PlantModel
    }

    /// q = q0, q̇ = q̇0, tip pose = FK(q0).
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let v = plant_variables();
        let q0: [f64; DOF] = read_real_array(values, v.q0);
        let dq0: [f64; DOF] = read_real_array(values, v.dq0);
        write_real_array(values, v.q, &q0);
        write_real_array(values, v.dq, &dq0);
        write_tip_pose(values, &q0)
    }

    /// The outputs are states: no direct feedthrough from τ.
    fn calculate_outputs(&mut self, _values: &mut Values) -> Result<(), ModelError> {
        Ok(())
    }

    /// ⌈step / integrator_step⌉ RK4 sub-steps of q̈ = forward_dynamics(q, q̇, τ) with τ held.
    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let v = plant_variables();
        let tau: [f64; DOF] = read_real_array(values, v.tau);
        let friction: [f64; DOF] = read_real_array(values, v.friction);
        let payload = Payload {
            mass: values.real[v.payload_mass],
            com: read_real_array(values, v.payload_com),
        };
        let max_step = values.real[v.integrator_step];
        let mut q: [f64; DOF] = read_real_array(values, v.q);
        let mut dq: [f64; DOF] = read_real_array(values, v.dq);
        let ratio = (step / max_step).ceil();
        if !(1.0..=1e9).contains(&ratio) {
            return Err(ModelError::InvalidParameter {
                name: "integrator_step".to_owned(),
                reason: format!("{max_step} s gives {ratio} sub-steps for a step of {step} s"),
            });
        }
        let sub_steps = ratio as u64;
        let h = step / ratio;
        for _ in 0..sub_steps {
            rk4_step(&mut q, &mut dq, h, |q, dq, qdd| {
                forward_dynamics(&Model, q, dq, &tau, &friction, &payload, qdd)
            })?;
        }
        if !(q.iter().chain(&dq).all(|x| x.is_finite())) {
            return Err(ModelError::NonFinite {
                quantity: "joint state",
            });
        }
        write_real_array(values, v.q, &q);
        write_real_array(values, v.dq, &dq);
        write_tip_pose(values, &q)
    }
}
