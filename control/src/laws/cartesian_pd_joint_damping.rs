//! Cartesian PD + gravity with damping at the joints, τ = g + JᵀK_P x̃ − K_Dj q̇ (seed 002
//! "Operational Space PD Control", Remark 2: spring at the end effector, dampers at the joints).

use nalgebra::{SMatrix, SVector, Vector6};

/// τ = g + Jᵀ K_P e − K_Dj q̇.
pub fn cartesian_pd_joint_damping<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    error: &Vector6<f64>,
    kp: &Vector6<f64>,
    dq: &SVector<f64, N>,
    kd_joint: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
) -> SVector<f64, N> {
    gravity + selected_jacobian.transpose() * kp.component_mul(error) - kd_joint.component_mul(dq)
}
