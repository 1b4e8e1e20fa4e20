//! Cartesian PD laws (2, 3) on arm7 sampled at 1 kHz: which task gains settle.
//!
//! In laws 2 and 3, K_P and K_D are a spring and damper at the end effector (N/m, N·m/rad,
//! N·s/m, N·m·s/rad), not accelerations: the joint-space damping they put on joint i is
//! (JᵀK_D J)_ii, and the sampled (1 ms zero-order hold) loop is unstable once that over the
//! joint's inertia M_ii times Δt exceeds about 2. arm7's last joint has M₇₇ ≈ 0.0034 kg·m²
//! and a unit angular Jacobian column, so the orientation damping must stay well below
//! 2·0.0034/0.001 ≈ 6.8 N·m·s/rad. The acceleration-level defaults (K_P = 400, ζ = 1,
//! i.e. K_D = 40 on every axis, right for law 4) are therefore not usable for laws 2 and 3
//! on this arm; the gains below are (docs/control.md, "Cartesian PD gains").

mod common;

use common::rk4_plant::{rk4_step, State};
use control::{Controller, Inputs, Law, Outputs, Params};
use robot_model::RobotModel;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// Final position and orientation error and the largest |q̇| after `duration` from a
/// 3 cm / 0.1 rad offset start, at 1 kHz (4 RK4 sub-steps); None if the loop blew up.
fn regulate(params: Params<7>, duration: f64) -> Option<(f64, f64, f64)> {
    let model = robots::arm7::Model;
    let mut controller = Controller::new(model, params).ok()?;
    let mut out = Outputs::default();
    let mut target = Outputs::default();
    // The target is the home pose; start from a perturbed posture.
    Controller::new(model, Params::default())
        .ok()?
        .step(
            0.0,
            1e-3,
            &Inputs {
                q: HOME,
                ..Inputs::default()
            },
            &mut target,
        )
        .ok()?;
    let q0: [f64; 7] = std::array::from_fn(|i| HOME[i] + 0.04 * ((i as f64) * 1.7).sin());
    let mut state = State {
        q: q0,
        dq: [0.0; 7],
    };
    let steps = (duration / 1e-3).round() as usize;
    let mut max_speed: f64 = 0.0;
    for k in 0..steps {
        let input = Inputs {
            q: state.q,
            dq: state.dq,
            p_d: target.p,
            quat_d: target.quat,
            ..Inputs::default()
        };
        controller
            .step(k as f64 * 1e-3, 1e-3, &input, &mut out)
            .ok()?;
        let tau = out.tau;
        for sub in 0..4 {
            state = rk4_step(
                &model,
                k as f64 * 1e-3 + sub as f64 * 2.5e-4,
                2.5e-4,
                &state,
                |_, _| tau,
            );
        }
        if !state.q.iter().chain(&state.dq).all(|v| v.is_finite()) {
            return None;
        }
        if k * 2 > steps {
            max_speed = max_speed.max(state.dq.iter().fold(0.0, |m, v| m.max(v.abs())));
        }
    }
    Some((out.err_pos, out.err_ori, max_speed))
}

/// Recommended Cartesian PD gains for arm7 at 1 kHz (docs/control.md): translational
/// K_P = 400 N/m with ζ = 1 (K_D = 40 N·s/m), rotational K_P = 10 N·m/rad (K_D = 6.3).
const PD_KP: [f64; 6] = [400.0, 400.0, 400.0, 10.0, 10.0, 10.0];
/// Recommended joint damping of law 3 for arm7 at 1 kHz [N·m·s/rad].
const PD_KD_JOINT: [f64; 7] = [2.0; 7];

fn law_params(law: Law) -> Params<7> {
    Params {
        law,
        ..Params::with_effort_limits(&<robots::arm7::Model as RobotModel<7>>::JOINT_LIMITS)
    }
}

fn figures(result: Option<(f64, f64, f64)>) -> String {
    match result {
        Some((pos, ori, speed)) => format!("{pos:.2e} m, {ori:.2e} rad, {speed:.2e} rad/s"),
        None => "diverged".to_string(),
    }
}

fn settled(result: Option<(f64, f64, f64)>) -> bool {
    matches!(result, Some((pos, ori, _)) if pos < 1e-5 && ori < 1e-4)
}

#[test]
fn cartesian_pd_defaults_do_not_settle_on_arm7_at_1khz_and_the_documented_gains_do() {
    let law2_default = regulate(law_params(Law::CartesianPdGravity), 5.0);
    let law2_tuned = regulate(
        Params {
            kp: PD_KP,
            ..law_params(Law::CartesianPdGravity)
        },
        5.0,
    );
    let law3_default = regulate(law_params(Law::CartesianPdJointDamping), 5.0);
    let law3_tuned = regulate(
        Params {
            kd_joint: PD_KD_JOINT,
            ..law_params(Law::CartesianPdJointDamping)
        },
        5.0,
    );
    println!(
        "arm7, 1 kHz, 5 s from a 0.04 rad posture offset (err_pos m, err_ori rad, max |dq| rad/s in the last 2.5 s):\n\
         law 2 defaults {}\n law 2 kp {PD_KP:?} {}\n\
         law 3 defaults {}\n law 3 kd_joint 2 {}",
        figures(law2_default),
        figures(law2_tuned),
        figures(law3_default),
        figures(law3_tuned)
    );
    assert!(
        !settled(law2_default),
        "the documented limitation no longer holds"
    );
    assert!(
        !settled(law3_default),
        "the documented limitation no longer holds"
    );
    assert!(settled(law2_tuned));
    assert!(settled(law3_tuned));
    // docs/control.md quotes these figures; each is held within 10× of its value
    // (the unsettled ones from both sides, so a change of the failure shows too).
    within_ten_times(law2_default, (0.23, 0.10), "law 2 defaults");
    within_ten_times(law3_default, (5.8e-3, 2.5e-2), "law 3 defaults");
    below_ten_times(law2_tuned, (1.7e-7, 1.2e-5), "law 2 tuned");
    below_ten_times(law3_tuned, (1.3e-6, 4e-8), "law 3 tuned");
}

/// Panics unless the final (position, orientation) error is within 10× of `documented`
/// from above and below.
fn within_ten_times(result: Option<(f64, f64, f64)>, documented: (f64, f64), run: &str) {
    let Some((pos, ori, _)) = result else {
        panic!("{run} diverged")
    };
    for (value, doc) in [(pos, documented.0), (ori, documented.1)] {
        assert!(
            value <= 10.0 * doc && value >= doc / 10.0,
            "{run}: {value:e} is not within 10× of the documented {doc:e}"
        );
    }
}

/// Panics unless the final (position, orientation) error is at most 10× `documented`.
fn below_ten_times(result: Option<(f64, f64, f64)>, documented: (f64, f64), run: &str) {
    let Some((pos, ori, _)) = result else {
        panic!("{run} diverged")
    };
    for (value, doc) in [(pos, documented.0), (ori, documented.1)] {
        assert!(
            value <= 10.0 * doc,
            "{run}: {value:e} is above 10× the documented {doc:e}"
        );
    }
}
