//! The transform across one joint, ^{i−1}T_i(q) = T_fixed · T_joint(q).

use super::chain_model::JointModel;
use super::spatial::{Mat3, SpatialInertia, Transform, Vec3};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// ^{i−1}T_i(q) = parent_to_joint · (Rot(axis, q) or Trans(axis · q)).
pub fn joint_transform<S: Scalar>(joint: &JointModel<S>, q: S) -> Transform<S> {
    let fixed = &joint.parent_to_joint;
    match joint.kind {
        ChainJointKind::Revolute => Transform {
            rotation: fixed.rotation.mul_mat(&{
                let (sin, cos) = joint_sin_cos(joint, q);
                axis_rotation(joint.axis_value, sin, cos)
            }),
            translation: fixed.translation,
        },
        ChainJointKind::Prismatic => Transform {
            rotation: fixed.rotation,
            translation: fixed.translation + fixed.rotation.mul_vec(joint.axis).scale(q),
        },
    }
}

/// (sin, cos) of the joint's rotation angle q + θ, θ its angle offset (0 without one):
/// one addition in front of the joint's one sin/cos, which every term shares.
pub fn joint_sin_cos<S: Scalar>(joint: &JointModel<S>, q: S) -> (S, S) {
    let angle = match joint.angle_offset {
        None => q,
        Some(offset) => q + S::constant(offset),
    };
    (angle.sin(), angle.cos())
}

/// Rotation by angle q about a unit axis from (sin q, cos q): for ±x/±y/±z the planar
/// rotation with exact zeros and ones, otherwise Rodrigues' formula
/// R = a aᵀ + (1 − a aᵀ) cos q + \[a\]× sin q with the constant coefficients folded.
pub fn axis_rotation<S: Scalar>(axis: [f64; 3], sin: S, cos: S) -> Mat3<S> {
    if let Some((k, positive)) = coordinate_axis(axis) {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let mut m = Mat3::identity();
        let (s_ij, s_ji) = if positive { (-sin, sin) } else { (sin, -sin) };
        m.0[i][i] = cos;
        m.0[j][j] = cos;
        m.0[i][j] = s_ij;
        m.0[j][i] = s_ji;
        return m;
    }
    let a = axis;
    // [a]× entries: skew[i][j] = −ε_ijk a_k.
    let skew = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    Mat3([0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let outer = a[i] * a[j];
            let identity = if i == j { 1.0 } else { 0.0 };
            S::constant(outer) + S::constant(identity - outer) * cos + S::constant(skew[i][j]) * sin
        })
    }))
}

/// `Some((k, positive))` when the axis is exactly ±e_k.
pub fn coordinate_axis(axis: [f64; 3]) -> Option<(usize, bool)> {
    (0..3).find_map(|k| {
        let others_zero = (0..3).filter(|&i| i != k).all(|i| axis[i] == 0.0);
        if !others_zero {
            None
        } else if axis[k] == 1.0 {
            Some((k, true))
        } else if axis[k] == -1.0 {
            Some((k, false))
        } else {
            None
        }
    })
}

/// A body inertia expressed in the parent frame, Xᵀ I X. For a revolute joint about
/// ±x/±y/±z behind a signed-permutation fixed rotation, in two steps (the planar
/// congruence across the joint rotation, then the fixed transform, which only permutes);
/// otherwise in one step through the joint's full transform `transform`.
pub fn inertia_to_parent<S: Scalar>(
    joint: &JointModel<S>,
    transform: &Transform<S>,
    q: S,
    inertia: &SpatialInertia<S>,
) -> SpatialInertia<S> {
    let axis = coordinate_axis(joint.axis_value);
    match (joint.kind, axis) {
        (ChainJointKind::Revolute, Some((k, positive))) if joint.fixed_rotation_is_permutation => {
            let (sin, cos) = joint_sin_cos(joint, q);
            let motion = Transform {
                rotation: axis_rotation(joint.axis_value, sin, cos),
                translation: Vec3::zero(),
            };
            let rotated = inertia
                .rotational
                .rotate_about_coordinate_axis(k, positive, sin, cos);
            inertia
                .rotated_to_parent(&motion, rotated)
                .to_parent(&joint.parent_to_joint)
        }
        _ => inertia.to_parent(transform),
    }
}
