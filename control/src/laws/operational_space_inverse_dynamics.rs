//! Operational-space inverse dynamics (Khatib), seed 001 "Computed torque in Cartesian
//! space" and seed 004 "Operational space inverse dynamics":
//!
//! Λẍ + μ = F with Λ = (JM⁻¹Jᵀ)⁻¹ and μ = Λ(JM⁻¹c − J̇q̇) (gravity handled in joint
//! space), so F = Λv + μ and τ = JᵀF + g gives ẍ = v, i.e. with
//! v = ẍ_d + K_D ė + K_P e the linear error dynamics ë + K_D ė + K_P e = 0.
//! Valid for redundant arms because Λ is formed from the mobility JM⁻¹Jᵀ, not J⁻¹.

use nalgebra::{SMatrix, SVector, Vector6};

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

/// The OSID torque and the dynamically consistent projection of the posture torque τ₀
/// together, sharing every factorisation and substitution: one forward substitution
/// through the factor of M for [c, τ₀] (J M⁻¹ c and J M⁻¹ τ₀), one solve with the factor
/// of Λ⁻¹ for both task forces, one Jᵀ product for both. Returns
/// (Jᵀ Λ (v − J̇q̇ + J M⁻¹ c) + g, (I − Jᵀ J̄ᵀ) τ₀ with J̄ = M⁻¹JᵀΛ), equal to round-off to
/// [`operational_space_inverse_dynamics`] and
/// [`crate::nullspace_projection::project_dynamically_consistent`] (unit test below).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn operational_space_inverse_dynamics_with_posture<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    inertia: &OperationalSpaceInertia<'_, N>,
    acceleration_command: &Vector6<f64>,
    jacobian_dot_qdot: &Vector6<f64>,
    coriolis: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
    posture_torque: &SVector<f64, N>,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let torques = SMatrix::<f64, N, 2>::from_columns(&[*coriolis, *posture_torque]);
    let mut task_accelerations = inertia.task_mobility_columns(&torques);
    let command = acceleration_command - jacobian_dot_qdot;
    for axis in 0..6 {
        // Same association as (v − J̇q̇) + J M⁻¹ c in the single-vector law.
        task_accelerations[(axis, 0)] += command[axis];
    }
    let forces = inertia.apply_lambda_columns(&task_accelerations);
    let joint_forces = selected_jacobian.transpose() * forces;
    let task_torque = joint_forces.column(0) + gravity;
    let projected = posture_torque - joint_forces.column(1);
    (task_torque, projected)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cholesky::CholeskyFactor;
    use crate::nullspace_projection::project_dynamically_consistent;

    #[test]
    fn fused_law_and_projection_equal_the_separate_ones() {
        let a = SMatrix::<f64, 7, 7>::from_fn(|r, c| ((r * 3 + c * 5) as f64).sin() * 0.3);
        let mass = a * a.transpose() + SMatrix::<f64, 7, 7>::identity();
        let jacobian = SMatrix::<f64, 6, 7>::from_fn(|r, c| {
            ((r * 13 + c * 7) % 11) as f64 / 11.0 - 0.5 + if r == c { 1.0 } else { 0.0 }
        });
        let factor = CholeskyFactor::new(&mass).expect("SPD");
        let inertia =
            OperationalSpaceInertia::compute(&factor, &jacobian, &[1.0; 6], 0.0).expect("regular");
        let v = Vector6::new(1.0, -2.0, 0.5, 0.3, -0.7, 2.0);
        let jdqd = Vector6::new(0.1, 0.2, -0.3, 0.05, 0.0, -0.4);
        let c = SVector::<f64, 7>::from_fn(|i, _| (i as f64 * 0.7).sin());
        let g = SVector::<f64, 7>::from_fn(|i, _| (i as f64 * 1.3).cos() * 5.0);
        let tau0 = SVector::<f64, 7>::from_fn(|i, _| 0.5 - 0.2 * i as f64);
        let (task, null) = operational_space_inverse_dynamics_with_posture(
            &jacobian, &inertia, &v, &jdqd, &c, &g, &tau0,
        );
        let task_reference =
            operational_space_inverse_dynamics(&jacobian, &inertia, &v, &jdqd, &c, &g);
        let null_reference = project_dynamically_consistent(&jacobian, &inertia, &tau0);
        assert!((task - task_reference).norm() <= 1e-14 * task_reference.norm());
        assert!((null - null_reference).norm() <= 1e-14 * null_reference.norm());
        // And the projected torque causes no task acceleration: J M⁻¹ τ_N = 0.
        let leak = jacobian * factor.solve(&null);
        assert!(leak.norm() <= 1e-12 * tau0.norm(), "J M⁻¹ τ_N = {leak}");
    }
}
