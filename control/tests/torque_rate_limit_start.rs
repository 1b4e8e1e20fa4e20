//! The torque-rate limit at the first step after `new`/`reset`: the torque before it is
//! zero (what the error path holds and what the plant was given), so the first step is
//! rate-limited from zero; `set_previous_torque` seeds another start (bumpless transfer).

use control::{Controller, Inputs, Outputs, Params};
use robot_model::RobotModel;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const RATE: f64 = 100.0;
const DT: f64 = 1e-3;

fn input() -> Inputs<7> {
    Inputs {
        q: HOME,
        p_d: [0.35, 0.05, 0.45],
        quat_d: [0.0, 1.0, 0.0, 0.0],
        ..Inputs::default()
    }
}

fn params(tau_rate_max: f64) -> Params<7> {
    Params {
        tau_rate_max: [tau_rate_max; 7],
        ..Params::with_effort_limits(&<robots::arm7::Model as RobotModel<7>>::JOINT_LIMITS)
    }
}

fn largest(tau: &[f64; 7]) -> f64 {
    tau.iter().fold(0.0, |m, t| m.max(t.abs()))
}

#[test]
fn first_step_after_new_and_reset_is_rate_limited_from_zero() {
    let mut unlimited = Controller::new(robots::arm7::Model, params(f64::INFINITY)).expect("valid");
    let mut free = Outputs::default();
    unlimited.step(0.0, DT, &input(), &mut free).expect("step");
    // Gravity alone needs tens of N·m at home, far more than one step's RATE·DT = 0.1 N·m.
    assert!(largest(&free.tau) > 10.0 * RATE * DT, "{:?}", free.tau);

    let mut limited = Controller::new(robots::arm7::Model, params(RATE)).expect("valid");
    let mut out = Outputs::default();
    limited.step(0.0, DT, &input(), &mut out).expect("step");
    assert!(
        largest(&out.tau) <= RATE * DT * (1.0 + 1e-12),
        "{:?}",
        out.tau
    );
    assert!(out.saturated, "the rate limit acted and is reported");
    for i in 0..7 {
        // Each joint moved from zero towards the unlimited torque.
        let expected = free.tau[i].clamp(-RATE * DT, RATE * DT);
        assert!((out.tau[i] - expected).abs() <= 1e-12, "joint {i}");
    }
    for k in 1..200 {
        limited
            .step(k as f64 * DT, DT, &input(), &mut out)
            .expect("step");
    }
    let before_reset = largest(&out.tau);
    assert!(before_reset > 10.0 * RATE * DT);
    limited.reset();
    limited.step(0.2, DT, &input(), &mut out).expect("step");
    println!(
        "first step: unlimited max |tau| {:.2} N·m, rate-limited {:.3} N·m; before reset {before_reset:.2} N·m, first after reset {:.3} N·m",
        largest(&free.tau),
        RATE * DT,
        largest(&out.tau)
    );
    assert!(largest(&out.tau) <= RATE * DT * (1.0 + 1e-12));
}

#[test]
fn seeded_previous_torque_gives_a_bumpless_start() {
    let mut unlimited = Controller::new(robots::arm7::Model, params(f64::INFINITY)).expect("valid");
    let mut free = Outputs::default();
    unlimited.step(0.0, DT, &input(), &mut free).expect("step");

    let mut seeded = Controller::new(robots::arm7::Model, params(RATE)).expect("valid");
    assert!(seeded.set_previous_torque(&[f64::NAN; 7]).is_err());
    seeded
        .set_previous_torque(&free.tau)
        .expect("finite torque");
    let mut out = Outputs::default();
    seeded.step(0.0, DT, &input(), &mut out).expect("step");
    assert_eq!(out.tau, free.tau);
    assert!(!out.saturated);
}
