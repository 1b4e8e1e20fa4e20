//! Resolved motion rate control (Whitney 1969; seed 004 "Resolved motion rate control"):
//! δq = J⁻¹δx, here with the damped pseudo-inverse and a feedback term,
//! q̇ = J#(ẋ_d + K e), which closes the loop at the end effector.

use nalgebra::{SMatrix, SVector, Vector6};

use crate::damped_pseudo_inverse::DampedPseudoInverse;
use crate::error::ControlError;

/// Joint velocity q̇ = J#(ẋ_d + K e) with J# = Jᵀ(JJᵀ + λ²I)⁻¹ (all six rows selected).
pub fn resolved_motion_rate<const N: usize>(
    jacobian: &SMatrix<f64, 6, N>,
    desired_twist: &Vector6<f64>,
    error: &Vector6<f64>,
    gain: f64,
    damping_squared: f64,
) -> Result<SVector<f64, N>, ControlError> {
    let gram = jacobian * jacobian.transpose();
    let pseudo_inverse = DampedPseudoInverse::new(&gram, &[1.0; 6], damping_squared)?;
    Ok(pseudo_inverse.apply(jacobian, &(desired_twist + error * gain)))
}
