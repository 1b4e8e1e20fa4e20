//! `mil._native`: the native stepping loop of the campaign tool, for Python (PyO3).
//!
//! `FmuBinary(shared_library, guid, resource_uri)` loads an FMU's library once;
//! `run_coupled(controller, plant, …)` runs one co-simulation with the GIL released and
//! returns the record as bytes (row-major float64, wrapped by NumPy on the Python side).

mod coupled_loop;
mod fmi2;

use coupled_loop::LoopSpec;
use fmi2::{FmuLibrary, Kind};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::Path;

/// A loaded FMU shared library (one per FMU per process).
#[pyclass(frozen)]
struct FmuBinary {
    library: FmuLibrary,
}

#[pymethods]
impl FmuBinary {
    #[new]
    fn new(shared_library: &str, guid: &str, resource_uri: &str) -> PyResult<Self> {
        FmuLibrary::load(Path::new(shared_library), guid, resource_uri)
            .map(|library| Self { library })
            .map_err(|error| PyRuntimeError::new_err(error.to_string()))
    }

    #[getter]
    fn path(&self) -> String {
        self.library.path().to_owned()
    }
}

fn kind(code: u8) -> PyResult<Kind> {
    match code {
        0 => Ok(Kind::Real),
        1 => Ok(Kind::Integer),
        2 => Ok(Kind::Boolean),
        _ => Err(PyValueError::new_err(format!(
            "variable kind {code} is not 0 (Real), 1 (Integer) or 2 (Boolean)"
        ))),
    }
}

fn variables(list: Vec<(u8, u32)>) -> PyResult<Vec<(Kind, u32)>> {
    list.into_iter().map(|(k, r)| Ok((kind(k)?, r))).collect()
}

fn parameters(list: Vec<(u8, u32, f64)>) -> PyResult<Vec<(Kind, u32, f64)>> {
    list.into_iter()
        .map(|(k, r, v)| Ok((kind(k)?, r, v)))
        .collect()
}

/// Runs controller ⇄ plant for `points` communication points of `step` seconds; returns
/// (bytes of the row-major points × columns float64 record, columns).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (controller, plant, controller_parameters, plant_parameters, plant_outputs,
                    controller_outputs, controller_inputs, feed_controller, plant_inputs,
                    feed_plant, external, points, step))]
fn run_coupled<'py>(
    py: Python<'py>,
    controller: &FmuBinary,
    plant: &FmuBinary,
    controller_parameters: Vec<(u8, u32, f64)>,
    plant_parameters: Vec<(u8, u32, f64)>,
    plant_outputs: Vec<(u8, u32)>,
    controller_outputs: Vec<(u8, u32)>,
    controller_inputs: Vec<(u8, u32)>,
    feed_controller: Vec<usize>,
    plant_inputs: Vec<(u8, u32)>,
    feed_plant: Vec<usize>,
    external: Vec<f64>,
    points: usize,
    step: f64,
) -> PyResult<(Bound<'py, PyBytes>, usize)> {
    let spec = LoopSpec {
        controller_parameters: parameters(controller_parameters)?,
        plant_parameters: parameters(plant_parameters)?,
        plant_outputs: variables(plant_outputs)?,
        controller_outputs: variables(controller_outputs)?,
        controller_inputs: variables(controller_inputs)?,
        feed_controller,
        plant_inputs: variables(plant_inputs)?,
        feed_plant,
        external,
        points,
        step,
    };
    let (controller, plant) = (&controller.library, &plant.library);
    let record = py
        .detach(|| coupled_loop::run(controller, plant, &spec))
        .map_err(|error| PyRuntimeError::new_err(error.to_string()))?;
    let bytes: Vec<u8> = record.iter().flat_map(|v| v.to_ne_bytes()).collect();
    Ok((PyBytes::new(py, &bytes), spec.columns()))
}

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<FmuBinary>()?;
    module.add_function(wrap_pyfunction!(run_coupled, module)?)?;
    Ok(())
}
