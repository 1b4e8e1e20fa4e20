//! Geometric Jacobian of the tip frame origin in the base frame, linear rows first.

use super::chain_model::Configuration;
use super::forward_kinematics::Kinematics;
use super::spatial::Vec3;
use crate::Scalar;
use urdf_model::ChainJointKind;

/// World-frame joint axis z_i = ^0R_i a_i of every joint.
pub fn joint_axes_world<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
) -> Vec<Vec3<S>> {
    config
        .joints()
        .zip(&kinematics.bodies)
        .map(|((joint, _), body)| body.rotation.mul_vec(joint.axis))
        .collect()
}

/// Column i: revolute [z_i × (p − p_i); z_i], prismatic [z_i; 0] (Siciliano eq. 3.30).
pub fn jacobian<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
) -> Vec<[S; 6]> {
    let p = kinematics.tip.translation;
    let axes = joint_axes_world(config, kinematics);
    config
        .joints()
        .zip(axes.iter().zip(&kinematics.bodies))
        .map(|((joint, _), (&z, body))| match joint.kind {
            ChainJointKind::Revolute => stack(z.cross(p - body.translation), z),
            ChainJointKind::Prismatic => stack(z, Vec3::zero()),
        })
        .collect()
}

/// [linear; angular] as one 6-column.
pub(crate) fn stack<S: Scalar>(linear: Vec3<S>, angular: Vec3<S>) -> [S; 6] {
    let (l, a) = (linear.0, angular.0);
    [l[0], l[1], l[2], a[0], a[1], a[2]]
}
