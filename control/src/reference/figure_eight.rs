//! Figure-eight (lemniscate of Gerono) in the base x–y plane with an orientation that
//! swings about the tool z axis.
//!
//! p = c + (r sin ωt, (r/2) sin 2ωt, 0), ṗ = (rω cos ωt, rω cos 2ωt, 0),
//! p̈ = (−rω² sin ωt, −2rω² sin 2ωt, 0), ω = 2πf.
//! Orientation R = R_ref R_z(θ), θ = A sin ωt, so ω_tip = θ̇ R_ref ẑ and ω̇_tip = θ̈ R_ref ẑ.

use nalgebra::{UnitQuaternion, Vector3};

use super::{stack, ReferenceSample};

/// Figure-eight of half-width `radius` about `center`, orientation swing `amplitude`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureEight {
    /// Centre c [m] (the crossing point).
    pub center: Vector3<f64>,
    /// Half-width r [m].
    pub radius: f64,
    /// Frequency f [Hz] (one full figure per period).
    pub frequency: f64,
    /// Mean orientation R_ref.
    pub orientation: UnitQuaternion<f64>,
    /// Swing amplitude A about the tool z axis [rad].
    pub amplitude: f64,
}

impl FigureEight {
    /// Pose, twist and acceleration at time t (the figure-eight equations above).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let omega = 2.0 * std::f64::consts::PI * self.frequency;
        let (sin1, cos1) = (omega * t).sin_cos();
        let (sin2, cos2) = (2.0 * omega * t).sin_cos();
        let r = self.radius;
        let theta = self.amplitude * sin1;
        let theta_dot = self.amplitude * omega * cos1;
        let theta_ddot = -self.amplitude * omega * omega * sin1;
        let axis = self.orientation * Vector3::z();
        ReferenceSample {
            position: self.center + Vector3::new(r * sin1, 0.5 * r * sin2, 0.0),
            orientation: self.orientation
                * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta),
            twist: stack(
                Vector3::new(r * omega * cos1, r * omega * cos2, 0.0),
                axis * theta_dot,
            ),
            acceleration: stack(
                Vector3::new(
                    -r * omega * omega * sin1,
                    -2.0 * r * omega * omega * sin2,
                    0.0,
                ),
                axis * theta_ddot,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::finite_difference::assert_consistent;

    #[test]
    fn derivatives_match_finite_differences() {
        let figure = FigureEight {
            center: Vector3::new(0.4, 0.0, 0.5),
            radius: 0.15,
            frequency: 0.4,
            orientation: UnitQuaternion::from_euler_angles(3.0, 0.2, -0.5),
            amplitude: 0.4,
        };
        for &t in &[0.0, 0.2, 0.9, 1.7, 2.4] {
            assert_consistent(|t| figure.sample(t), t);
        }
    }
}
