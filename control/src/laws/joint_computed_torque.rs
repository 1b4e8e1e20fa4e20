//! Joint-space inverse dynamics (computed torque), τ = M(K_Pj(q₀ − q) − K_Dj q̇) + c + g
//! (seed 002 "Operational Space Inverse Dynamics Control": τ = B(q)y + n(q, q̇), ÿ = q̈).

use nalgebra::{SMatrix, SVector};

/// τ = M y + c + g with y = K_Pj(q_d − q) − K_Dj q̇ (regulation to q_d).
#[allow(clippy::too_many_arguments)]
pub fn joint_computed_torque<const N: usize>(
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    q_desired: &SVector<f64, N>,
    kp_joint: &SVector<f64, N>,
    kd_joint: &SVector<f64, N>,
    mass: &SMatrix<f64, N, N>,
    coriolis: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
) -> SVector<f64, N> {
    let acceleration = kp_joint.component_mul(&(q_desired - q)) - kd_joint.component_mul(dq);
    mass * acceleration + coriolis + gravity
}
