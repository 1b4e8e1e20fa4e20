//! One communication point of the plant in-process (the code fmi2SetReal/fmi2DoStep/
//! fmi2GetReal call): set τ, step 1 ms, get q, q̇, p, quat — with every effect off
//! (defaults), and with all on (armature, Coulomb friction on every joint, hard stops,
//! noise, quantisation, both delays, a payload and body mismatch), from mid-range. Run:
//! `cargo bench -p fmu-plant --bench plant_do_step`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmu::fmi2_types::Fmi2Status;
use fmu::instance::Instance;
use fmu::logger::Logger;
use fmu::{Causality, FmuModel};
use fmu_conformance::callbacks_with_sink;
use fmu_plant::robot::{Model, DOF, JOINT_LIMITS};
use fmu_plant::PlantModel;
use robot_model::RobotModel;
use std::hint::black_box;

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
        .unwrap_or_else(|| panic!("{name}"))
}

fn bench(c: &mut Criterion) {
    let table = PlantModel::variables();
    let inputs = fmu_conformance::real_vrs(table, Causality::Input);
    let outputs = fmu_conformance::real_vrs(table, Causality::Output);
    let q0 = mid_range();
    let mut g = [0.0; DOF];
    Model.gravity(&q0, &mut g);
    for (label, all_on) in [("all effects off", false), ("all effects on", true)] {
        let (_sink, callbacks) = callbacks_with_sink();
        let logger = Logger::new(
            callbacks.logger,
            callbacks.component_environment,
            "b",
            false,
        );
        let mut instance = Instance::<PlantModel>::new(logger, None);
        instance.setup_experiment(0.0, None);
        instance.enter_initialization_mode();
        let mut reals: Vec<(String, f64)> = (0..DOF)
            .map(|i| (format!("q0[{}]", i + 1), q0[i]))
            .collect();
        if all_on {
            for i in 1..=DOF {
                reals.extend([
                    (format!("armature[{i}]"), 0.05),
                    (format!("coulomb[{i}]"), 0.5),
                    (format!("friction[{i}]"), 0.1),
                    (format!("noise_q_std[{i}]"), 1e-4),
                    (format!("noise_dq_std[{i}]"), 1e-3),
                    (format!("encoder_resolution[{i}]"), 1e-5),
                    (format!("mass_scale[{i}]"), 1.1),
                    (format!("inertia_scale[{i}]"), 0.9),
                ]);
            }
            reals.extend([
                ("hard_stop_stiffness".to_owned(), 1e4),
                ("hard_stop_damping".to_owned(), 10.0),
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
        let start = instance.save_state();
        let mut time = 0.0;
        let mut out = vec![0.0; outputs.len()];
        let mut n = 0u64;
        c.bench_function(&format!("plant doStep 1 ms, {label}"), |b| {
            b.iter(|| {
                n += 1;
                // Back to the start state every 500 steps (one FMU-state restore per 500
                // steps), so that the open-loop robot never wanders into a hard stop.
                if n.is_multiple_of(500) {
                    instance.restore_state(&start);
                    time = 0.0;
                }
                // A small oscillation about gravity compensation.
                let wiggle = 0.3 * ((n % 500) as f64 * 0.01257).sin();
                instance.set_values::<f64>("fmi2SetReal", &inputs, |i| g[i] + wiggle);
                let status = instance.do_step(time, 1e-3);
                assert_eq!(status, Fmi2Status::Ok);
                time += 1e-3;
                instance.get_values::<f64>("fmi2GetReal", &outputs, |i, v| out[i] = v);
                black_box(&out);
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
