//! A fixed-step co-simulation master for controller ↔ plant through the `fmi` crate
//! (docs/fmu.md "Coupling"): plant q, dq → controller; controller τ (direct feedthrough)
//! → plant; step both. The controller follows its internal minimum-jerk reference.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};

use super::{array_value_references, import, value_reference, Role, TestResult, DOF};

/// arm7 "ready" pose, inside the joint limits [rad].
pub const READY: [f64; DOF] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// The scenario: start configuration and the minimum-jerk target relative to the start tip.
#[derive(Clone, Copy, Debug)]
pub struct MinimumJerkScenario {
    /// Plant `q0` [rad].
    pub q0: [f64; DOF],
    /// Target minus start tip position [m]; the target orientation is the start one.
    pub target_offset: [f64; 3],
    /// Controller `ref_duration` [s].
    pub duration: f64,
    /// Stop time given to setupExperiment [s].
    pub stop_time: f64,
}

/// Value references the master reads and writes each step.
struct References {
    plant_q: Vec<u32>,
    plant_dq: Vec<u32>,
    plant_tau: Vec<u32>,
    plant_p: Vec<u32>,
    ctrl_q: Vec<u32>,
    ctrl_dq: Vec<u32>,
    ctrl_tau: Vec<u32>,
    ctrl_status: u32,
    ctrl_err_pos: u32,
    ctrl_p_ref: Vec<u32>,
}

/// Both instances, initialized, with the coupling signals of the last communication point.
pub struct CoSimulationMaster {
    // Instances first: they are freed (fmi2FreeInstance) before the imports' directories go.
    pub controller: InstanceCS,
    pub plant: InstanceCS,
    _imports: [Fmi2Import; 2],
    refs: References,
    /// Plant joint positions at the current communication point [rad].
    pub q: [f64; DOF],
    /// Plant joint velocities at the current communication point [rad/s].
    pub dq: [f64; DOF],
    /// Controller torque applied over the last step [N·m].
    pub tau: [f64; DOF],
    /// Plant tip position at t = 0 [m].
    pub start_p: [f64; 3],
    /// The minimum-jerk target `ref_p` [m].
    pub target: [f64; 3],
}

impl CoSimulationMaster {
    /// Imports and initializes both FMUs: plant `q0` before initialization, then the
    /// controller's `reference` = 1, `ref_p` = start + offset, `ref_quat` = start
    /// orientation (read from the plant at t = 0), `ref_duration`, and its q, dq inputs.
    pub fn new(scenario: &MinimumJerkScenario) -> TestResult<Self> {
        let plant_fmu = import(Role::Plant)?;
        let controller_fmu = import(Role::Controller)?;
        let plant_md = plant_fmu.model_description();
        let ctrl_md = controller_fmu.model_description();
        let refs = References {
            plant_q: array_value_references(plant_md, "q", DOF)?,
            plant_dq: array_value_references(plant_md, "dq", DOF)?,
            plant_tau: array_value_references(plant_md, "tau", DOF)?,
            plant_p: array_value_references(plant_md, "p", 3)?,
            ctrl_q: array_value_references(ctrl_md, "q", DOF)?,
            ctrl_dq: array_value_references(ctrl_md, "dq", DOF)?,
            ctrl_tau: array_value_references(ctrl_md, "tau", DOF)?,
            ctrl_status: value_reference(ctrl_md, "status")?,
            ctrl_err_pos: value_reference(ctrl_md, "err_pos")?,
            ctrl_p_ref: array_value_references(ctrl_md, "p_ref", 3)?,
        };
        let plant_q0 = array_value_references(plant_md, "q0", DOF)?;
        let plant_quat = array_value_references(plant_md, "quat", 4)?;
        let ctrl_reference = value_reference(ctrl_md, "reference")?;
        let ctrl_ref_p = array_value_references(ctrl_md, "ref_p", 3)?;
        let ctrl_ref_quat = array_value_references(ctrl_md, "ref_quat", 4)?;
        let ctrl_ref_duration = value_reference(ctrl_md, "ref_duration")?;

        let stop = Some(scenario.stop_time);
        let mut plant = plant_fmu.instantiate_cs("plant", false, false)?;
        plant.set_real(&plant_q0, &scenario.q0)?;
        FmiInstance::enter_initialization_mode(&mut plant, None, 0.0, stop)?;
        FmiInstance::exit_initialization_mode(&mut plant)?;

        let mut q = [0.0; DOF];
        let mut dq = [0.0; DOF];
        let mut start_p = [0.0; 3];
        let mut start_quat = [0.0; 4];
        plant.get_real(&refs.plant_q, &mut q)?;
        plant.get_real(&refs.plant_dq, &mut dq)?;
        plant.get_real(&refs.plant_p, &mut start_p)?;
        plant.get_real(&plant_quat, &mut start_quat)?;
        let target: [f64; 3] = std::array::from_fn(|i| start_p[i] + scenario.target_offset[i]);

        let mut controller = controller_fmu.instantiate_cs("controller", false, false)?;
        controller.set_integer(&[ctrl_reference], &[1])?;
        controller.set_real(&ctrl_ref_p, &target)?;
        controller.set_real(&ctrl_ref_quat, &start_quat)?;
        controller.set_real(&[ctrl_ref_duration], &[scenario.duration])?;
        FmiInstance::enter_initialization_mode(&mut controller, None, 0.0, stop)?;
        controller.set_real(&refs.ctrl_q, &q)?;
        controller.set_real(&refs.ctrl_dq, &dq)?;
        FmiInstance::exit_initialization_mode(&mut controller)?;

        Ok(CoSimulationMaster {
            controller,
            plant,
            _imports: [plant_fmu, controller_fmu],
            refs,
            q,
            dq,
            tau: [0.0; DOF],
            start_p,
            target,
        })
    }

