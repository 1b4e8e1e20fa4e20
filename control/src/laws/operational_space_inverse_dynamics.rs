//! Operational-space inverse dynamics (Khatib), seed 001 "Computed torque in Cartesian
//! space" and seed 004 "Operational space inverse dynamics":
//!
//! Λẍ + μ = F with Λ = (JM⁻¹Jᵀ)⁻¹ and μ = Λ(JM⁻¹c − J̇q̇) (gravity handled in joint
//! space), so F = Λv + μ and τ = JᵀF + g gives ẍ = v, i.e. with
//! v = ẍ_d + K_D ė + K_P e the linear error dynamics ë + K_D ė + K_P e = 0.
//! Valid for redundant arms because Λ is formed from the mobility JM⁻¹Jᵀ, not J⁻¹.

use nalgebra::{SVector, Vector6};

use crate::operational_space_inertia::OperationalSpaceInertia;

/// τ = Jᵀ Λ (v − J̇q̇ + J M⁻¹ c) + g (nullspace term added by the caller).
///
/// `coriolis` is zero when Coriolis compensation is off; `jacobian_dot_qdot` is S J̇q̇.
pub fn operational_space_inverse_dynamics<const N: usize>(
    selected_jacobian: &nalgebra::SMatrix<f64, 6, N>,
    inertia: &OperationalSpaceInertia<'_, N>,
    acceleration_command: &Vector6<f64>,
    jacobian_dot_qdot: &Vector6<f64>,
    coriolis: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
) -> SVector<f64, N> {
    let coriolis_acceleration = inertia.task_mobility(coriolis);
    let force =
        inertia.apply_lambda(&(acceleration_command - jacobian_dot_qdot + coriolis_acceleration));
    selected_jacobian.transpose() * force + gravity
}
