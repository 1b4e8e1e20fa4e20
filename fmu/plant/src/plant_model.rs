//! The plant FMU model: the robot's forward dynamics with armature, friction (viscous,
//! Coulomb with stiction), actuator saturation, optional hard stops and model mismatch,
//! integrated by fixed-step Dormand–Prince 5 sub-steps in `fmi2DoStep`, measured through noisy, quantised and
//! delayed sensors (docs/fmu.md, "Plant").

use crate::body_parameters::{scaled_bodies, OriginInertia};
use crate::config;
use crate::coulomb_friction::{release_stuck_joints, stop_at_velocity_reversal, SlipModes};
use crate::delay_line::DelayLine;
use crate::forward_dynamics::{forward_dynamics, DynamicsParameters, Payload};
use crate::plant_variables::PlantVariables;
use crate::robot::{Model, DOF, JOINT_LIMITS};
use crate::sensor_noise::NoiseGenerator;
use control::integrators::dormand_prince_step;
use fmu::{
    read_real_array, write_real_array, FmuModel, ModelError, ModelInfo, Values, VariableTable,
};
use robot_model::{Pose, RobotModel};
use serde::{Deserialize, Serialize};
use std::sync::LazyLock;

/// The chain's bodies (build.rs, from the chain the generated code was derived from).
#[allow(clippy::all, missing_docs)]
pub mod chain {
    use crate::robot::DOF;
    include!(concat!(env!("OUT_DIR"), "/chain_bodies.rs"));
}

static VARIABLES: LazyLock<PlantVariables> = LazyLock::new(PlantVariables::new);

static INFO: LazyLock<ModelInfo> = LazyLock::new(|| {
    ModelInfo {
    model_name: config::MODEL_IDENTIFIER.to_owned(),
    model_identifier: config::MODEL_IDENTIFIER.to_owned(),
    guid: config::GUID.to_owned(),
    description: format!("Rigid-body plant of {} ({DOF} DOF, {}): (M + armature) q'' = sat(tau) - c - g - friction (viscous, Coulomb with stiction) [+ hard stops], optional body mass/inertia mismatch and tip payload, Dormand-Prince 5; q and dq measured with Gaussian noise, encoder quantisation and output/input delays", config::MODEL_NAME, config::MODEL_SOURCE),
    generation_tool: format!("fmu-plant {}", env!("CARGO_PKG_VERSION")),
    default_step_size: 0.001,
    default_stop_time: 1.0,
}
});

/// The variable layout of the plant (shared by every instance).
pub fn plant_variables() -> &'static PlantVariables {
    &VARIABLES
}

/// Width of one measurement sample (q, q̇).
const MEASUREMENT: usize = 2 * DOF;

/// Relative tolerance of the sub-step count: a step within this fraction above an
/// integer multiple of `integrator_step` uses that multiple (fmusim's 0.001000000000000001 s).
pub const SUB_STEP_TOLERANCE: f64 = 1e-9;

/// ⌈step / max_step⌉ sub-steps, where a ratio within [`SUB_STEP_TOLERANCE`] above an
/// integer counts as that integer; `None` outside 1 … 10⁹.
pub fn sub_step_count(step: f64, max_step: f64) -> Option<u64> {
    let ratio = step / max_step;
    let count = (ratio * (1.0 - SUB_STEP_TOLERANCE)).ceil().max(1.0);
    (ratio.is_finite() && count <= 1e9).then_some(count as u64)
}

/// The plant: the true joint state, the sensor-noise generator and the two delay lines
/// (all of it is saved in the FMU state; the q, dq outputs are measurements).
#[derive(Clone, Debug)]
pub struct PlantModel {
    q: [f64; DOF],
    dq: [f64; DOF],
    noise: NoiseGenerator,
    measurements: DelayLine<MEASUREMENT>,
    torques: DelayLine<DOF>,
}

/// What a serialized FMU state holds of the plant besides the variables: the true joint
/// state, the noise generator and both delay lines (checked by `restore_state`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// True joint positions q (DOF values) [rad].
    pub q: Vec<f64>,
    /// True joint velocities q̇ (DOF values) [rad/s].
    pub dq: Vec<f64>,
    /// The xoshiro256** words of the sensor-noise generator (not all zero).
    pub noise_generator: [u64; 4],
    /// Measurement history (q, q̇) for the output delay, newest first.
    pub measurements: Vec<Vec<f64>>,
    /// Torque history for the input delay, newest first.
    pub torques: Vec<Vec<f64>>,
}

