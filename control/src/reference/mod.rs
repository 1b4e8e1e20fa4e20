//! Internal reference generators: each returns pose, twist and acceleration that are
//! consistent (the twist and acceleration are the analytic time derivatives of the pose).

mod circle;
mod figure_eight;
mod minimum_jerk;

pub use circle::Circle;
pub use figure_eight::FigureEight;
pub use minimum_jerk::MinimumJerk;

use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// Desired pose, twist (v, ω) and acceleration (v̇, ω̇) at one instant, base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceSample {
    /// Desired position p_d [m].
    pub position: Vector3<f64>,
    /// Desired orientation q_d.
    pub orientation: UnitQuaternion<f64>,
    /// Desired twist ẋ_d = (ṗ_d, ω_d).
    pub twist: Vector6<f64>,
    /// Desired acceleration ẍ_d = (p̈_d, ω̇_d).
    pub acceleration: Vector6<f64>,
}

/// Stack linear and angular parts into one 6-vector (linear first).
pub(crate) fn stack(linear: Vector3<f64>, angular: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(
        linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
    )
}

#[cfg(test)]
pub(crate) mod finite_difference {
    //! Central differences to check the analytic derivatives of a reference.
    use super::ReferenceSample;
    use crate::quaternion::rotation_vector;
    use nalgebra::Vector6;

    /// Assert twist ≈ d(pose)/dt and acceleration ≈ d(twist)/dt at `t` (central differences).
    pub fn assert_consistent(sample: impl Fn(f64) -> ReferenceSample, t: f64) {
        let h = 1e-5;
        let (before, now, after) = (sample(t - h), sample(t), sample(t + h));
        let linear_velocity = (after.position - before.position) / (2.0 * h);
        let angular_velocity =
            rotation_vector(&(after.orientation * before.orientation.inverse())) / (2.0 * h);
        let twist = super::stack(linear_velocity, angular_velocity);
        let acceleration: Vector6<f64> = (after.twist - before.twist) / (2.0 * h);
        let scale = 1.0 + now.twist.norm() + now.acceleration.norm();
        assert!(
            (twist - now.twist).norm() < 1e-7 * scale,
            "t = {t}: twist {:?} vs finite difference {:?}",
            now.twist,
            twist
        );
        assert!(
            (acceleration - now.acceleration).norm() < 1e-5 * scale,
            "t = {t}: acceleration {:?} vs finite difference {:?}",
            now.acceleration,
            acceleration
        );
    }
}
