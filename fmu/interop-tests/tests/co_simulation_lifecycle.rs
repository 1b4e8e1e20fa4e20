//! The FMI 2.0 Co-Simulation calling sequence through the `fmi` crate on both FMUs:
//! instantiate, setupExperiment + enterInitializationMode, exitInitializationMode, a few
//! fmi2DoStep calls (outputs read after each), terminate, and free (on drop).

mod common;

use common::{array_value_references, import, Role, TestResult, DOF};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::Fmi2Res;
use fmi::traits::{FmiImport, FmiInstance};

/// Communication step of the runs [s] (the FMUs' DefaultExperiment stepSize).
const STEP: f64 = 1e-3;
/// Number of fmi2DoStep calls per FMU.
const STEPS: usize = 5;

/// Runs the calling sequence on `role`, reading `output` (an array of `len`) after each step.
fn run_lifecycle(role: Role, output: &str, len: usize) -> TestResult<Vec<Vec<f64>>> {
    let fmu = import(role)?;
    let references = array_value_references(fmu.model_description(), output, len)?;
    let mut instance = fmu.instantiate_cs(&format!("{output}_{role:?}"), false, false)?;
    assert_eq!(Common::get_version(&instance), "2.0");
    assert_eq!(instance.get_types_platform(), "default");
    let stop = STEP * STEPS as f64;
    let entered = FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, Some(stop))?;
    assert!(matches!(entered, Fmi2Res::OK), "{role:?}: {entered:?}");
    let exited = FmiInstance::exit_initialization_mode(&mut instance)?;
    assert!(matches!(exited, Fmi2Res::OK), "{role:?}: {exited:?}");
    let mut history = Vec::with_capacity(STEPS);
    let mut values = vec![0.0; len];
    for k in 0..STEPS {
        let time = k as f64 * STEP;
        let stepped = instance.do_step(time, STEP, true)?;
        assert!(
            matches!(stepped, Fmi2Res::OK),
            "{role:?}: step {k}: {stepped:?}"
        );
        instance.get_real(&references, &mut values)?;
        assert!(
            values.iter().all(|v| v.is_finite()),
            "{role:?}: {output} not finite after step {k}: {values:?}"
        );
        history.push(values.clone());
    }
    let terminated = FmiInstance::terminate(&mut instance)?;
    assert!(
        matches!(terminated, Fmi2Res::OK),
        "{role:?}: {terminated:?}"
    );
    Ok(history)
}

#[test]
fn controller_runs_the_co_simulation_calling_sequence() -> TestResult {
    let torques = run_lifecycle(Role::Controller, "tau", DOF)?;
    assert_eq!(torques.len(), STEPS);
    Ok(())
}

#[test]
fn plant_runs_the_co_simulation_calling_sequence_and_falls_under_gravity() -> TestResult {
    // No torque input: the arm must move (gravity), so q changes from step to step.
    let positions = run_lifecycle(Role::Plant, "q", DOF)?;
    let first = positions.first().ok_or("no steps")?;
    let last = positions.last().ok_or("no steps")?;
    let change: f64 = first
        .iter()
        .zip(last)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        change > 0.0,
        "plant q did not move in {STEPS} steps under gravity"
    );
    Ok(())
}
