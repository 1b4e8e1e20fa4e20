//! Kinetic energy ½q̇ᵀM(q)q̇ of a model (for Lyapunov and energy checks).

use nalgebra::{SMatrix, SVector};
use robot_model::RobotModel;

/// T = ½ q̇ᵀ M(q) q̇.
pub fn kinetic_energy<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &[f64; N],
    dq: &[f64; N],
) -> f64 {
    let mut mass = [[0.0; N]; N];
    model.mass_matrix(q, &mut mass);
    let mass = SMatrix::<f64, N, N>::from_fn(|r, c| mass[c][r]);
    let dq = SVector::<f64, N>::from(*dq);
    0.5 * dq.dot(&(mass * dq))
}
