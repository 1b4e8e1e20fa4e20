//! Physics of the plant: energy conservation of the RK4-integrated dynamics (with and
//! without payload), dissipation by friction, and gravity-compensated hold through the C ABI.

use control::integrators::dormand_prince_step;
use control::integrators::rk4_step;
use fmu::FmuModel;
use fmu_conformance::{FmuLibrary, TestInstance};
use fmu_plant::forward_dynamics::{
    forward_dynamics, mass_matrix_and_forces, DynamicsParameters, Payload,
};

/// Which Runge–Kutta method integrates.
#[derive(Clone, Copy, Debug)]
enum Integrator {
    Rk4,
    DormandPrince,
}
use fmu_plant::robot::{Model, DOF};
use fmu_plant::PlantModel;
use robot_model::{RobotModel, Terms};

const ZERO: [f64; DOF] = [0.0; DOF];

/// Generalised gravity including the payload: g_tot(q) = g(q) − m Jₚᵀ g₀ (= −forces at q̇ = 0, τ = 0).
fn total_gravity(q: &[f64; DOF], payload: &Payload) -> [f64; DOF] {
    let mut terms = Terms::<DOF>::default();
    Model.terms(q, &ZERO, &mut terms);
    let (_, force) = mass_matrix_and_forces(&terms, Model::GRAVITY, &ZERO, &ZERO, &ZERO, payload);
    std::array::from_fn(|i| -force[i])
}

/// U(q) − U(0) = ∫₀¹ g_tot(s q)ᵀ q ds, by 40-panel composite 5-point Gauss–Legendre quadrature.
fn potential_energy(q: &[f64; DOF], payload: &Payload) -> f64 {
    const NODES: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let panels = 40;
    let mut total = 0.0;
    for k in 0..panels {
        let (a, b) = (k as f64 / panels as f64, (k + 1) as f64 / panels as f64);
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
            let g = total_gravity(&q.map(|qi| s * qi), payload);
            total += 0.5 * (b - a) * w * g.iter().zip(q).map(|(gi, qi)| gi * qi).sum::<f64>();
        }
    }
    total
}

/// E = ½ q̇ᵀ M_tot(q) q̇ + U(q).
fn energy(q: &[f64; DOF], dq: &[f64; DOF], payload: &Payload) -> f64 {
    let mut terms = Terms::<DOF>::default();
    Model.terms(q, dq, &mut terms);
    let (mass, _) = mass_matrix_and_forces(&terms, Model::GRAVITY, dq, &ZERO, &ZERO, payload);
    let v = nalgebra::SVector::<f64, DOF>::from_column_slice(dq);
    0.5 * (v.transpose() * mass * v)[(0, 0)] + potential_energy(q, payload)
}

/// Integrates `seconds` from (q0, 0) with τ = 0; returns the energies at every 0.01 s.
fn energies(
    integrator: Integrator,
    q0: [f64; DOF],
    friction: [f64; DOF],
    payload: Payload,
    h: f64,
    seconds: f64,
) -> Vec<f64> {
    let (mut q, mut dq) = (q0, ZERO);
    let mut out = vec![energy(&q, &dq, &payload)];
    let steps = (seconds / h).round() as usize;
    let every = (0.01 / h).round() as usize;
    let parameters = DynamicsParameters {
        armature: ZERO,
        viscous: friction,
        payload,
        bodies: None,
    };
    for k in 1..=steps {
        let acceleration = |q: &[f64; DOF], dq: &[f64; DOF], qdd: &mut [f64; DOF]| {
            forward_dynamics(&Model, &parameters, q, dq, &ZERO, &[false; DOF], qdd).map(|_| ())
        };
        match integrator {
            Integrator::Rk4 => rk4_step(&mut q, &mut dq, h, acceleration),
            Integrator::DormandPrince => dormand_prince_step(&mut q, &mut dq, h, acceleration),
        }
        .unwrap();
        if k % every == 0 {
            out.push(energy(&q, &dq, &payload));
        }
    }
    out
}

fn start_configuration() -> [f64; DOF] {
    std::array::from_fn(|i| 0.3 + 0.1 * i as f64)
}

fn max_drift(e: &[f64]) -> f64 {
    e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max)
}

#[test]
fn energy_is_conserved_without_friction() {
    let e = energies(
        Integrator::Rk4,
        start_configuration(),
        ZERO,
        Payload::default(),
        1e-4,
        0.5,
    );
    let drift = max_drift(&e);
    println!("energy drift without payload over 0.5 s at h = 1e-4: {drift:.3e} J ({} samples, E0 = {:.6} J)", e.len(), e[0]);
    assert!(drift < 1e-8, "energy drift {drift:e} J");
}

