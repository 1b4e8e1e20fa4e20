//! Joint-space PD + gravity compensation, τ = g(q) + K_Pj(q₀ − q) − K_Dj q̇ (the
//! joint-space regulator of seed 001 "Panoramic view"; baseline).

use nalgebra::SVector;

/// τ = g + K_Pj(q_d − q) − K_Dj q̇.
pub fn joint_pd_gravity<const N: usize>(
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    q_desired: &SVector<f64, N>,
    kp_joint: &SVector<f64, N>,
    kd_joint: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
) -> SVector<f64, N> {
    gravity + kp_joint.component_mul(&(q_desired - q)) - kd_joint.component_mul(dq)
}
