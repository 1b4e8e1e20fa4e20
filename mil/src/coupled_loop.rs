//! The fixed-step controller ⇄ plant loop, in the order of the FMPy reference master
//! (mil/python/mil/cosim.py): at each communication point t_k = k h
//!   1. read the plant's outputs,
//!   2. set the controller's inputs (connected ones from the plant, external ones from row k),
//!   3. read the controller's outputs (direct feedthrough),
//!   4. set the plant's inputs from them,
//!   5. record, then step both FMUs from t_k to t_k + h (except after the last point).
//!
//! Initialisation: plant instantiate → setup → parameters → enter/exit initialisation;
//! controller instantiate → setup → parameters → enter initialisation → inputs at t = 0 →
//! exit initialisation.

use crate::fmi2::{Accessor, FmiError, FmuLibrary, Instance, Kind};

/// What to connect and record; indices and value references come from the model descriptions.
pub struct LoopSpec {
    pub controller_parameters: Vec<(Kind, u32, f64)>,
    pub plant_parameters: Vec<(Kind, u32, f64)>,
    pub plant_outputs: Vec<(Kind, u32)>,
    pub controller_outputs: Vec<(Kind, u32)>,
    /// Connected controller inputs first, then external inputs.
    pub controller_inputs: Vec<(Kind, u32)>,
    /// For each connected controller input, its index in `plant_outputs`.
    pub feed_controller: Vec<usize>,
    pub plant_inputs: Vec<(Kind, u32)>,
    /// For each plant input, its index in `controller_outputs`.
    pub feed_plant: Vec<usize>,
    /// Row-major (points × external inputs) values of the external inputs.
    pub external: Vec<f64>,
    pub points: usize,
    pub step: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    #[error(transparent)]
    Fmi(#[from] FmiError),
    #[error("bad loop specification: {0}")]
    Spec(String),
}

impl LoopSpec {
    fn external_count(&self) -> usize {
        self.controller_inputs.len() - self.feed_controller.len()
    }

    fn validate(&self) -> Result<(), LoopError> {
        let bad = |message: String| Err(LoopError::Spec(message));
        if !(self.step.is_finite() && self.step > 0.0) {
            return bad(format!("step must be finite and > 0, got {}", self.step));
        }
        if self.points == 0 {
            return bad("need at least one communication point".into());
        }
        if self.feed_controller.len() > self.controller_inputs.len() {
            return bad("more connections than controller inputs".into());
        }
        if let Some(&i) = self
            .feed_controller
            .iter()
            .find(|&&i| i >= self.plant_outputs.len())
        {
            return bad(format!("plant output index {i} out of range"));
        }
        if self.feed_plant.len() != self.plant_inputs.len() {
            return bad("every plant input needs exactly one controller output".into());
        }
        if let Some(&i) = self
            .feed_plant
            .iter()
            .find(|&&i| i >= self.controller_outputs.len())
        {
            return bad(format!("controller output index {i} out of range"));
        }
        if self.external.len() != self.points * self.external_count() {
            return bad(format!(
                "external inputs hold {} values, need {} points × {} inputs",
                self.external.len(),
                self.points,
                self.external_count()
            ));
        }
        Ok(())
    }

    /// Columns of the record: plant outputs, controller outputs, external inputs.
    pub fn columns(&self) -> usize {
        self.plant_outputs.len() + self.controller_outputs.len() + self.external_count()
    }
}

fn start<'lib>(
    library: &'lib FmuLibrary,
    name: &str,
    parameters: &[(Kind, u32, f64)],
) -> Result<Instance<'lib>, FmiError> {
    let mut instance = Instance::new(library, name)?;
    instance.setup_experiment(0.0)?;
    if !parameters.is_empty() {
        let variables: Vec<(Kind, u32)> = parameters.iter().map(|&(k, r, _)| (k, r)).collect();
        let values: Vec<f64> = parameters.iter().map(|&(_, _, v)| v).collect();
        instance.set(&mut Accessor::new(&variables), &values)?;
    }
    instance.enter_initialization_mode()?;
    Ok(instance)
}

/// Runs the coupled loop; returns the row-major (points × columns) record.
pub fn run(
    controller_library: &FmuLibrary,
    plant_library: &FmuLibrary,
    spec: &LoopSpec,
) -> Result<Vec<f64>, LoopError> {
    spec.validate()?;
    let connected = spec.feed_controller.len();
    let external = spec.external_count();
    let (n_plant, n_controller) = (spec.plant_outputs.len(), spec.controller_outputs.len());
    let columns = spec.columns();

    let mut read_plant = Accessor::new(&spec.plant_outputs);
    let mut read_controller = Accessor::new(&spec.controller_outputs);
    let mut write_controller = Accessor::new(&spec.controller_inputs);
    let mut write_plant = Accessor::new(&spec.plant_inputs);
    let mut plant_values = vec![0.0; read_plant.len()];
    let mut controller_values = vec![0.0; read_controller.len()];
    let mut controller_in = vec![0.0; write_controller.len()];
    let mut plant_in = vec![0.0; write_plant.len()];
    let mut record = vec![0.0; spec.points * columns];

    let plant = start(plant_library, "plant", &spec.plant_parameters)?;
    plant.exit_initialization_mode()?;
    let controller = start(
        controller_library,
        "controller",
        &spec.controller_parameters,
    )?;

    let mut set_controller_inputs =
        |k: usize, plant_values: &mut [f64], controller_in: &mut [f64]| -> Result<(), LoopError> {
            plant.get(&mut read_plant, plant_values)?;
            for (slot, &index) in controller_in.iter_mut().zip(&spec.feed_controller) {
                *slot = plant_values[index];
            }
            controller_in[connected..]
                .copy_from_slice(&spec.external[k * external..(k + 1) * external]);
            controller.set(&mut write_controller, controller_in)?;
            Ok(())
        };

    set_controller_inputs(0, &mut plant_values, &mut controller_in)?;
    controller.exit_initialization_mode()?;
    for k in 0..spec.points {
        let time = k as f64 * spec.step;
        set_controller_inputs(k, &mut plant_values, &mut controller_in)?;
        controller.get(&mut read_controller, &mut controller_values)?;
        for (slot, &index) in plant_in.iter_mut().zip(&spec.feed_plant) {
            *slot = controller_values[index];
        }
        plant.set(&mut write_plant, &plant_in)?;
        let row = &mut record[k * columns..(k + 1) * columns];
        row[..n_plant].copy_from_slice(&plant_values);
        row[n_plant..n_plant + n_controller].copy_from_slice(&controller_values);
        row[n_plant + n_controller..].copy_from_slice(&controller_in[connected..]);
        if k + 1 < spec.points {
            controller.do_step(time, spec.step)?;
            plant.do_step(time, spec.step)?;
        }
    }
    Ok(record)
}
