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

fn add_scaled<const N: usize>(x: &[f64; N], k: &[f64; N], h: f64) -> [f64; N] {
    std::array::from_fn(|i| x[i] + h * k[i])
}

/// One RK4 step of length h; `torque(t, state)` is evaluated at each of the four stages.
pub fn rk4_step<R: RobotModel<N>, const N: usize>(
    model: &R,
    t: f64,
    h: f64,
    state: &State<N>,
    mut torque: impl FnMut(f64, &State<N>) -> [f64; N],
) -> State<N> {
    let derivative = |t: f64, s: &State<N>, torque: &mut dyn FnMut(f64, &State<N>) -> [f64; N]| {
        let tau = torque(t, s);
        (s.dq, forward_dynamics(model, &s.q, &s.dq, &tau))
    };
    let (k1q, k1v) = derivative(t, state, &mut torque);
    let s2 = State {
        q: add_scaled(&state.q, &k1q, 0.5 * h),
        dq: add_scaled(&state.dq, &k1v, 0.5 * h),
    };
    let (k2q, k2v) = derivative(t + 0.5 * h, &s2, &mut torque);
    let s3 = State {
        q: add_scaled(&state.q, &k2q, 0.5 * h),
        dq: add_scaled(&state.dq, &k2v, 0.5 * h),
    };
    let (k3q, k3v) = derivative(t + 0.5 * h, &s3, &mut torque);
    let s4 = State {
        q: add_scaled(&state.q, &k3q, h),
        dq: add_scaled(&state.dq, &k3v, h),
    };
    let (k4q, k4v) = derivative(t + h, &s4, &mut torque);
    State {
        q: std::array::from_fn(|i| {
            state.q[i] + h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i])
        }),
        dq: std::array::from_fn(|i| {
            state.dq[i] + h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])
        }),
    }
}
