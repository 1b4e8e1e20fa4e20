//! Coulomb friction with stiction as a stick–slip state machine whose mode is frozen over
//! each integrator sub-step, so that within a sub-step the dynamics are smooth and the
//! Runge–Kutta method keeps its order (a regularised tanh(q̇/v_s) law would be stiff: |∂τ/∂q̇| = c/v_s).
//!
//! Per joint with level c > 0, at the start of a sub-step:
//! - q̇ ≠ 0: sliding, friction −c sign(q̇) for the whole sub-step;
//! - q̇ = 0: a stick candidate. The candidates are held (q̈ = 0, the rest of the robot
//!   solved with them locked) and the holding torque τ_h each needs is computed; while
//!   one exceeds its level, the joint with the largest excess |τ_h| − c is released to
//!   slide against friction c sign(τ_h) (opposing the motion it starts) and the rest
//!   re-solved. A held joint stays exactly still (q̈ = 0, q̇ = 0 at every Runge–Kutta stage).
//!
//! At the end of a sub-step a sliding joint whose velocity reversed sign is stopped
//! (q̇ = 0), and becomes a stick candidate. The reversal instant is resolved to the
//! sub-step, so the velocity error at a stop is at most |q̈| h.

use fmu::ModelError;

/// The stick/slip mode of every joint for one sub-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlipModes<const N: usize> {
    /// Held by stiction (q̈ = 0).
    pub held: [bool; N],
    /// Friction torque of the sliding joints (0 for held or frictionless joints).
    pub friction: [f64; N],
    /// Direction of motion of the sliding joints (+1, −1; 0 held or frictionless).
    pub direction: [f64; N],
}

impl<const N: usize> SlipModes<N> {
    /// No joint has Coulomb friction.
    pub fn free() -> Self {
        SlipModes {
            held: [false; N],
            friction: [0.0; N],
            direction: [0.0; N],
        }
    }
}

/// The modes at q̇ for levels `coulomb`; `holding(modes, qdd)` evaluates the forward
/// dynamics with the `modes.held` joints locked and the sliding joints' `modes.friction`
/// applied, and returns the holding torques of the held joints.
pub fn release_stuck_joints<const N: usize>(
    coulomb: &[f64; N],
    dq: &[f64; N],
    mut holding: impl FnMut(&SlipModes<N>, &mut [f64; N]) -> Result<[f64; N], ModelError>,
) -> Result<SlipModes<N>, ModelError> {
    let mut modes = SlipModes::free();
    for i in 0..N {
        if coulomb[i] > 0.0 {
            if dq[i] == 0.0 {
                modes.held[i] = true;
            } else {
                modes.direction[i] = dq[i].signum();
                modes.friction[i] = -coulomb[i] * modes.direction[i];
            }
        }
    }
    let mut qdd = [0.0; N];
    while modes.held.iter().any(|h| *h) {
        let tau_h = holding(&modes, &mut qdd)?;
        let worst = (0..N)
            .filter(|i| modes.held[*i])
            .map(|i| (i, tau_h[i].abs() - coulomb[i]))
            .filter(|(_, excess)| *excess > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((i, _)) = worst else { break };
        modes.held[i] = false;
        modes.direction[i] = -tau_h[i].signum();
        modes.friction[i] = coulomb[i] * tau_h[i].signum();
    }
    Ok(modes)
}

/// Stops (q̇_i = 0) every sliding joint whose velocity no longer has its mode's direction.
pub fn stop_at_velocity_reversal<const N: usize>(modes: &SlipModes<N>, dq: &mut [f64; N]) {
    for (v, direction) in dq.iter_mut().zip(modes.direction) {
        if direction != 0.0 && *v * direction <= 0.0 {
            *v = 0.0;
        }
    }
}
