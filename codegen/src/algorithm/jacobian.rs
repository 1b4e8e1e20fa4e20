//! Geometric Jacobian of a task frame's origin in the base frame, linear rows first.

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

/// Jacobian of task frame `frame`: column i, for a joint i supporting the frame,
/// revolute [z_i × (p − p_i); z_i], prismatic [z_i; 0] (Siciliano eq. 3.30); columns of
/// joints on other branches are structural zeros.
pub fn jacobian<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    frame: usize,
) -> Vec<[S; 6]> {
    let model = config.model();
    let Some(body) = model.frames.get(frame).map(|f| f.body) else {
        return vec![[S::zero(); 6]; config.dof()];
    };
    let p = kinematics.frames[frame].translation;
    let axes = joint_axes_world(config, kinematics);
    config
        .joints()
        .zip(axes.iter().zip(&kinematics.bodies))
        .enumerate()
        .map(|(i, ((joint, _), (&z, pose)))| {
            if !model.supports(i, body) {
                return [S::zero(); 6];
            }
            S::section(|| format!("J of frame {frame}: column {i} ({})", joint.body_name));
            match joint.kind {
                ChainJointKind::Revolute => stack(z.cross(p - pose.translation), z),
                ChainJointKind::Prismatic => stack(z, Vec3::zero()),
            }
        })
        .collect()
}

/// [linear; angular] as one 6-column.
pub(crate) fn stack<S: Scalar>(linear: Vec3<S>, angular: Vec3<S>) -> [S; 6] {
    let (l, a) = (linear.0, angular.0);
    [l[0], l[1], l[2], a[0], a[1], a[2]]
}
