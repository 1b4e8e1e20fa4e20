//! Forward recursion of body angular velocities, angular accelerations and classical
//! linear accelerations of the body origins, in local body frames.
//!
//! Shared by inverse dynamics (RNEA's forward pass) and J̇q̇ (the tip's classical
//! acceleration at q̈ = 0): both build the same expressions, so with symbolic scalars
//! J̇q̇ reuses the Coriolis term's forward pass.

use super::chain_model::Configuration;
use super::spatial::Vec3;
use crate::Scalar;
use urdf_model::ChainJointKind;

/// Motion of one body, in its own frame.
#[derive(Clone, Copy, Debug)]
pub struct BodyMotion<S> {
    /// Angular velocity ω_i.
    pub omega: Vec3<S>,
    /// Angular acceleration ω̇_i.
    pub omega_dot: Vec3<S>,
    /// Classical linear acceleration a_i of the body frame origin.
    pub acceleration: Vec3<S>,
}

/// With ^{i−1}T_i = (R, r), in body i's frame:
/// ω_i = Rᵀω_{i−1} (+ a q̇, revolute),
/// ω̇_i = Rᵀω̇_{i−1} (+ (Rᵀω_{i−1}) × a q̇ + a q̈, revolute),
/// a_i = Rᵀ(a_{i−1} + ω̇_{i−1} × r + ω_{i−1} × (ω_{i−1} × r)) (+ 2 ω_i × a q̇ + a q̈, prismatic),
/// starting from a fixed base with linear acceleration `base_acceleration`.
/// Iterates over the shortest of the joints, `dq` and `ddq`.
pub fn body_accelerations<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    base_acceleration: Vec3<S>,
) -> Vec<BodyMotion<S>> {
    let mut omega = Vec3::zero();
    let mut omega_dot = Vec3::zero();
    let mut acceleration = base_acceleration;
    let mut motions = Vec::with_capacity(config.dof());
    for ((joint, transform), (&rate, &accel)) in config.joints().zip(dq.iter().zip(ddq)) {
        let r = transform.translation;
        let rotation = &transform.rotation;
        let origin_acceleration = acceleration + omega_dot.cross(r) + omega.cross(omega.cross(r));
        let omega_in_child = rotation.transpose_mul_vec(omega);
        let omega_dot_in_child = rotation.transpose_mul_vec(omega_dot);
        let axis = joint.axis;
        acceleration = rotation.transpose_mul_vec(origin_acceleration);
        match joint.kind {
            ChainJointKind::Revolute => {
                omega = omega_in_child + axis.scale(rate);
                omega_dot =
                    omega_dot_in_child + omega_in_child.cross(axis).scale(rate) + axis.scale(accel);
            }
            ChainJointKind::Prismatic => {
                omega = omega_in_child;
                omega_dot = omega_dot_in_child;
                let coriolis = omega.cross(axis).scale(rate);
                acceleration = acceleration + coriolis + coriolis + axis.scale(accel);
            }
        }
        motions.push(BodyMotion {
            omega,
            omega_dot,
            acceleration,
        });
    }
    motions
}
