//! The plant as a real robot (issue 11): sub-step count, numeric CRBA/RNEA against the
//! generated model, Coulomb stick and slip, sensor noise, latency, actuator saturation,
//! hard stops, FMU-state round trips and rejection of bad parameter values, through the
//! in-process FMI instance (the same code the C ABI calls).

use fmu::fmi2_types::{Fmi2CallbackFunctions, Fmi2Status};
use fmu::instance::Instance;
use fmu::logger::Logger;
use fmu::FmuModel;
use fmu_conformance::figures::record_figures;
use fmu_conformance::{callbacks_with_sink, LogSink};
use fmu_plant::body_parameters::scaled_bodies;
use fmu_plant::forward_dynamics::{mass_matrix_and_forces, Payload};
use fmu_plant::joint_transform::joint_transforms;
use fmu_plant::plant_model::{chain, sub_step_count};
use fmu_plant::robot::{Model, DOF, JOINT_LIMITS};
use fmu_plant::{crba, rnea, PlantModel};
use robot_model::{RobotModel, Terms};

const STEP: f64 = 1e-3;

fn vr(name: &str) -> u32 {
    PlantModel::variables()
        .by_name(name)
        .map(|(vr, _)| vr)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn joint_vrs(name: &str) -> Vec<u32> {
    (1..=DOF).map(|i| vr(&format!("{name}[{i}]"))).collect()
}

/// One in-process plant instance with a capturing logger.
struct Plant {
    instance: Instance<PlantModel>,
    sink: Box<LogSink>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    time: f64,
}

impl Plant {
    fn new() -> Self {
        let (sink, callbacks) = callbacks_with_sink();
        let logger = Logger::new(
            callbacks.logger,
            callbacks.component_environment,
            "plant",
            false,
        );
        let mut instance = Instance::new(logger, None);
        assert_eq!(instance.setup_experiment(0.0, None), Fmi2Status::Ok);
        assert_eq!(instance.enter_initialization_mode(), Fmi2Status::Ok);
        Plant {
            instance,
            sink,
            _callbacks: callbacks,
            time: 0.0,
        }
    }

    fn set_real(&mut self, name: &str, value: f64) -> Fmi2Status {
        self.instance
            .set_values::<f64>("fmi2SetReal", &[vr(name)], |_| value)
    }

    fn set_integer(&mut self, name: &str, value: i32) -> Fmi2Status {
        self.instance
            .set_values::<i32>("fmi2SetInteger", &[vr(name)], |_| value)
    }

    fn set_joints(&mut self, name: &str, values: &[f64; DOF]) -> Fmi2Status {
        self.instance
            .set_values::<f64>("fmi2SetReal", &joint_vrs(name), |i| values[i])
    }

    /// Initialised plant with the given Real and Integer parameters.
    fn with(reals: &[(&str, f64)], integers: &[(&str, i32)]) -> Self {
        let mut plant = Plant::new();
        for (name, value) in reals {
            assert_eq!(plant.set_real(name, *value), Fmi2Status::Ok, "{name}");
        }
        for (name, value) in integers {
            assert_eq!(plant.set_integer(name, *value), Fmi2Status::Ok, "{name}");
        }
        plant.exit();
        plant
    }

    fn exit(&mut self) {
        assert_eq!(
            self.instance.exit_initialization_mode(),
            Fmi2Status::Ok,
            "{:?}",
            self.sink.records()
        );
    }

    /// (q, q̇) outputs.
    fn outputs(&mut self) -> Vec<f64> {
        let vrs: Vec<u32> = joint_vrs("q").into_iter().chain(joint_vrs("dq")).collect();
        let mut out = vec![0.0; vrs.len()];
        let status = self
            .instance
            .get_values::<f64>("fmi2GetReal", &vrs, |i, v| out[i] = v);
        assert_eq!(status, Fmi2Status::Ok);
        out
    }

    /// Sets τ, steps 1 ms, returns the (q, q̇) outputs.
    fn step(&mut self, tau: &[f64; DOF]) -> Vec<f64> {
        assert_eq!(self.set_joints("tau", tau), Fmi2Status::Ok);
        let status = self.instance.do_step(self.time, STEP);
        assert_eq!(status, Fmi2Status::Ok, "{:?}", self.sink.records());
        self.time += STEP;
        self.outputs()
    }
}

fn start_configuration() -> [f64; DOF] {
    std::array::from_fn(|i| 0.3 + 0.1 * i as f64)
}

fn gravity(q: &[f64; DOF]) -> [f64; DOF] {
    let mut g = [0.0; DOF];
    Model.gravity(q, &mut g);
    g
}

fn q0_parameters(q0: &[f64; DOF]) -> Vec<(String, f64)> {
    (0..DOF)
        .map(|i| (format!("q0[{}]", i + 1), q0[i]))
        .collect()
}

fn with_q0(q0: &[f64; DOF], reals: &[(&str, f64)], integers: &[(&str, i32)]) -> Plant {
    let start = q0_parameters(q0);
    let mut all: Vec<(&str, f64)> = start.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    all.extend_from_slice(reals);
    Plant::with(&all, integers)
}

#[test]
fn a_step_a_hair_above_a_multiple_keeps_the_sub_step_count() {
    assert_eq!(sub_step_count(0.001, 1e-4), Some(10));
    assert_eq!(sub_step_count(0.001000000000000001, 1e-4), Some(10));
    assert_eq!(sub_step_count(0.001 * (1.0 + 1e-12), 1e-4), Some(10));
    assert_eq!(sub_step_count(0.00101, 1e-4), Some(11));
    assert_eq!(sub_step_count(1e-5, 1e-4), Some(1));
    assert_eq!(sub_step_count(1.0, 1e-12), None);
}

/// Numeric CRBA/RNEA on the exported bodies at scale 1 is the generated model (also with
/// the payload lumped into the last body vs the generated Jₚ formulation).
#[test]
fn numeric_crba_and_rnea_on_the_exported_bodies_equal_the_generated_model() {
    let ones = [1.0; DOF];
    let mut worst: f64 = 0.0;
    for payload in [
        Payload::default(),
        Payload {
            mass: 1.3,
            com: [0.02, -0.01, 0.07],
        },
    ] {
        let bodies = scaled_bodies(&chain::BODIES, &chain::TIP, &ones, &ones, &payload);
        for k in 0..20 {
            let q: [f64; DOF] =
                std::array::from_fn(|i| ((k * 7 + i * 3) as f64 * 0.77).sin() * 2.0);
            let dq: [f64; DOF] = std::array::from_fn(|i| ((k * 5 + i) as f64 * 1.3).cos() * 1.5);
            let mut terms = Terms::<DOF>::default();
            Model.terms(&q, &dq, &mut terms);
            let zero = [0.0; DOF];
            let (m_ref, f_ref) =
                mass_matrix_and_forces(&terms, Model::GRAVITY, &dq, &zero, &zero, &payload);
            let m = crba::mass_matrix(
                &chain::BODIES,
                &bodies,
                &joint_transforms(&chain::BODIES, &q),
            );
            let b = rnea::bias_forces(
                &chain::BODIES,
                &bodies,
                &joint_transforms(&chain::BODIES, &q),
                chain::CHAIN_GRAVITY,
                &dq,
            );
            let scale = m_ref.abs().max() + f_ref.abs().max();
            worst = worst.max((m - m_ref).abs().max() / scale);
            for i in 0..DOF {
                worst = worst.max((b[i] + f_ref[i]).abs() / scale);
            }
        }
    }
    println!("numeric CRBA/RNEA vs generated: max relative difference {worst:.2e}");
    record_figures(
        "plant numeric model vs generated",
        "arm7",
        &[("worst_relative_difference", worst)],
    );
    // 10× the documented 4.3e-16 (docs/validation.md §5, "numeric model").
    assert!(worst < 4.3e-15, "numeric model differs by {worst:e}");
}

/// Below its Coulomb level a joint under gravity compensation stays put; above, it starts
/// with q̈ = M⁻¹ eⱼ (τ_extra − coulomb).
#[test]
fn coulomb_friction_holds_below_the_level_and_slides_above() {
    let q0 = start_configuration();
    let g = gravity(&q0);
    let j = 3;
    let level = 2.0;
    let coulomb = format!("coulomb[{}]", j + 1);
    // Below: 0.9 × level on joint j, the others exactly compensated.
    let mut tau = g;
    tau[j] += 0.9 * level;
    let mut held = with_q0(&q0, &[(&coulomb, level)], &[]);
    let mut free = with_q0(&q0, &[], &[]);
    let (mut held_q, mut free_q) = (vec![], vec![]);
    for _ in 0..1000 {
        held_q = held.step(&tau);
        free_q = free.step(&tau);
    }
    let held_moved = (0..DOF)
        .map(|i| (held_q[i] - q0[i]).abs())
        .fold(0.0, f64::max);
    let moved_free = (free_q[j] - q0[j]).abs();
    println!("Coulomb {level} N·m, torque 0.9×level for 1 s: max |Δq| {held_moved:.2e} rad (without friction {moved_free:.3} rad)");
    assert!(held_moved < 1e-3, "held joint moved {held_moved:e} rad");
    assert!(moved_free > 1e-2, "without friction the joint should move");
    // Above: 1.5 × level; compare the 20 ms displacement with ½ (M⁻¹)ⱼⱼ (0.5 level) t².
    let mut tau = g;
    tau[j] += 1.5 * level;
    let mut sliding = with_q0(&q0, &[(&coulomb, level)], &[]);
    let mut q = vec![];
    for _ in 0..20 {
        q = sliding.step(&tau);
    }
    let mut m = [[0.0; DOF]; DOF];
    Model.mass_matrix(&q0, &mut m);
    let m = nalgebra::SMatrix::<f64, DOF, DOF>::from_fn(|r, c| m[c][r]);
    let inverse = m.try_inverse().expect("M invertible");
    let expected = 0.5 * inverse[(j, j)] * 0.5 * level * 0.02f64.powi(2);
    let moved = q[j] - q0[j];
    let slide_error = ((moved - expected) / expected).abs();
    println!("Coulomb {level} N·m, torque 1.5×level: Δq(20 ms) {moved:.4e} rad, expected {expected:.4e} rad");
    record_figures(
        "plant coulomb friction",
        "arm7",
        &[
            ("held_max_dq_rad", held_moved),
            ("free_dq_rad", moved_free),
            ("slide_dq_rad", moved),
            ("slide_relative_error", slide_error),
        ],
    );
    assert!(slide_error < 0.05, "{moved} vs {expected}");
}

fn noisy_run(seed: i32, std_q: f64, std_dq: f64, steps: usize) -> Vec<Vec<f64>> {
    let q0 = start_configuration();
    let g = gravity(&q0);
    let stds: Vec<(String, f64)> = (1..=DOF)
        .flat_map(|i| {
            [
                (format!("noise_q_std[{i}]"), std_q),
                (format!("noise_dq_std[{i}]"), std_dq),
            ]
        })
        .collect();
    let reals: Vec<(&str, f64)> = stds.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let mut plant = with_q0(&q0, &reals, &[("noise_seed", seed)]);
    (0..steps).map(|_| plant.step(&g)).collect()
}

#[test]
fn sensor_noise_is_seeded_and_has_the_set_standard_deviation() {
    let a = noisy_run(42, 1e-3, 2e-2, 200);
    assert_eq!(a, noisy_run(42, 1e-3, 2e-2, 200), "same seed, same outputs");
    assert_ne!(
        a,
        noisy_run(43, 1e-3, 2e-2, 200),
        "another seed, other outputs"
    );
    let q0 = start_configuration();
    let samples = noisy_run(7, 1e-3, 2e-2, 10_000);
    let mut worst: f64 = 0.0;
    for (i, q0_i) in q0.iter().enumerate() {
        for (column, centre, std) in [(i, *q0_i, 1e-3), (DOF + i, 0.0, 2e-2)] {
            let x: Vec<f64> = samples.iter().map(|s| s[column] - centre).collect();
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            let sample_std =
                (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
            assert!(
                ((sample_std - std) / std).abs() < 0.05,
                "output {column}: sample std {sample_std:e} vs {std:e}"
            );
            worst = worst.max(((sample_std - std) / std).abs());
        }
    }
    record_figures(
        "plant sensor noise",
        "arm7",
        &[("worst_std_relative_error", worst)],
    );
}

#[test]
fn encoder_quantisation_rounds_q_to_the_resolution() {
    let q0 = start_configuration();
    let resolution = 2.0 * std::f64::consts::PI / 4096.0;
    let mut plant = with_q0(&q0, &[("encoder_resolution[2]", resolution)], &[]);
    let q = plant.step(&[0.0; DOF]);
    let counts = q[1] / resolution;
    assert_eq!(counts, counts.round(), "q[2] = {} is not a multiple", q[1]);
    assert!((q[1] - q0[1]).abs() > 1e-6 || (q[1] - q0[1]).abs() <= resolution);
}

/// A torque sequence that excites every joint.
fn torque(n: usize) -> [f64; DOF] {
    let g = gravity(&start_configuration());
    std::array::from_fn(|i| g[i] + 3.0 * ((n as f64) * 0.05 + i as f64).sin())
}

#[test]
fn output_and_input_delays_shift_the_sequences_by_exactly_k_steps() {
    let q0 = start_configuration();
    let k = 7;
    let mut plain = with_q0(&q0, &[], &[]);
    let mut late_out = with_q0(&q0, &[], &[("output_delay_steps", k as i32)]);
    let mut late_in = with_q0(&q0, &[], &[("input_delay_steps", k as i32)]);
    let mut shifted_in = with_q0(&q0, &[], &[]);
    // The input delay line starts filled with the τ at initialization (0 here).
    let (mut a, mut b, mut c, mut d) = (vec![], vec![], vec![], vec![]);
    for n in 0..60 {
        a.push(plain.step(&torque(n)));
        b.push(late_out.step(&torque(n)));
        c.push(late_in.step(&torque(n)));
        d.push(shifted_in.step(&if n >= k { torque(n - k) } else { [0.0; DOF] }));
    }
    for n in k..60 {
        assert_eq!(b[n], a[n - k], "output delay at step {n}");
    }
    assert_eq!(c, d, "input delay");
    assert_ne!(a, c, "the delay changes the motion");
}

#[test]
fn actuator_saturation_clamps_the_applied_torque() {
    let q0 = start_configuration();
    let limit = 5.0;
    let mut saturated = with_q0(&q0, &[("tau_limit[2]", limit)], &[]);
    let mut reference = with_q0(&q0, &[], &[]);
    let mut big = [0.0; DOF];
    big[1] = 1e3;
    let mut clamped = [0.0; DOF];
    clamped[1] = limit;
    for _ in 0..20 {
        assert_eq!(saturated.step(&big), reference.step(&clamped));
    }
    let (_, variable) = PlantModel::variables().by_name("tau_limit[1]").unwrap();
    let fmu::variable::VariableKind::Real { start, .. } = variable.kind else {
        panic!()
    };
    assert_eq!(
        start, JOINT_LIMITS[0].effort,
        "tau_limit defaults to the URDF effort"
    );
}

#[test]
fn hard_stops_keep_a_joint_driven_into_its_limit_near_it() {
    // Mid-range, inside every limit (start_configuration() is beyond arm7's joint 4 limit).
    let mut q0: [f64; DOF] = std::array::from_fn(|i| {
        let limit = JOINT_LIMITS[i];
        if limit.lower.is_finite() && limit.upper.is_finite() {
            0.5 * (limit.lower + limit.upper)
        } else {
            0.0
        }
    });
    let upper = JOINT_LIMITS[0].upper;
    q0[0] = upper - 0.01;
    let stiffness = 1e4;
    let mut tau = gravity(&q0);
    tau[0] += 20.0;
    let mut stopped = with_q0(
        &q0,
        &[
            ("hard_stop_stiffness", stiffness),
            ("hard_stop_damping", 50.0),
        ],
        &[],
    );
    let mut unstopped = with_q0(&q0, &[], &[]);
    let (mut q, mut q_free) = (vec![], vec![]);
    for _ in 0..1000 {
        q = stopped.step(&tau);
        q_free = unstopped.step(&tau);
    }
    println!(
        "hard stop k = {stiffness}: q₁ − upper after 1 s = {:.2e} rad (without: {:.3} rad)",
        q[0] - upper,
        q_free[0] - upper
    );
    assert!(
        q[0] - upper < 5.0 * 20.0 / stiffness,
        "penetration {}",
        q[0] - upper
    );
    assert!(q_free[0] - upper > 0.1, "without stops it passes the limit");
    record_figures(
        "plant hard stop",
        "arm7",
        &[
            ("past_limit_rad", q[0] - upper),
            ("past_limit_without_rad", q_free[0] - upper),
        ],
    );
}

#[test]
fn fmu_state_round_trip_continues_noise_and_delays_bit_for_bit() {
    let q0 = start_configuration();
    let mut plant = with_q0(
        &q0,
        &[
            ("noise_q_std[1]", 1e-3),
            ("noise_dq_std[4]", 1e-2),
            ("coulomb[3]", 1.0),
            ("armature[2]", 0.1),
            ("mass_scale[5]", 1.2),
        ],
        &[
            ("output_delay_steps", 3),
            ("input_delay_steps", 2),
            ("noise_seed", 9),
        ],
    );
    for n in 0..50 {
        plant.step(&torque(n));
    }
    let saved = plant.instance.save_state();
    let bytes = Instance::<PlantModel>::serialize(&saved).expect("serialize");
    let time = plant.time;
    let first: Vec<Vec<f64>> = (50..80).map(|n| plant.step(&torque(n))).collect();
    plant.instance.restore_state(&saved);
    plant.time = time;
    let again: Vec<Vec<f64>> = (50..80).map(|n| plant.step(&torque(n))).collect();
    assert_eq!(first, again, "get/set FMU state");
    let restored = plant.instance.deserialize(&bytes).expect("deserialize");
    plant.instance.restore_state(&restored);
    plant.time = time;
    let third: Vec<Vec<f64>> = (50..80).map(|n| plant.step(&torque(n))).collect();
    assert_eq!(first, third, "serialized FMU state");
}

#[test]
fn bad_parameter_values_are_rejected_naming_the_variable() {
    let cases: [(&str, f64); 10] = [
        ("armature[1]", -0.1),
        ("coulomb[2]", f64::NAN),
        ("tau_limit[3]", -1.0),
        ("noise_q_std[1]", -1e-3),
        ("noise_dq_std[2]", f64::INFINITY),
        ("encoder_resolution[1]", -1e-4),
        ("mass_scale[2]", -1.0),
        ("inertia_scale[3]", f64::NAN),
        ("hard_stop_stiffness", -5.0),
        ("hard_stop_damping", -1.0),
    ];
    for (name, value) in cases {
        let mut plant = Plant::new();
        assert_eq!(
            plant.set_real(name, value),
            Fmi2Status::Error,
            "{name} = {value}"
        );
        let log = plant.sink.records();
        assert!(
            log.iter()
                .any(|r| r.status == Fmi2Status::Error && r.message.contains(name)),
            "{name}: {log:?}"
        );
    }
    for name in ["output_delay_steps", "input_delay_steps"] {
        for value in [-1, fmu_plant::delay_line::MAX_DELAY_STEPS as i32 + 1] {
            let mut plant = Plant::new();
            assert_eq!(
                plant.set_integer(name, value),
                Fmi2Status::Error,
                "{name} = {value}"
            );
            assert!(plant
                .sink
                .records()
                .iter()
                .any(|r| r.message.contains(name)));
        }
    }
    // The largest documented delay is accepted.
    let mut plant = Plant::new();
    assert_eq!(
        plant.set_integer(
            "output_delay_steps",
            fmu_plant::delay_line::MAX_DELAY_STEPS as i32
        ),
        Fmi2Status::Ok
    );
}
