//! Runs N control steps of one law on arm7 (the criterion bench's configuration), with no
//! timing: for instruction counts that do not depend on the machine's load. The count per
//! step is the difference of two runs divided by the difference of their N, e.g.
//!
//! ```text
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/step_instructions osid 1000   # and 11000
//! ```
//! (`bash tests/bench_instructions.sh` does exactly this for every figure of docs/benchmarks.md.)

use control::{Controller, Inputs, Law, Outputs, Params};
use robot_model::RobotModel;
use robots::arm7::Model;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let usage = "usage: step_instructions osid|resolved_acceleration|cartesian_pd|joint_computed_torque STEPS";
    let law = match args.next().as_deref() {
        Some("osid") => Law::OperationalSpaceInverseDynamics,
        Some("resolved_acceleration") => Law::ResolvedAcceleration,
        Some("cartesian_pd") => Law::CartesianPdGravity,
        Some("joint_computed_torque") => Law::JointComputedTorque,
        _ => return Err(usage.into()),
    };
    let steps: usize = args.next().ok_or(usage)?.parse()?;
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
    for _ in 0..steps {
        t += 1e-3;
        controller.step(
            t,
            1e-3,
            std::hint::black_box(&input),
            std::hint::black_box(&mut out),
        )?;
    }
    std::hint::black_box(&out);
    Ok(())
}
