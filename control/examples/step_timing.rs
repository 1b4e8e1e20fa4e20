//! Per-step time of the OSID control step on arm7 (the criterion bench's configuration),
//! as the minimum and median over many short batches: on a shared, loaded machine the
//! minimum is the figure least disturbed by other processes.
//!
//! `cargo run --release -p control --example step_timing`

use control::{Controller, Inputs, Law, Outputs, Params};
use robot_model::RobotModel;
use robots::arm7::Model;
use std::time::Instant;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const BATCHES: usize = 400;
const STEPS_PER_BATCH: usize = 2000;

fn main() -> Result<(), control::ControlError> {
    for (name, law) in [
        ("osid", Law::OperationalSpaceInverseDynamics),
        ("resolved_acceleration", Law::ResolvedAcceleration),
        ("cartesian_pd", Law::CartesianPdGravity),
    ] {
        let params = Params {
            law,
            tau_rate_max: [1000.0; 7],
            joint_limit_gain: 50.0,
            ..Params::with_effort_limits(&<Model as RobotModel<7>>::JOINT_LIMITS)
        };
        let mut controller = Controller::new(Model, params)?;
        let input = Inputs {
            q: HOME,
            dq: [0.1, -0.2, 0.1, 0.3, -0.1, 0.2, 0.1],
            p_d: [0.35, 0.05, 0.45],
            quat_d: [0.0, 1.0, 0.0, 0.0],
            ..Inputs::default()
        };
        let mut out = Outputs::default();
        let mut t = 0.0;
        let mut per_step = Vec::with_capacity(BATCHES);
        for _ in 0..BATCHES {
            let start = Instant::now();
            for _ in 0..STEPS_PER_BATCH {
                t += 1e-3;
                controller.step(
                    t,
                    1e-3,
                    std::hint::black_box(&input),
                    std::hint::black_box(&mut out),
                )?;
            }
            per_step.push(start.elapsed().as_secs_f64() / STEPS_PER_BATCH as f64);
        }
        per_step.sort_by(f64::total_cmp);
        println!(
            "control_step_arm7_{name}: min {:.3} µs, median {:.3} µs over {BATCHES} batches of {STEPS_PER_BATCH}",
            per_step[0] * 1e6,
            per_step[BATCHES / 2] * 1e6
        );
    }
    Ok(())
}
