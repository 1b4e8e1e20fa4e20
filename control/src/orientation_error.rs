//! Orientation error for the geometric Jacobian, from unit quaternions.
//!
//! We use the **rotation vector** of the error rotation R_d Rᵀ, expressed in the base
//! frame: e_o = θk with q_e = q_d ⊗ q⁻¹ taken in the hemisphere w ≥ 0. Reasons:
//! - it is the natural companion of the geometric Jacobian's angular velocity ω
//!   (for small errors ė_o ≈ ω_d − ω, so the PD law on e_o is the PD law of the seeds,
//!   seed 002 "Operational Space Inverse Dynamics Control", with x̃ = (p̃, e_o));
//! - its magnitude is the true rotation angle, continuous and strictly increasing up
//!   to 180°, whereas the quaternion vector part sin(θ/2)k flattens out and loses
//!   gain beyond 90° (and the restoring torque *falls* towards 180°);
//! - the hemisphere check makes q and −q (the same rotation) give the same error.
//!
//! At exactly 180° the axis is ambiguous (any of ±k); the error there is still bounded
//! (‖e_o‖ = π) and, with clipping (`err_clip_ori`), the commanded torque stays finite.

use nalgebra::{UnitQuaternion, Vector3};

use crate::quaternion::rotation_vector;

/// e_o = log(q_d ⊗ q⁻¹) as a base-frame rotation vector, shortest way (w ≥ 0 hemisphere).
#[inline(always)]
pub fn orientation_error(
    desired: &UnitQuaternion<f64>,
    actual: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    rotation_vector(&(desired * actual.inverse()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quaternion::from_rotation_vector;

    #[test]
    fn error_rotates_actual_onto_desired() {
        let actual = from_rotation_vector(&Vector3::new(0.4, -0.2, 0.9));
        let e = Vector3::new(-0.7, 0.1, 0.3);
        let desired = from_rotation_vector(&e) * actual;
        assert!((orientation_error(&desired, &actual) - e).norm() < 1e-12);
    }

    #[test]
    fn error_magnitude_grows_monotonically_to_pi() {
        let axis = Vector3::new(1.0, 2.0, -1.0).normalize();
        let actual = UnitQuaternion::identity();
        let mut previous = -1.0;
        for step in 0..=180 {
            let angle = (step as f64).to_radians().min(std::f64::consts::PI - 1e-9);
            let desired = from_rotation_vector(&(axis * angle));
            let magnitude = orientation_error(&desired, &actual).norm();
            assert!(magnitude > previous);
            assert!((magnitude - angle).abs() < 1e-9);
            previous = magnitude;
        }
    }
}
