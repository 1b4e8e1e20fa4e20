//! Minimum-jerk point-to-point motion, orientation by slerp with the same time scaling.
//!
//! s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T ∈ [0, 1] (zero velocity and acceleration at both
//! ends). Position p = p₀ + s(p₁ − p₀). Orientation q = q₀ ⊗ exp(s φ) with the
//! body-frame rotation vector φ = log(q₀⁻¹ ⊗ q₁) (the slerp path, shortest way); its
//! angular velocity is ω = R₀ φ ṡ and ω̇ = R₀ φ s̈, since the axis is constant.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::{stack, ReferenceSample};
use crate::error::ControlError;
use crate::quaternion::{from_rotation_vector, rotation_vector};

/// Minimum-jerk motion from a start pose to a target pose over `duration` seconds.
///
/// Serialized (controller snapshots) as [`MinimumJerkRecord`]; reading one back checks it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "MinimumJerkRecord", try_from = "MinimumJerkRecord")]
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

/// The serialized form of a [`MinimumJerk`]: its fields as plain arrays, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MinimumJerkRecord {
    /// p₀ [m].
    pub start_position: [f64; 3],
    /// p₁ [m].
    pub target_position: [f64; 3],
    /// q₀ as (w, x, y, z), a unit quaternion.
    pub start_orientation: [f64; 4],
    /// φ = log(q₀⁻¹ q₁), body frame of q₀ [rad].
    pub body_rotation: [f64; 3],
    /// T > 0 [s].
    pub duration: f64,
}

impl From<MinimumJerk> for MinimumJerkRecord {
    fn from(path: MinimumJerk) -> Self {
        let q = &path.start_orientation;
        MinimumJerkRecord {
            start_position: path.start_position.into(),
            target_position: path.target_position.into(),
            start_orientation: [q.w, q.i, q.j, q.k],
            body_rotation: path.body_rotation.into(),
            duration: path.duration,
        }
    }
}

impl TryFrom<MinimumJerkRecord> for MinimumJerk {
    type Error = ControlError;

    /// Refuses non-finite values, a quaternion off unit norm by more than 1e-9 and a
    /// non-positive duration; a valid record is taken as is (bit for bit).
    fn try_from(r: MinimumJerkRecord) -> Result<Self, ControlError> {
        let mut all = r
            .start_position
            .iter()
            .chain(&r.target_position)
            .chain(&r.start_orientation)
            .chain(&r.body_rotation)
            .chain(std::iter::once(&r.duration));
        if all.any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteState("minimum_jerk"));
        }
        if r.duration <= 0.0 {
            return Err(ControlError::InvalidState(
                "minimum_jerk.duration must be > 0",
            ));
        }
        let [w, x, y, z] = r.start_orientation;
        let quaternion = nalgebra::Quaternion::new(w, x, y, z);
        if (quaternion.norm() - 1.0).abs() > 1e-9 {
            return Err(ControlError::InvalidState(
                "minimum_jerk.start_orientation is not a unit quaternion",
            ));
        }
        Ok(MinimumJerk {
            start_position: r.start_position.into(),
            target_position: r.target_position.into(),
            start_orientation: UnitQuaternion::new_unchecked(quaternion),
            body_rotation: r.body_rotation.into(),
            duration: r.duration,
        })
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
