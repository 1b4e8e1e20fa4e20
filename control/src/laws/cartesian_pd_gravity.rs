//! Cartesian PD + gravity compensation, τ = g + Jᵀ(K_P x̃ + K_D(ẋ_d − Jq̇)) (seed 002
//! "Operational Space PD Control with gravity compensation", eq. (3): τ = g + J_AᵀK_P x̃ −
//! J_AᵀK_D J_A q̇ for ẋ_d = 0; its Lyapunov function V = ½q̇ᵀMq̇ + ½x̃ᵀK_P x̃ decreases).

use nalgebra::{SMatrix, SVector, Vector6};

/// τ = g + Jᵀ(K_P e + K_D ė), with ė = ẋ_d − Jq̇ (selected axes).
pub fn cartesian_pd_gravity<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    error: &Vector6<f64>,
    error_rate: &Vector6<f64>,
    kp: &Vector6<f64>,
    kd: &Vector6<f64>,
    gravity: &SVector<f64, N>,
) -> SVector<f64, N> {
    let force = kp.component_mul(error) + kd.component_mul(error_rate);
    gravity + selected_jacobian.transpose() * force
}
