//! Circle in the base x–y plane at constant orientation.
//!
//! p = c + r (cos ωt, sin ωt, 0), ṗ = rω(−sin ωt, cos ωt, 0), p̈ = −rω²(cos ωt, sin ωt, 0),
//! ω = 2πf; the orientation is constant, so the angular twist and acceleration are zero.

use nalgebra::{UnitQuaternion, Vector3};

use super::{stack, ReferenceSample};

/// Circle of radius `radius` about `center` at `frequency` Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre c [m].
    pub center: Vector3<f64>,
    /// Radius r [m].
    pub radius: f64,
    /// Revolutions per second f [Hz].
    pub frequency: f64,
    /// Constant orientation.
    pub orientation: UnitQuaternion<f64>,
}

impl Circle {
    /// Pose, twist and acceleration at time t (the circle equations above).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let omega = 2.0 * std::f64::consts::PI * self.frequency;
        let (sin, cos) = (omega * t).sin_cos();
        let r = self.radius;
        ReferenceSample {
            position: self.center + Vector3::new(r * cos, r * sin, 0.0),
            orientation: self.orientation,
            twist: stack(
                Vector3::new(-r * omega * sin, r * omega * cos, 0.0),
                Vector3::zeros(),
            ),
            acceleration: stack(
                Vector3::new(-r * omega * omega * cos, -r * omega * omega * sin, 0.0),
                Vector3::zeros(),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::finite_difference::assert_consistent;

    #[test]
    fn derivatives_match_finite_differences_and_radius_holds() {
        let circle = Circle {
            center: Vector3::new(0.4, 0.0, 0.5),
            radius: 0.1,
            frequency: 0.7,
            orientation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        };
        for &t in &[0.0, 0.3, 1.1, 2.9] {
            assert_consistent(|t| circle.sample(t), t);
            let sample = circle.sample(t);
            assert!(((sample.position - circle.center).norm() - 0.1).abs() < 1e-15);
        }
    }
}
