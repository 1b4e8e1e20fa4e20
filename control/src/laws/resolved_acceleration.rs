//! Resolved acceleration + joint computed torque (seed 001 "Inverse kinematics + joint
//! computed torque"): q̈_d = J#(v − J̇q̇) + (I − J#J) q̈₀, τ = M q̈_d + c + g, which gives
//! ẍ = J q̈ + J̇q̇ = v in closed loop.

use nalgebra::{SMatrix, SVector, Vector6};

use crate::damped_pseudo_inverse::DampedPseudoInverse;

/// Task and nullspace parts (M J#(v − J̇q̇) + c + g, M(I − J#J)q̈₀) of the law above.
///
/// The nullspace part is returned separately so the caller can clamp it like the
/// nullspace torque of the other laws.
#[allow(clippy::too_many_arguments)]
pub fn resolved_acceleration<const N: usize>(
    selected_jacobian: &SMatrix<f64, 6, N>,
    pseudo_inverse: &DampedPseudoInverse,
    acceleration_command: &Vector6<f64>,
    jacobian_dot_qdot: &Vector6<f64>,
    posture_acceleration: &SVector<f64, N>,
    mass: &SMatrix<f64, N, N>,
    coriolis: &SVector<f64, N>,
    gravity: &SVector<f64, N>,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let task_acceleration = pseudo_inverse.apply(
        selected_jacobian,
        &(acceleration_command - jacobian_dot_qdot),
    );
    let null_acceleration = posture_acceleration
        - pseudo_inverse.apply(
            selected_jacobian,
            &(selected_jacobian * posture_acceleration),
        );
    (
        mass * task_acceleration + coriolis + gravity,
        mass * null_acceleration,
    )
}
