//! One full control step (model terms + reference + law + nullspace + limits) for the
//! 7-DOF arm, per law.

use control::{Controller, Inputs, Law, Outputs, Params};
use criterion::{criterion_group, criterion_main, Criterion};
use robot_model::RobotModel;
use robots::arm7::Model;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn control_step(c: &mut Criterion) {
    let laws = [
        ("osid", Law::OperationalSpaceInverseDynamics),
        ("resolved_acceleration", Law::ResolvedAcceleration),
        ("cartesian_pd", Law::CartesianPdGravity),
        ("joint_computed_torque", Law::JointComputedTorque),
    ];
    for (name, law) in laws {
        let params = Params {
            law,
            tau_rate_max: [1000.0; 7],
            joint_limit_gain: 50.0,
            ..Params::with_effort_limits(&<Model as RobotModel<7>>::JOINT_LIMITS)
        };
        let mut controller = Controller::new(Model, params).expect("valid parameters");
        let input = Inputs {
            q: HOME,
            dq: [0.1, -0.2, 0.1, 0.3, -0.1, 0.2, 0.1],
            p_d: [0.35, 0.05, 0.45],
            quat_d: [0.0, 1.0, 0.0, 0.0],
            ..Inputs::default()
        };
        let mut out = Outputs::default();
        let mut t = 0.0;
        c.bench_function(&format!("control_step_arm7_{name}"), |b| {
            b.iter(|| {
                t += 1e-3;
                let result = controller.step(
                    t,
                    1e-3,
                    std::hint::black_box(&input),
                    std::hint::black_box(&mut out),
                );
                std::hint::black_box(result).expect("step");
            })
        });
    }
}

/// The parts of the step, to see where the time goes.
fn step_parts(c: &mut Criterion) {
    let dq = [0.1, -0.2, 0.1, 0.3, -0.1, 0.2, 0.1];
    let mut terms = robot_model::Terms::<7>::default();
    c.bench_function("part_model_terms_arm7", |b| {
        b.iter(|| {
            Model.terms(
                std::hint::black_box(&HOME),
                std::hint::black_box(&dq),
                &mut terms,
            )
        })
    });
    let jacobian = nalgebra::SMatrix::<f64, 6, 7>::from_fn(|r, col| terms.jacobian[col][r]);
    let gram = jacobian * jacobian.transpose();
    let mut tracker = control::damped_least_squares::SmallestSingularValueTracker::default();
    c.bench_function("part_sigma_min_tracker_6x6", |b| {
        b.iter(|| tracker.update(std::hint::black_box(&gram), &[1.0; 6]))
    });
    c.bench_function("part_sigma_min_exact_6x6", |b| {
        b.iter(|| {
            control::damped_least_squares::smallest_singular_value(
                std::hint::black_box(&gram),
                &[1.0; 6],
            )
        })
    });
}

criterion_group!(benches, step_parts, control_step);
criterion_main!(benches);