/// The plant's integrator (Dormand–Prince 5) at the default `integrator_step` must keep the
/// same bound; RK4 figures printed for comparison.
#[test]
fn energy_is_conserved_at_the_default_integrator_step() {
    let table = PlantModel::variables();
    let (_, variable) = table.by_name("integrator_step").expect("integrator_step");
    let fmu::variable::VariableKind::Real { start: h, .. } = variable.kind else {
        panic!("integrator_step is not Real")
    };
    // The table of docs/benchmarks.md (and docs/fmu.md): each drift within 10× of its entry.
    for (integrator, h_try, documented) in [
        (Integrator::Rk4, 1e-3, 7.8e-7),
        (Integrator::Rk4, 5e-4, 5.0e-8),
        (Integrator::Rk4, 1e-3 / 3.0, 1.005e-8),
        (Integrator::Rk4, 2.5e-4, 3.2e-9),
        (Integrator::DormandPrince, 1e-3, 4.0e-10),
        (Integrator::DormandPrince, 5e-4, 1.2e-11),
    ] {
        let e = energies(
            integrator,
            start_configuration(),
            ZERO,
            Payload::default(),
            h_try,
            0.5,
        );
        let drift = max_drift(&e);
        println!("energy drift over 0.5 s, {integrator:?} at h = {h_try:e}: {drift:.3e} J");
        assert!(
            drift <= 10.0 * documented,
            "{integrator:?} at h = {h_try:e}: drift {drift:e} J above 10× the documented {documented:e} J"
        );
    }
    let e = energies(
        Integrator::DormandPrince,
        start_configuration(),
        ZERO,
        Payload::default(),
        h,
        0.5,
    );
    let drift = max_drift(&e);
    println!("energy drift over 0.5 s with the plant's integrator at its default h = {h:e}: {drift:.3e} J");
    // docs/fmu.md: 4.0e-10 J at the default h.
    assert!(
        drift < 4.0e-9,
        "energy drift {drift:e} J at the default h = {h:e}"
    );
}

#[test]
fn energy_is_conserved_with_an_offset_payload() {
    let payload = Payload {
        mass: 2.0,
        com: [0.05, -0.03, 0.1],
    };
    let e = energies(
        Integrator::Rk4,
        start_configuration(),
        ZERO,
        payload,
        1e-4,
        0.5,
    );
    let drift = max_drift(&e);
    println!("energy drift with a 2 kg offset payload over 0.5 s at h = 1e-4: {drift:.3e} J (E0 = {:.6} J)", e[0]);
    assert!(drift < 1e-8, "energy drift {drift:e} J");
}

#[test]
fn friction_only_dissipates() {
    let e = energies(
        Integrator::Rk4,
        start_configuration(),
        [0.5; DOF],
        Payload::default(),
        1e-4,
        0.5,
    );
    assert!(
        e.windows(2).all(|w| w[1] <= w[0] + 1e-12),
        "energy increased with friction: {e:?}"
    );
    assert!(e[e.len() - 1] < e[0] - 1e-3, "friction dissipated nothing");
}

fn library() -> FmuLibrary {
    let exe = std::env::current_exe().expect("test executable path");
    FmuLibrary::load(&exe.parent().expect("deps dir").join("libfmu_plant.so"))
        .expect("load the plant cdylib")
}

/// Through the C ABI: τ = g_tot(q0) holds the robot at q0 for 1 s (with and without payload).
#[test]
fn gravity_compensation_holds_the_robot_still() {
    let library = library();
    let table = PlantModel::variables();
    let vr = |name: String| {
        table
            .by_name(&name)
            .map(|(vr, _)| vr)
            .unwrap_or_else(|| panic!("no variable {name}"))
    };
    let q0 = start_configuration();
    for payload in [
        Payload::default(),
        Payload {
            mass: 1.5,
            com: [0.0, 0.02, 0.08],
        },
    ] {
        let mut parameters: Vec<(u32, f64)> = (0..DOF)
            .map(|i| (vr(format!("q0[{}]", i + 1)), q0[i]))
            .collect();
        parameters.push((vr("payload_mass".into()), payload.mass));
        parameters.extend((0..3).map(|i| (vr(format!("payload_com[{}]", i + 1)), payload.com[i])));
        let tau = total_gravity(&q0, &payload);
        let inputs: Vec<(u32, f64)> = (0..DOF)
            .map(|i| (vr(format!("tau[{}]", i + 1)), tau[i]))
            .collect();
        let observed: Vec<u32> = (0..DOF).map(|i| vr(format!("q[{}]", i + 1))).collect();
        let inst = TestInstance::new(&library, "hold", &PlantModel::info().guid).unwrap();
        inst.initialize(&parameters).unwrap();
        let trace = inst.run(0.0, 0.001, 1000, &inputs, &observed).unwrap();
        let deviation = trace
            .iter()
            .flat_map(|q| q.iter().zip(&q0).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        println!(
            "gravity-compensated hold, payload {} kg: max |q - q0| over 1 s = {deviation:.3e} rad",
            payload.mass
        );
        assert!(deviation < 1e-9, "drifted {deviation:e} rad");
        // Without compensation the same robot falls: the check can fail.
        let falling = TestInstance::new(&library, "fall", &PlantModel::info().guid).unwrap();
        falling.initialize(&parameters).unwrap();
        let trace = falling.run(0.0, 0.001, 100, &[], &observed).unwrap();
        let fall = trace[99]
            .iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            fall > 1e-3,
            "uncompensated robot did not move ({fall:e} rad)"
        );
    }
}