/// `values` as DOF finite values, or the error naming `field`.
fn joint_state(values: &[f64], field: &str) -> Result<[f64; DOF], ModelError> {
    let array: [f64; DOF] = values.try_into().map_err(|_| {
        ModelError::InvalidState(format!(
            "plant {field} has {} values, expected {DOF}",
            values.len()
        ))
    })?;
    match array.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ModelError::InvalidState(format!(
            "plant {field}[{i}] = {} is not finite",
            array[i]
        ))),
        None => Ok(array),
    }
}

/// The plant's parameters read from the variables for one step.
struct StepParameters {
    tau_limit: [f64; DOF],
    coulomb: [f64; DOF],
    stiffness: f64,
    damping: f64,
    armature: [f64; DOF],
    viscous: [f64; DOF],
    payload: Payload,
    bodies: Option<[OriginInertia; DOF]>,
}

impl StepParameters {
    fn read(values: &Values) -> Self {
        let v = plant_variables();
        let payload = Payload {
            mass: values.real[v.payload_mass],
            com: read_real_array(values, v.payload_com),
        };
        let mass_scale: [f64; DOF] = read_real_array(values, v.mass_scale);
        let inertia_scale: [f64; DOF] = read_real_array(values, v.inertia_scale);
        let nominal = mass_scale.iter().chain(&inertia_scale).all(|s| *s == 1.0);
        StepParameters {
            tau_limit: read_real_array(values, v.tau_limit),
            coulomb: read_real_array(values, v.coulomb),
            stiffness: values.real[v.hard_stop_stiffness],
            damping: values.real[v.hard_stop_damping],
            armature: read_real_array(values, v.armature),
            viscous: read_real_array(values, v.friction),
            payload,
            bodies: (!nominal).then(|| {
                scaled_bodies(
                    &chain::BODIES,
                    &chain::TIP,
                    &mass_scale,
                    &inertia_scale,
                    &payload,
                )
            }),
        }
    }

    fn dynamics(&self) -> DynamicsParameters<'_, DOF> {
        DynamicsParameters {
            armature: self.armature,
            viscous: self.viscous,
            payload: self.payload,
            bodies: self.bodies.as_ref().map(|b| (&chain::BODIES, b)),
        }
    }
}

/// Hard-stop torques: −max(0, k (q − upper) + d q̇) beyond the upper limit,
/// max(0, k (lower − q) − d q̇) below the lower one, 0 inside or with k = 0.
pub fn hard_stop_torques(
    q: &[f64; DOF],
    dq: &[f64; DOF],
    stiffness: f64,
    damping: f64,
) -> [f64; DOF] {
    std::array::from_fn(|i| {
        let limit = JOINT_LIMITS[i];
        if stiffness == 0.0 {
            0.0
        } else if q[i] > limit.upper {
            -(stiffness * (q[i] - limit.upper) + damping * dq[i]).max(0.0)
        } else if q[i] < limit.lower {
            (stiffness * (limit.lower - q[i]) - damping * dq[i]).max(0.0)
        } else {
            0.0
        }
    })
}

impl PlantModel {
    /// The measurement of the current true state: q + σ_q n, q̇ + σ_q̇ n with n ~ N(0, 1)
    /// (drawn for every joint whenever any σ > 0), q then rounded to the encoder quantum.
    fn measure(&mut self, values: &Values) -> [f64; MEASUREMENT] {
        let v = plant_variables();
        let q_std: [f64; DOF] = read_real_array(values, v.noise_q_std);
        let dq_std: [f64; DOF] = read_real_array(values, v.noise_dq_std);
        let resolution: [f64; DOF] = read_real_array(values, v.encoder_resolution);
        let mut out = [0.0; MEASUREMENT];
        out[..DOF].copy_from_slice(&self.q);
        out[DOF..].copy_from_slice(&self.dq);
        if q_std.iter().chain(&dq_std).any(|s| *s > 0.0) {
            let mut normal = [0.0; MEASUREMENT];
            self.noise.fill_normal(&mut normal);
            for i in 0..DOF {
                out[i] += q_std[i] * normal[i];
                out[DOF + i] += dq_std[i] * normal[DOF + i];
            }
        }
        for i in 0..DOF {
            if resolution[i] > 0.0 {
                out[i] = (out[i] / resolution[i]).round() * resolution[i];
            }
        }
        out
    }

