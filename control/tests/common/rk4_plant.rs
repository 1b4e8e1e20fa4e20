//! Fixed-step RK4 integration of M(q)q̈ + c(q, q̇) + g(q) = τ for any RobotModel.

use nalgebra::{SMatrix, SVector};
use robot_model::{RobotModel, Terms};

/// Joint state (q, q̇).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<const N: usize> {
    /// Joint positions.
    pub q: [f64; N],
    /// Joint velocities.
    pub dq: [f64; N],
}

/// q̈ = M⁻¹(τ − c − g) of the model at (q, q̇).
pub fn forward_dynamics<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &[f64; N],
    dq: &[f64; N],
    tau: &[f64; N],
) -> [f64; N] {
    let mut terms = Terms::<N>::default();
    model.terms(q, dq, &mut terms);
    let mass = SMatrix::<f64, N, N>::from_fn(|row, col| terms.mass_matrix[col][row]);
    let rhs = SVector::<f64, N>::from_fn(|i, _| tau[i] - terms.coriolis[i] - terms.gravity[i]);
    let ddq = mass
        .cholesky()
        .expect("test plant: mass matrix must be positive definite")
        .solve(&rhs);
    ddq.into()
}

/// One RK4 step of length h (`control::integrators::rk4_step_in_time`); `torque(t, state)`
/// is evaluated at each of the four stages.
pub fn rk4_step<R: RobotModel<N>, const N: usize>(
    model: &R,
    t: f64,
    h: f64,
    state: &State<N>,
    mut torque: impl FnMut(f64, &State<N>) -> [f64; N],
) -> State<N> {
    let mut next = *state;
    control::integrators::rk4_step_in_time(t, &mut next.q, &mut next.dq, h, |t, q, dq, ddq| {
        let tau = torque(t, &State { q: *q, dq: *dq });
        *ddq = forward_dynamics(model, q, dq, &tau);
        Ok::<(), ()>(())
    })
    .expect("infallible");
    next
}
