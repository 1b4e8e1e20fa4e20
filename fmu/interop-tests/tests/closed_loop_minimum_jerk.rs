//! Closed loop controller ↔ plant through the `fmi` crate's API: 1 ms communication step
//! for 2 s, the controller's internal minimum-jerk reference (`reference` = 1) from the
//! start tip pose of the arm7 "ready" configuration to a point 5 cm away, same orientation.

mod common;

use std::time::Instant;

use common::co_simulation_master::{CoSimulationMaster, MinimumJerkScenario, READY};
use common::TestResult;

/// Target offset from the start tip position [m]; |offset| = 0.05.
const TARGET_OFFSET: [f64; 3] = [0.03, 0.0, -0.04];
/// Duration of the minimum-jerk motion [s]; the remaining time is for settling.
const MOTION_DURATION: f64 = 1.0;
/// Communication step [s].
const STEP: f64 = 1e-3;
/// Number of communication steps: 2 s.
const STEPS: usize = 2000;
/// Required final position error [m].
const POSITION_TOLERANCE: f64 = 1e-4;
/// Step at the middle of the motion, t = T/2, where the minimum-jerk phase
/// s = 10τ³ − 15τ⁴ + 6τ⁵ is exactly 1/2.
const MIDPOINT_STEP: usize = 500;

/// Euclidean distance |a − b|.
fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// At t = T/2 the reference is start + offset/2 and the plant tip tracks it.
fn check_midpoint(master: &mut CoSimulationMaster) -> TestResult {
    let p_ref = master.p_ref()?;
    let p = master.plant_p()?;
    for i in 0..3 {
        let expected = master.start_p[i] + 0.5 * TARGET_OFFSET[i];
        assert!(
            (p_ref[i] - expected).abs() < 1e-9,
            "p_ref[{i}] = {} at t = T/2, expected {expected}",
            p_ref[i]
        );
    }
    let lag = distance(&p, &p_ref);
    println!("fmi-crate closed loop: |p_plant - p_ref| at t = T/2: {lag:.3e} m");
    assert!(
        lag < POSITION_TOLERANCE,
        "plant p {p:?} lags p_ref {p_ref:?} at t = T/2"
    );
    Ok(())
}

#[test]
fn controller_drives_the_plant_to_a_minimum_jerk_target_5_cm_away() -> TestResult {
    assert!((MIDPOINT_STEP as f64 * STEP - 0.5 * MOTION_DURATION).abs() < 1e-12);
    let stop = STEP * STEPS as f64;
    let scenario = MinimumJerkScenario {
        q0: READY,
        target_offset: TARGET_OFFSET,
        duration: MOTION_DURATION,
        stop_time: stop,
    };
    let mut master = CoSimulationMaster::new(&scenario)?;
    assert_eq!(master.q, READY, "plant q(0) is not q0");
    let started = Instant::now();
    for k in 0..STEPS {
        let time = k as f64 * STEP;
        if k == MIDPOINT_STEP {
            master.update_torque(time)?;
            check_midpoint(&mut master)?;
        }
        master.step(time, STEP)?;
    }
    let elapsed = started.elapsed();

    // Outputs at t = 2 s for the final plant state.
    master.update_torque(stop)?;
    let err_pos = master.err_pos()?;
    let final_p = master.plant_p()?;
    let plant_error = distance(&final_p, &master.target);
    println!(
        "fmi-crate closed loop: {STEPS} steps of {STEP} s in {:.3} s wall \
         ({:.1} µs/step); final err_pos {err_pos:.3e} m, |p_plant - target| {plant_error:.3e} m",
        elapsed.as_secs_f64(),
        elapsed.as_secs_f64() / STEPS as f64 * 1e6,
    );
    assert!(
        err_pos < POSITION_TOLERANCE,
        "controller err_pos {err_pos} m at t = {stop} s"
    );
    assert!(
        plant_error < POSITION_TOLERANCE,
        "plant tip {final_p:?} is {plant_error} m from the target {:?}",
        master.target
    );
    fmu_conformance::figures::record_figures(
        "fmi-crate closed loop, minimum jerk 5 cm",
        "arm7",
        &[
            ("final_err_pos_m", err_pos),
            ("final_plant_error_m", plant_error),
        ],
    );
    master.terminate()
}
