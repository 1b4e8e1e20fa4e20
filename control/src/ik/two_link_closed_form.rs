//! Closed-form inverse kinematics of the planar 2R arm (seed 004 "Inverse kinematics
//! computation" ①, cosine theorem):
//! cos θ₂ = (x² + y² − l₁² − l₂²)/(2 l₁ l₂), sin θ₂ = ±√(1 − cos²θ₂), θ₂ = atan2(sin θ₂, cos θ₂),
//! θ₁ = atan2(y, x) − atan2(l₂ sin θ₂, l₁ + l₂ cos θ₂).

use crate::error::ControlError;

/// Which of the two mirror solutions to return.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elbow {
    /// θ₂ ≥ 0 (elbow on the counter-clockwise side).
    Up,
    /// θ₂ ≤ 0.
    Down,
}

/// Joint angles (θ₁, θ₂) placing the tip of links l₁, l₂ at (x, y); error when unreachable.
pub fn two_link_inverse_kinematics(
    x: f64,
    y: f64,
    l1: f64,
    l2: f64,
    elbow: Elbow,
) -> Result<[f64; 2], ControlError> {
    if ![x, y, l1, l2].iter().all(|v| v.is_finite()) {
        return Err(ControlError::NonFiniteInput("two_link target"));
    }
    if !(l1 > 0.0 && l2 > 0.0) {
        return Err(ControlError::InvalidParameter {
            name: "link lengths",
            reason: "must be > 0",
        });
    }
    let cos_theta2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    // Allow round-off at the workspace boundary; farther out is unreachable.
    if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&cos_theta2) {
        return Err(ControlError::InvalidParameter {
            name: "two_link target",
            reason: "outside the reachable annulus",
        });
    }
    let cos_theta2 = cos_theta2.clamp(-1.0, 1.0);
    let sin_magnitude = (1.0 - cos_theta2 * cos_theta2).sqrt();
    let sin_theta2 = match elbow {
        Elbow::Up => sin_magnitude,
        Elbow::Down => -sin_magnitude,
    };
    let theta2 = sin_theta2.atan2(cos_theta2);
    let theta1 = y.atan2(x) - (l2 * sin_theta2).atan2(l1 + l2 * cos_theta2);
    Ok([theta1, theta2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreachable_targets_are_errors() {
        assert!(two_link_inverse_kinematics(3.1, 0.0, 1.0, 2.0, Elbow::Up).is_err());
        assert!(two_link_inverse_kinematics(0.5, 0.0, 1.0, 2.0, Elbow::Up).is_err());
        assert!(two_link_inverse_kinematics(f64::NAN, 0.0, 1.0, 2.0, Elbow::Up).is_err());
    }
}
