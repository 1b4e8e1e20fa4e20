//! The two encodings of the control steps give the same bits: `Controller::step` and
//! `MultiTaskController::step` run their AVX2 encoding where the CPU has it
//! (`control/src/encoding.rs`), `step_baseline` the baseline x86-64 one. Both compile one
//! body with only the instruction encoding changed (no FMA, no contraction), so every
//! output of every step must be equal bit for bit, along trajectories of random states,
//! for every law and null projector, for the hierarchy bench's configurations, and on
//! the error path.

#[path = "../benches/support/mod.rs"]
mod support;

use control::{
    Controller, Inputs, Law, MultiTaskController, MultiTaskOutputs, NullProjector, Outputs, Params,
    ReferenceKind,
};
use robot_model::{RobotModel, TreeModel};

/// xorshift64*: a reproducible stream of uniform numbers in [−1, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn avx2_runs() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Every output of a single-task step as bits (booleans and status as integers).
fn single_task_bits<const N: usize>(out: &Outputs<N>) -> Vec<u64> {
    let mut bits: Vec<u64> = out
        .tau
        .iter()
        .chain(&out.p)
        .chain(&out.quat)
        .chain(&out.p_ref)
        .chain(&out.quat_ref)
        .chain([&out.err_pos, &out.err_ori, &out.sigma_min])
        .map(|v| v.to_bits())
        .collect();
    bits.push(u64::from(out.saturated));
    bits.push(out.status as u64);
    bits
}

/// Every output of a multi-task step as bits.
fn multi_task_bits<const N: usize>(out: &MultiTaskOutputs<N>) -> Vec<u64> {
    let mut bits: Vec<u64> = out.tau.iter().map(|v| v.to_bits()).collect();
    for error in &out.task_errors {
        bits.extend([error.position, error.orientation, error.joints].map(f64::to_bits));
    }
    for level in &out.levels {
        bits.extend([level.sigma_min, level.damping_squared].map(f64::to_bits));
    }
    bits.extend([
        u64::from(out.saturated),
        u64::from(out.damped),
        out.status as u64,
    ]);
    bits
}

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

#[test]
fn single_task_step_is_the_same_in_both_encodings() {
    println!("AVX2 encoding runs on this CPU: {}", avx2_runs());
    let laws = [
        Law::JointPdGravity,
        Law::JointComputedTorque,
        Law::CartesianPdGravity,
        Law::CartesianPdJointDamping,
        Law::OperationalSpaceInverseDynamics,
        Law::ResolvedAcceleration,
    ];
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut compared = 0;
    for law in laws {
        for null_projector in [
            NullProjector::DynamicallyConsistent,
            NullProjector::Kinematic,
        ] {
            for reference in [ReferenceKind::External, ReferenceKind::Circle] {
                let params = Params {
                    law,
                    null_projector,
                    reference,
                    tau_rate_max: [1000.0; 7],
                    joint_limit_gain: 50.0,
                    // One masked axis: the selection is part of every law's path.
                    axis_mask: [true, true, true, true, false, true],
                    ..Params::with_effort_limits(
                        &<robots::arm7::Model as RobotModel<7>>::JOINT_LIMITS,
                    )
                };
                let Ok(controller) = Controller::new(robots::arm7::Model, params) else {
                    panic!("{law:?}/{null_projector:?}: invalid parameters");
                };
                let mut dispatched = controller.clone();
                let mut baseline = controller;
                let (mut out_dispatched, mut out_baseline) =
                    (Outputs::default(), Outputs::default());
                for step in 0..60 {
                    let mut input = Inputs {
                        q: std::array::from_fn(|i| HOME[i] + 0.6 * rng.uniform()),
                        dq: std::array::from_fn(|_| 1.5 * rng.uniform()),
                        p_d: [0.35 + 0.1 * rng.uniform(), 0.05, 0.45],
                        quat_d: [0.1 * rng.uniform(), 1.0, 0.0, 0.0],
                        v_d: std::array::from_fn(|_| 0.2 * rng.uniform()),
                        a_d: std::array::from_fn(|_| rng.uniform()),
                        ..Inputs::default()
                    };
                    // Every 20th step is bad input: the error path must agree too.
                    if step % 20 == 19 {
                        input.dq[3] = f64::NAN;
                    }
                    let t = step as f64 * 1e-3;
                    let a = dispatched.step(t, 1e-3, &input, &mut out_dispatched);
                    let b = baseline.step_baseline(t, 1e-3, &input, &mut out_baseline);
                    assert_eq!(a, b, "{law:?}/{null_projector:?}/{reference:?} step {step}");
                    assert_eq!(
                        single_task_bits(&out_dispatched),
                        single_task_bits(&out_baseline),
                        "{law:?}/{null_projector:?}/{reference:?} step {step}: outputs differ"
                    );
                    compared += 1;
                }
            }
        }
    }
    println!("{compared} single-task steps equal bit for bit in both encodings");
}

/// Steps a configuration of the hierarchy bench along random states in both encodings.
struct CompareEncodings {
    rng: Rng,
    compared: usize,
}

impl support::Run for CompareEncodings {
    fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
        &mut self,
        name: &str,
        controller: MultiTaskController<R, N, F>,
        q: [f64; N],
        dq: [f64; N],
    ) {
        let mut dispatched = controller.clone();
        let mut baseline = controller;
        let mut out_dispatched = dispatched.new_outputs();
        let mut out_baseline = baseline.new_outputs();
        for step in 0..60 {
            let mut q_step: [f64; N] = std::array::from_fn(|i| q[i] + 0.4 * self.rng.uniform());
            let dq_step: [f64; N] = std::array::from_fn(|i| dq[i] + self.rng.uniform());
            if step % 20 == 19 {
                q_step[N - 1] = f64::INFINITY;
            }
            let a = dispatched.step(1e-3, &q_step, &dq_step, &mut out_dispatched);
            let b = baseline.step_baseline(1e-3, &q_step, &dq_step, &mut out_baseline);
            assert_eq!(a, b, "{name} step {step}");
            assert_eq!(
                multi_task_bits(&out_dispatched),
                multi_task_bits(&out_baseline),
                "{name} step {step}: outputs differ"
            );
            self.compared += 1;
        }
    }
}

#[test]
fn multi_task_step_is_the_same_in_both_encodings() {
    println!("AVX2 encoding runs on this CPU: {}", avx2_runs());
    let mut compare = CompareEncodings {
        rng: Rng(0xD1B5_4A32_D192_ED03),
        compared: 0,
    };
    support::arm7(&mut compare);
    support::spatial_tree(&mut compare);
    #[cfg(example_robot_data)]
    support::baxter(&mut compare);
    println!(
        "{} multi-task steps equal bit for bit in both encodings",
        compare.compared
    );
}
