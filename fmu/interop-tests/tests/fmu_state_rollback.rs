//! fmi2GetFMUstate/fmi2SetFMUstate and fmi2SerializeFMUstate/fmi2DeSerializeFMUstate
//! through the `fmi` crate (both FMUs declare canGetAndSetFMUstate, canSerializeFMUstate):
//! rolling both back mid-motion and re-running reproduces the closed loop bit for bit.

mod common;

use common::co_simulation_master::{CoSimulationMaster, MinimumJerkScenario, READY};
use common::{TestResult, DOF};
use fmi::traits::FmiStatus;

/// Communication step [s].
const STEP: f64 = 1e-3;
/// Steps before the snapshot (inside the motion).
const STEPS_BEFORE: usize = 200;
/// Steps re-run after the rollback.
const STEPS_AFTER: usize = 100;

/// Runs `STEPS_AFTER` steps from `STEPS_BEFORE`; returns the plant q at the end.
fn run_after_snapshot(master: &mut CoSimulationMaster) -> TestResult<[f64; DOF]> {
    for k in STEPS_BEFORE..STEPS_BEFORE + STEPS_AFTER {
        master.step(k as f64 * STEP, STEP)?;
    }
    Ok(master.q)
}

#[test]
fn rollback_and_deserialized_state_reproduce_the_closed_loop_exactly() -> TestResult {
    let scenario = MinimumJerkScenario {
        q0: READY,
        target_offset: [0.0, 0.05, 0.0],
        duration: 0.5,
        stop_time: 1.0,
    };
    let mut master = CoSimulationMaster::new(&scenario)?;
    for k in 0..STEPS_BEFORE {
        master.step(k as f64 * STEP, STEP)?;
    }
    let (q_snapshot, dq_snapshot) = (master.q, master.dq);
    let plant_state = master.plant.get_fmu_state()?;
    let controller_state = master.controller.get_fmu_state()?;
    let plant_bytes = master.plant.serialize_fmu_state(&plant_state)?;
    let controller_bytes = master.controller.serialize_fmu_state(&controller_state)?;
    assert!(!plant_bytes.is_empty() && !controller_bytes.is_empty());

    let q_first = run_after_snapshot(&mut master)?;
    assert_ne!(
        q_first, q_snapshot,
        "the arm did not move after the snapshot"
    );

    master.plant.set_fmu_state(&plant_state).ok()?;
    master.controller.set_fmu_state(&controller_state).ok()?;
    (master.q, master.dq) = (q_snapshot, dq_snapshot);
    let q_rolled_back = run_after_snapshot(&mut master)?;
    assert_eq!(
        q_rolled_back, q_first,
        "get/set FMU state did not reproduce the run"
    );

    let plant_restored = master.plant.deserialize_fmu_state(&plant_bytes)?;
    let controller_restored = master.controller.deserialize_fmu_state(&controller_bytes)?;
    master.plant.set_fmu_state(&plant_restored).ok()?;
    master.controller.set_fmu_state(&controller_restored).ok()?;
    (master.q, master.dq) = (q_snapshot, dq_snapshot);
    let q_deserialized = run_after_snapshot(&mut master)?;
    assert_eq!(
        q_deserialized, q_first,
        "deserialized FMU state did not reproduce the run"
    );
    master.terminate()
}
