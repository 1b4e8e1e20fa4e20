//! Per-step time of the OSID control step on arm7 (the criterion bench's configuration),
//! as the minimum and median over many short batches: on a shared, loaded machine the
//! minimum is the figure least disturbed by other processes. Each batch of `step` (the
//! AVX2 encoding where the CPU has it) is followed by one of `step_baseline` (the
//! baseline x86-64 encoding) on a copy of the controller, so both see the same machine.
//!
//! `cargo run --release -p control --example step_timing`
//!
//! `step_timing LAW STEPS` (LAW: osid, resolved_acceleration, cartesian_pd,
//! joint_computed_torque) runs STEPS steps of one law without timing, for instruction
//! counts that do not depend on the load (`bash tests/bench_instructions.sh`: valgrind's
//! callgrind, difference of two STEPS).

use control::{Controller, Inputs, Law, Outputs, Params};
use robot_model::RobotModel;
use robots::arm7::Model;
use std::time::Instant;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const BATCHES: usize = 400;
const STEPS_PER_BATCH: usize = 2000;
const LAWS: [(&str, Law); 4] = [
    ("osid", Law::OperationalSpaceInverseDynamics),
    ("resolved_acceleration", Law::ResolvedAcceleration),
    ("cartesian_pd", Law::CartesianPdGravity),
    ("joint_computed_torque", Law::JointComputedTorque),
];

/// The bench's controller for `law` and its input.
fn configuration(law: Law) -> Result<(Controller<Model, 7>, Inputs<7>), control::ControlError> {
    let params = Params {
        law,
        tau_rate_max: [1000.0; 7],
        joint_limit_gain: 50.0,
        ..Params::with_effort_limits(&<Model as RobotModel<7>>::JOINT_LIMITS)
    };
    let input = Inputs {
        q: HOME,
        dq: [0.1, -0.2, 0.1, 0.3, -0.1, 0.2, 0.1],
        p_d: [0.35, 0.05, 0.45],
        quat_d: [0.0, 1.0, 0.0, 0.0],
        ..Inputs::default()
    };
    Ok((Controller::new(Model, params)?, input))
}

/// `steps` steps from time `t` (by `Controller::step`, or `step_baseline` if `baseline`);
/// returns the time reached.
fn run(
    controller: &mut Controller<Model, 7>,
    input: &Inputs<7>,
    out: &mut Outputs<7>,
    mut t: f64,
    steps: usize,
    baseline: bool,
) -> Result<f64, control::ControlError> {
    for _ in 0..steps {
        t += 1e-3;
        let input = std::hint::black_box(input);
        let out = std::hint::black_box(&mut *out);
        if baseline {
            controller.step_baseline(t, 1e-3, input, out)?;
        } else {
            controller.step(t, 1e-3, input, out)?;
        }
    }
    Ok(t)
}

/// Minimum and median of `values` (sorted in place).
fn min_median(values: &mut [f64]) -> (f64, f64) {
    values.sort_by(f64::total_cmp);
    (values[0], values[values.len() / 2])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [law, steps] = args.as_slice() {
        let (_, law) = LAWS
            .iter()
            .find(|(name, _)| name == law)
            .ok_or("usage: step_timing [LAW STEPS]")?;
        let (mut controller, input) = configuration(*law)?;
        let mut out = Outputs::default();
        run(
            &mut controller,
            &input,
            &mut out,
            0.0,
            steps.parse()?,
            false,
        )?;
        std::hint::black_box(&out);
        return Ok(());
    }
    for (name, law) in &LAWS {
        let (mut controller, input) = configuration(*law)?;
        let mut baseline_controller = controller.clone();
        let mut out = Outputs::default();
        let (mut t, mut t_baseline) = (0.0, 0.0);
        let mut per_step = Vec::with_capacity(BATCHES);
        let mut per_step_baseline = Vec::with_capacity(BATCHES);
        for _ in 0..BATCHES {
            let start = Instant::now();
            t = run(&mut controller, &input, &mut out, t, STEPS_PER_BATCH, false)?;
            per_step.push(start.elapsed().as_secs_f64() / STEPS_PER_BATCH as f64);
            let start = Instant::now();
            t_baseline = run(
                &mut baseline_controller,
                &input,
                &mut out,
                t_baseline,
                STEPS_PER_BATCH,
                true,
            )?;
            per_step_baseline.push(start.elapsed().as_secs_f64() / STEPS_PER_BATCH as f64);
        }
        let (min, median) = min_median(&mut per_step);
        let (min_baseline, median_baseline) = min_median(&mut per_step_baseline);
        println!(
            "control_step_arm7_{name}: min {:.3} µs, median {:.3} µs over {BATCHES} batches of {STEPS_PER_BATCH}; \
             baseline encoding min {:.3} µs, median {:.3} µs (baseline/step {:.3})",
            min * 1e6,
            median * 1e6,
            min_baseline * 1e6,
            median_baseline * 1e6,
            median_baseline / median
        );
    }
    Ok(())
}
