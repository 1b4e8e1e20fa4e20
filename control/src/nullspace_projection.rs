//! Nullspace posture torque and its projection (seed 000 "Nullspace – Torque":
//! τ_N = (I − Jᵀ J_A^{#T}) τ₀; seed 001 "Cartesian PD + gravity compensation", postural
//! task τ₀ = K_q(q₀ − q) − K_q̇ q̇).
//!
//! Dynamically consistent (A = M): J̄ = M⁻¹JᵀΛ, so (I − JᵀJ̄ᵀ)τ₀ = τ₀ − JᵀΛ(M⁻¹Jᵀ)ᵀτ₀ and
//! J M⁻¹ τ_N = 0 — the posture torque causes no task acceleration. Kinematic (A = I):
//! (I − JᵀJ#ᵀ)τ₀ = τ₀ − JᵀG⁻¹Jτ₀, which causes no task *force* but may accelerate it.

use nalgebra::{SMatrix, SVector};

use crate::damped_pseudo_inverse::DampedPseudoInverse;
use crate::operational_space_inertia::OperationalSpaceInertia;

/// Posture torque τ₀ = K_q(q₀ − q) − K_q̇ q̇.
#[inline(always)]
pub fn posture_torque<const N: usize>(
    q: &SVector<f64, N>,
    dq: &SVector<f64, N>,
    posture: &SVector<f64, N>,
    kp_null: f64,
    kd_null: f64,
) -> SVector<f64, N> {
    (posture - q) * kp_null - dq * kd_null
}

/// (I − Jᵀ J̄ᵀ) τ₀ with J̄ = M⁻¹JᵀΛ (dynamically consistent projector).
#[inline(always)]
pub fn project_dynamically_consistent<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    inertia: &OperationalSpaceInertia<'_, N>,
    tau0: &SVector<f64, N>,
) -> SVector<f64, N> {
    let task_force = inertia.apply_lambda(&inertia.task_mobility(tau0));
    tau0 - selected_jacobian.transpose() * task_force
}

/// (I − Jᵀ J#ᵀ) τ₀ = τ₀ − Jᵀ G⁻¹ J τ₀ (kinematic projector).
pub fn project_kinematic<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    pseudo_inverse: &DampedPseudoInverse,
    tau0: &SVector<f64, N>,
) -> SVector<f64, N> {
    let task_force = pseudo_inverse.solve_gram(&(selected_jacobian * tau0));
    tau0 - selected_jacobian.transpose() * task_force
}

/// Scale τ_N uniformly so that max |τ_N,i| ≤ τ_N,max; scaling keeps it in the nullspace.
#[inline(always)]
pub fn clamp_nullspace_torque<const N: usize>(tau_null: &mut SVector<f64, N>, tau_null_max: f64) {
    let largest = tau_null.amax();
    if largest > tau_null_max {
        *tau_null *= tau_null_max / largest;
    }
}