    /// Writes the measurement `output_delay_steps` steps old into q, dq, p, quat.
    fn write_outputs(&self, values: &mut Values) -> Result<(), ModelError> {
        let v = plant_variables();
        let delay = delay_steps(values, v.output_delay_steps, "output_delay_steps")?;
        let sample = *self.measurements.delayed(delay);
        let q: [f64; DOF] = std::array::from_fn(|i| sample[i]);
        write_real_array(values, v.q, &q);
        write_real_array(values, v.dq, &sample[DOF..]);
        write_tip_pose(values, &q)
    }
}

/// The Integer delay parameter in `slot` as a step count (checked against the maximum).
fn delay_steps(values: &Values, slot: usize, name: &str) -> Result<usize, ModelError> {
    let steps = values.integer[slot];
    usize::try_from(steps)
        .ok()
        .filter(|s| *s <= crate::delay_line::MAX_DELAY_STEPS)
        .ok_or_else(|| ModelError::InvalidParameter {
            name: name.to_owned(),
            reason: format!(
                "{steps} is outside 0 … {}",
                crate::delay_line::MAX_DELAY_STEPS
            ),
        })
}

/// Writes p and the quaternion of the tip at `q` into the outputs.
fn write_tip_pose(values: &mut Values, q: &[f64; DOF]) -> Result<(), ModelError> {
    let v = plant_variables();
    let mut pose = Pose::default();
    Model.forward_kinematics(q, &mut pose);
    let quat = control::quaternion::wxyz_of_column_major_rotation(&pose.rotation);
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
        PlantModel {
            q: [0.0; DOF],
            dq: [0.0; DOF],
            noise: NoiseGenerator::from_seed(1),
            measurements: DelayLine::filled([0.0; MEASUREMENT]),
            torques: DelayLine::filled([0.0; DOF]),
        }
    }

    /// q = q0, q̇ = q̇0, the noise generator seeded, both delay lines filled with the first
    /// measurement and the τ at initialization; outputs = that measurement.
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let v = plant_variables();
        self.q = read_real_array(values, v.q0);
        self.dq = read_real_array(values, v.dq0);
        self.noise = NoiseGenerator::from_seed(i64::from(values.integer[v.noise_seed]));
        delay_steps(values, v.input_delay_steps, "input_delay_steps")?;
        let first = self.measure(values);
        self.measurements = DelayLine::filled(first);
        self.torques = DelayLine::filled(read_real_array(values, v.tau));
        self.write_outputs(values)
    }

    /// The outputs are measurements of states: no direct feedthrough from τ.
    fn calculate_outputs(&mut self, _values: &mut Values) -> Result<(), ModelError> {
        Ok(())
    }

    /// Applies sat(τ of `input_delay_steps` steps ago), integrates [`sub_step_count`]
    /// Dormand–Prince sub-steps (Coulomb stick/slip modes frozen per sub-step, docs/fmu.md), then measures.
    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let v = plant_variables();
        let p = StepParameters::read(values);
        let input_delay = delay_steps(values, v.input_delay_steps, "input_delay_steps")?;
        self.torques.push(read_real_array(values, v.tau));
        let delayed = self.torques.delayed(input_delay);
        let tau: [f64; DOF] =
            std::array::from_fn(|i| delayed[i].clamp(-p.tau_limit[i], p.tau_limit[i]));
        let max_step = values.real[v.integrator_step];
        let sub_steps =
            sub_step_count(step, max_step).ok_or_else(|| ModelError::InvalidParameter {
                name: "integrator_step".to_owned(),
                reason: format!("{max_step} s gives too many sub-steps for a step of {step} s"),
            })?;
        let h = step / sub_steps as f64;
        let dynamics = p.dynamics();
        let with_coulomb = p.coulomb.iter().any(|c| *c > 0.0);
        let with_stops = p.stiffness > 0.0;
        let (mut q, mut dq) = (self.q, self.dq);
        for _ in 0..sub_steps {
            let modes = if with_coulomb {
                release_stuck_joints(&p.coulomb, &dq, |modes, qdd| {
                    let stops = hard_stop_torques(&q, &dq, p.stiffness, p.damping);
                    let total = std::array::from_fn(|i| tau[i] + stops[i] + modes.friction[i]);
                    forward_dynamics(&Model, &dynamics, &q, &dq, &total, &modes.held, qdd)
                })?
            } else {
                SlipModes::free()
            };
            dormand_prince_step(&mut q, &mut dq, h, |q, dq, qdd| {
                let mut total: [f64; DOF] = std::array::from_fn(|i| tau[i] + modes.friction[i]);
                if with_stops {
                    let stops = hard_stop_torques(q, dq, p.stiffness, p.damping);
                    total.iter_mut().zip(stops).for_each(|(t, s)| *t += s);
                }
                forward_dynamics(&Model, &dynamics, q, dq, &total, &modes.held, qdd).map(|_| ())
            })?;
            if with_coulomb {
                stop_at_velocity_reversal(&modes, &mut dq);
            }
        }
        if !(q.iter().chain(&dq).all(|x| x.is_finite())) {
            return Err(ModelError::NonFinite {
                quantity: "joint state",
            });
        }
        self.q = q;
        self.dq = dq;
        let measurement = self.measure(values);
        self.measurements.push(measurement);
        self.write_outputs(values)
    }

    type State = PlantState;

    /// True q, q̇, the generator words and both delay lines.
    fn state(&self) -> PlantState {
        PlantState {
            q: self.q.to_vec(),
            dq: self.dq.to_vec(),
            noise_generator: self.noise.words(),
            measurements: self.measurements.history(),
            torques: self.torques.history(),
        }
    }

    fn restore_state(&mut self, state: PlantState) -> Result<(), ModelError> {
        let q = joint_state(&state.q, "q")?;
        let dq = joint_state(&state.dq, "dq")?;
        let noise = NoiseGenerator::from_words(state.noise_generator).ok_or_else(|| {
            ModelError::InvalidState("plant noise_generator is all zero".to_owned())
        })?;
        fn line_error(name: &'static str) -> impl Fn(String) -> ModelError {
            move |reason| ModelError::InvalidState(format!("plant {name} {reason}"))
        }
        let measurements =
            DelayLine::from_history(&state.measurements).map_err(line_error("measurements"))?;
        let torques = DelayLine::from_history(&state.torques).map_err(line_error("torques"))?;
        *self = PlantModel {
            q,
            dq,
            noise,
            measurements,
            torques,
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plant that has stepped with noise and both delays on (every part of its state set).
    fn stepped_plant() -> PlantModel {
        let v = plant_variables();
        let mut values = PlantModel::variables().start_values();
        let table = PlantModel::variables();
        let set_integer = |values: &mut Values, name: &str, value: i32| {
            let (_, variable) = table.by_name(name).expect("variable");
            values.integer[variable.slot] = value;
        };
        set_integer(&mut values, "output_delay_steps", 3);
        set_integer(&mut values, "input_delay_steps", 2);
        let (_, noise) = table.by_name("noise_q_std[1]").expect("noise variable");
        values.real[noise.slot] = 1e-3;
        let mut plant = PlantModel::new();
        plant.initialize(&mut values).expect("initialize");
        for k in 0..20 {
            values
                .reals_mut(v.tau)
                .iter_mut()
                .for_each(|t| *t = 0.1 * k as f64);
            plant
                .do_step(&mut values, 1e-3 * k as f64, 1e-3)
                .expect("step");
        }
        plant
    }

    #[test]
    fn the_restored_state_is_the_saved_one() {
        let plant = stepped_plant();
        let mut restored = PlantModel::new();
        restored
            .restore_state(plant.state())
            .expect("a valid state");
        assert_eq!(restored.state(), plant.state());
        assert_eq!(restored.noise, plant.noise);
        assert_ne!(PlantModel::new().state(), plant.state());
    }

    #[test]
    fn invalid_states_are_refused_by_name_and_change_nothing() {
        let good = stepped_plant().state();
        let mut plant = stepped_plant();
        type Edit = fn(&mut PlantState);
        let cases: [(&str, Edit); 6] = [
            ("plant q has 6 values", |s| {
                s.q.pop();
            }),
            ("plant dq[2] = NaN is not finite", |s| s.dq[2] = f64::NAN),
            ("plant noise_generator is all zero", |s| {
                s.noise_generator = [0; 4]
            }),
            ("plant measurements has 50 samples, expected 51", |s| {
                s.measurements.pop();
            }),
            ("plant torques sample 3 has 8 values", |s| {
                s.torques[3].push(0.0)
            }),
            ("plant measurements sample 9 is not finite", |s| {
                s.measurements[9][0] = f64::INFINITY
            }),
        ];
        for (expected, edit) in cases {
            let mut state = good.clone();
            edit(&mut state);
            let error = plant.restore_state(state).expect_err(expected);
            let expected = expected
                .replace("has 6 values", &format!("has {} values", DOF - 1))
                .replace("has 8 values", &format!("has {} values", DOF + 1));
            assert!(error.to_string().contains(&expected), "{error}");
            assert_eq!(plant.state(), good, "a refused state changed the plant");
        }
    }
}