    /// Gives the controller the current plant state and reads τ, which must be finite with
    /// `status` = 0 (an error otherwise).
    pub fn update_torque(&mut self, time: f64) -> TestResult {
        self.controller.set_real(&self.refs.ctrl_q, &self.q)?;
        self.controller.set_real(&self.refs.ctrl_dq, &self.dq)?;
        self.controller
            .get_real(&self.refs.ctrl_tau, &mut self.tau)?;
        let mut status = [0];
        self.controller
            .get_integer(&[self.refs.ctrl_status], &mut status)?;
        if status[0] != 0 {
            return Err(format!("controller status {} at t = {time}", status[0]).into());
        }
        if !self.tau.iter().all(|t| t.is_finite()) {
            return Err(format!("non-finite torque at t = {time}: {:?}", self.tau).into());
        }
        Ok(())
    }

    /// One communication step [time, time + step]: τ(q(time)) to the plant, both step,
    /// then the plant state at time + step is read.
    pub fn step(&mut self, time: f64, step: f64) -> TestResult {
        self.update_torque(time)?;
        self.plant.set_real(&self.refs.plant_tau, &self.tau)?;
        self.controller.do_step(time, step, true)?;
        self.plant.do_step(time, step, true)?;
        self.plant.get_real(&self.refs.plant_q, &mut self.q)?;
        self.plant.get_real(&self.refs.plant_dq, &mut self.dq)?;
        Ok(())
    }

    /// Controller `err_pos` [m] for the state last given to it.
    pub fn err_pos(&mut self) -> TestResult<f64> {
        let mut err_pos = [f64::NAN];
        self.controller
            .get_real(&[self.refs.ctrl_err_pos], &mut err_pos)?;
        Ok(err_pos[0])
    }

    /// Controller `p_ref` [m] for the current time.
    pub fn p_ref(&mut self) -> TestResult<[f64; 3]> {
        let mut p_ref = [0.0; 3];
        self.controller
            .get_real(&self.refs.ctrl_p_ref, &mut p_ref)?;
        Ok(p_ref)
    }

    /// Plant tip position `p` [m] at the current communication point.
    pub fn plant_p(&mut self) -> TestResult<[f64; 3]> {
        let mut p = [0.0; 3];
        self.plant.get_real(&self.refs.plant_p, &mut p)?;
        Ok(p)
    }

    /// Terminates both instances (they are freed on drop).
    pub fn terminate(mut self) -> TestResult {
        FmiInstance::terminate(&mut self.controller)?;
        FmiInstance::terminate(&mut self.plant)?;
        Ok(())
    }
}
