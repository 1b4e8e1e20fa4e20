//! The transform across one chain joint at position q: x_parent = R x + p with
//! R = R₀ Rot(a, q), p = t (revolute) or R = R₀, p = t + R₀ a q (prismatic).

use crate::body_parameters::ChainBody;
use nalgebra::{Matrix3, Vector3};

/// Rotation R and origin p of a body frame in its parent's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTransform {
    /// Rotation body → parent.
    pub rotation: Matrix3<f64>,
    /// Body origin in the parent frame [m].
    pub translation: Vector3<f64>,
}

/// [a]×, the cross-product matrix of `a`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The transform of `body`'s joint at `q` (Rodrigues: Rot(a, q) = cos q 1 + sin q [a]× + (1 − cos q) a aᵀ).
pub fn joint_transform(body: &ChainBody, q: f64) -> JointTransform {
    let r0 = Matrix3::from_fn(|row, col| body.rotation[row][col]);
    let t = Vector3::from(body.translation);
    let axis = Vector3::from(body.axis);
    if body.prismatic {
        JointTransform {
            rotation: r0,
            translation: t + r0 * (axis * q),
        }
    } else {
        let (s, c) = q.sin_cos();
        // Rot(a, q) = c 1 + s [a]× + (1 − c) a aᵀ (Rodrigues, with [a]×² = a aᵀ − 1).
        let rotation =
            Matrix3::identity() * c + skew(&axis) * s + axis * axis.transpose() * (1.0 - c);
        JointTransform {
            rotation: r0 * rotation,
            translation: t,
        }
    }
}

/// The transforms of every joint of the chain at q (shared by CRBA and RNEA).
pub fn joint_transforms<const N: usize>(
    bodies: &[ChainBody; N],
    q: &[f64; N],
) -> [JointTransform; N] {
    std::array::from_fn(|i| joint_transform(&bodies[i], q[i]))
}
