//! Minimum-jerk point-to-point motion, orientation by slerp with the same time scaling.
//!
//! s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T ∈ [0, 1] (zero velocity and acceleration at both
//! ends). Position p = p₀ + s(p₁ − p₀). Orientation q = q₀ ⊗ exp(s φ) with the
//! body-frame rotation vector φ = log(q₀⁻¹ ⊗ q₁) (the slerp path, shortest way); its
//! angular velocity is ω = R₀ φ ṡ and ω̇ = R₀ φ s̈, since the axis is constant.

use nalgebra::{UnitQuaternion, Vector3};

use super::{stack, ReferenceSample};
use crate::quaternion::{from_rotation_vector, rotation_vector};

/// Minimum-jerk motion from a start pose to a target pose over `duration` seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinimumJerk {
    start_position: Vector3<f64>,
    target_position: Vector3<f64>,
    start_orientation: UnitQuaternion<f64>,
    /// φ = log(q₀⁻¹ q₁), body frame of the start orientation.
    body_rotation: Vector3<f64>,
    duration: f64,
}

impl MinimumJerk {
    /// Path from (p₀, q₀) to (p₁, q₁) lasting `duration` > 0 (validated by `Params`).
    pub fn new(
        start_position: Vector3<f64>,
        start_orientation: UnitQuaternion<f64>,
        target_position: Vector3<f64>,
        target_orientation: UnitQuaternion<f64>,
        duration: f64,
    ) -> Self {
        MinimumJerk {
            start_position,
            target_position,
            start_orientation,
            body_rotation: rotation_vector(&(start_orientation.inverse() * target_orientation)),
            duration,
        }
    }

    /// Number of values in [`MinimumJerk::to_values`].
    pub const VALUES: usize = 14;

    /// Flat copy (p₀, p₁, q₀ as w, x, y, z, φ, T), for serialising a controller state.
    pub fn to_values(&self) -> [f64; Self::VALUES] {
        let q = &self.start_orientation;
        [
            self.start_position.x,
            self.start_position.y,
            self.start_position.z,
            self.target_position.x,
            self.target_position.y,
            self.target_position.z,
            q.w,
            q.i,
            q.j,
            q.k,
            self.body_rotation.x,
            self.body_rotation.y,
            self.body_rotation.z,
            self.duration,
        ]
    }

    /// Inverse of [`MinimumJerk::to_values`]; None for non-finite values, a non-unit
    /// quaternion or a non-positive duration.
    pub fn from_values(values: &[f64; Self::VALUES]) -> Option<Self> {
        if values.iter().any(|v| !v.is_finite()) || values[13] <= 0.0 {
            return None;
        }
        // Stored unit quaternion: taken as is (bit-exact), rejected unless unit to 1e-9.
        let quaternion = nalgebra::Quaternion::new(values[6], values[7], values[8], values[9]);
        if (quaternion.norm() - 1.0).abs() > 1e-9 {
            return None;
        }
        let orientation = UnitQuaternion::new_unchecked(quaternion);
        Some(MinimumJerk {
            start_position: Vector3::new(values[0], values[1], values[2]),
            target_position: Vector3::new(values[3], values[4], values[5]),
            start_orientation: orientation,
            body_rotation: Vector3::new(values[10], values[11], values[12]),
            duration: values[13],
        })
    }

    /// Time scaling (s, ṡ, s̈) of the quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ at time t.
    pub fn time_scaling(&self, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if t >= self.duration {
            return (1.0, 0.0, 0.0);
        }
        let tau = t / self.duration;
        let tau2 = tau * tau;
        let s = tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2);
        let ds = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2) / self.duration;
        let dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (self.duration * self.duration);
        (s, ds, dds)
    }

    /// Pose, twist and acceleration at time t since the start (clamped to [0, T]).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let (s, ds, dds) = self.time_scaling(t);
        let displacement = self.target_position - self.start_position;
        let axis_world = self.start_orientation * self.body_rotation;
        ReferenceSample {
            position: self.start_position + displacement * s,
            orientation: self.start_orientation * from_rotation_vector(&(self.body_rotation * s)),
            twist: stack(displacement * ds, axis_world * ds),
            acceleration: stack(displacement * dds, axis_world * dds),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::finite_difference::assert_consistent;

    fn path() -> MinimumJerk {
        MinimumJerk::new(
            Vector3::new(0.3, -0.1, 0.5),
            from_rotation_vector(&Vector3::new(0.2, 0.1, -0.3)),
            Vector3::new(0.5, 0.2, 0.3),
            from_rotation_vector(&Vector3::new(-1.0, 0.8, 1.5)),
            1.5,
        )
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let path = path();
        for &t in &[0.1, 0.4, 0.75, 1.2, 1.45] {
            assert_consistent(|t| path.sample(t), t);
        }
    }

    #[test]
    fn starts_and_ends_at_rest_on_the_poses() {
        let path = path();
        let start = path.sample(0.0);
        let end = path.sample(1.5);
        assert!((start.position - Vector3::new(0.3, -0.1, 0.5)).norm() < 1e-15);
        assert!((end.position - Vector3::new(0.5, 0.2, 0.3)).norm() < 1e-15);
        let target = from_rotation_vector(&Vector3::new(-1.0, 0.8, 1.5));
        assert!(rotation_vector(&(end.orientation * target.inverse())).norm() < 1e-12);
        assert_eq!(start.twist.norm() + end.twist.norm(), 0.0);
        assert_eq!(end.acceleration.norm(), 0.0);
    }
}
