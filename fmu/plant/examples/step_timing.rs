//! Where the plant's doStep time goes, robust on a loaded machine: the minimum over 200
//! batches of 200 calls of each piece (model terms, Cholesky, numeric CRBA/RNEA) and of a
//! whole 1 ms doStep (set τ, step, get outputs) with every effect off, all on but body
//! mismatch, and all on. Run:
//! `cargo run --release -p fmu-plant --example step_timing`.

use fmu::fmi2_types::Fmi2Status;
use fmu::instance::Instance;
use fmu::logger::Logger;
use fmu::{Causality, FmuModel};
use fmu_conformance::callbacks_with_sink;
use fmu_plant::body_parameters::scaled_bodies;
use fmu_plant::forward_dynamics::Payload;
use fmu_plant::joint_transform::joint_transforms;
use fmu_plant::plant_model::chain;
use fmu_plant::robot::{Model, DOF, JOINT_LIMITS};
use fmu_plant::{crba, rnea, PlantModel};
use robot_model::{RobotModel, Terms};
use std::hint::black_box;
use std::time::Instant;

/// Minimum over batches of the mean time of one call [ns].
fn min_time(mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..200 {
        let start = Instant::now();
        for _ in 0..200 {
            f();
        }
        best = best.min(start.elapsed().as_secs_f64() / 200.0 * 1e9);
    }
    best
}

/// The middle of every joint's range (inside the hard stops).
fn mid_range() -> [f64; DOF] {
    std::array::from_fn(|i| {
        let limit = JOINT_LIMITS[i];
        if limit.lower.is_finite() && limit.upper.is_finite() {
            0.5 * (limit.lower + limit.upper)
        } else {
            0.0
        }
    })
}

fn vr(name: &str) -> u32 {
    PlantModel::variables()
        .by_name(name)
        .map(|(vr, _)| vr)
        .expect("variable")
}

fn plant(all_on: bool, mismatch: bool, integrator_step: Option<f64>) -> Instance<PlantModel> {
    let (_sink, callbacks) = callbacks_with_sink();
    let logger = Logger::new(
        callbacks.logger,
        callbacks.component_environment,
        "t",
        false,
    );
    std::mem::forget(callbacks);
    let mut instance = Instance::<PlantModel>::new(logger, None);
    instance.setup_experiment(0.0, None);
    instance.enter_initialization_mode();
    let mut reals: Vec<(String, f64)> = (0..DOF)
        .map(|i| (format!("q0[{}]", i + 1), mid_range()[i]))
        .collect();
    if let Some(h) = integrator_step {
        reals.push(("integrator_step".to_owned(), h));
    }
    if all_on {
        for i in 1..=DOF {
            reals.extend([
                (format!("armature[{i}]"), 0.05),
                (format!("coulomb[{i}]"), 0.5),
                (format!("friction[{i}]"), 0.1),
                (format!("noise_q_std[{i}]"), 1e-4),
                (format!("noise_dq_std[{i}]"), 1e-3),
                (format!("encoder_resolution[{i}]"), 1e-5),
            ]);
            if mismatch {
                reals.extend([
                    (format!("mass_scale[{i}]"), 1.1),
                    (format!("inertia_scale[{i}]"), 0.9),
                ]);
            }
        }
        reals.extend([
            ("hard_stop_stiffness".to_owned(), 1e4),
            ("payload_mass".to_owned(), 0.5),
        ]);
        for (name, value) in [("output_delay_steps", 2), ("input_delay_steps", 1)] {
            instance.set_values::<i32>("fmi2SetInteger", &[vr(name)], |_| value);
        }
    }
    for (name, value) in &reals {
        assert_eq!(
            instance.set_values::<f64>("fmi2SetReal", &[vr(name)], |_| *value),
            Fmi2Status::Ok
        );
    }
    assert_eq!(instance.exit_initialization_mode(), Fmi2Status::Ok);
    instance
}

fn main() {
    let q = mid_range();
    let dq: [f64; DOF] = std::array::from_fn(|i| 0.2 - 0.05 * i as f64);
    let mut terms = Terms::<DOF>::default();
    println!(
        "terms (fused, with J, J̇q̇, FK): {:.0} ns",
        min_time(|| Model.terms(black_box(&q), &dq, &mut terms))
    );
    let (mut m, mut c, mut g) = ([[0.0; DOF]; DOF], [0.0; DOF], [0.0; DOF]);
    println!(
        "mass_matrix + coriolis + gravity: {:.0} ns",
        min_time(|| {
            Model.mass_matrix(black_box(&q), &mut m);
            Model.coriolis(black_box(&q), &dq, &mut c);
            Model.gravity(black_box(&q), &mut g);
        })
    );
    let matrix = nalgebra::SMatrix::<f64, DOF, DOF>::from_fn(|r, col| m[col][r]);
    let rhs = nalgebra::SVector::<f64, DOF>::from_fn(|i, _| c[i]);
    println!(
        "control::cholesky factor + solve: {:.0} ns",
        min_time(|| {
            black_box(
                control::cholesky::CholeskyFactor::new(black_box(&matrix)).map(|ch| ch.solve(&rhs)),
            );
        })
    );
    println!(
        "nalgebra Cholesky + solve: {:.0} ns",
        min_time(|| {
            black_box(nalgebra::Cholesky::new(black_box(matrix)).map(|ch| ch.solve(&rhs)));
        })
    );
    let ones = [1.1; DOF];
    let bodies = scaled_bodies(
        &chain::BODIES,
        &chain::TIP,
        &ones,
        &ones,
        &Payload::default(),
    );
    println!(
        "numeric CRBA + RNEA (scaled bodies): {:.0} ns",
        min_time(|| {
            black_box(crba::mass_matrix(
                &chain::BODIES,
                &bodies,
                &joint_transforms(&chain::BODIES, black_box(&q)),
            ));
            black_box(rnea::bias_forces(
                &chain::BODIES,
                &bodies,
                &joint_transforms(&chain::BODIES, &q),
                chain::CHAIN_GRAVITY,
                &dq,
            ));
        })
    );
    let table = PlantModel::variables();
    let inputs = fmu_conformance::real_vrs(table, Causality::Input);
    let outputs = fmu_conformance::real_vrs(table, Causality::Output);
    Model.gravity(&q, &mut g);
    for (label, all_on, mismatch, h) in [
        (
            "every effect off, default integrator_step",
            false,
            false,
            None,
        ),
        (
            "every effect off, integrator_step 1e-4 (10 sub-steps)",
            false,
            false,
            Some(1e-4),
        ),
        (
            "all effects on but body mismatch (generated model path)",
            true,
            false,
            None,
        ),
        ("all effects on, default integrator_step", true, true, None),
    ] {
        let mut instance = plant(all_on, mismatch, h);
        let (mut time, mut n) = (0.0, 0u64);
        let mut out = vec![0.0; outputs.len()];
        let t = min_time(|| {
            n += 1;
            let wiggle = 0.3 * ((n % 1000) as f64 * 0.00628).sin();
            instance.set_values::<f64>("fmi2SetReal", &inputs, |i| g[i] + wiggle);
            assert_eq!(instance.do_step(time, 1e-3), Fmi2Status::Ok);
            time += 1e-3;
            instance.get_values::<f64>("fmi2GetReal", &outputs, |i, v| out[i] = v);
        });
        println!("doStep 1 ms, {label}: {:.2} µs", t / 1e3);
    }
}
