//! Forward recursion of body angular velocities, angular accelerations and classical
//! linear accelerations of the body origins, in local body frames.
//!
//! Shared by inverse dynamics (RNEA's forward pass) and J̇q̇ (the tip's classical
//! acceleration at q̈ = 0): both build the same expressions, so with symbolic scalars
//! J̇q̇ reuses the Coriolis term's forward pass.

use super::chain_model::Configuration;
use super::spatial::{velocity_product_operator, Vec3};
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

/// With ^λ(i)T_i = (R, r) (λ(i) the parent, the base for a root joint), in body i's frame:
/// ω_i = Rᵀω_λ(i) (+ a q̇, revolute),
/// ω̇_i = Rᵀω̇_λ(i) (+ (Rᵀω_λ(i)) × a q̇ + a q̈, revolute),
/// a_i = Rᵀ(a_λ(i) + U_λ(i) r) with U r = ω̇_λ(i) × r + ω_λ(i) × (ω_λ(i) × r) (+ 2 ω_i × a q̇ + a q̈,
/// prismatic; U the parent's [`velocity_product_operator`]),
/// starting from a fixed base with linear acceleration `base_acceleration`.
/// Iterates over the shortest of the joints, `dq` and `ddq`.
pub fn body_accelerations<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    base_acceleration: Vec3<S>,
) -> Vec<BodyMotion<S>> {
    let base = BodyMotion {
        omega: Vec3::zero(),
        omega_dot: Vec3::zero(),
        acceleration: base_acceleration,
    };
    let mut motions: Vec<BodyMotion<S>> = Vec::with_capacity(config.dof());
    for ((joint, transform), (&rate, &accel)) in config.joints().zip(dq.iter().zip(ddq)) {
        let BodyMotion {
            omega,
            omega_dot,
            acceleration,
        } = match joint.parent.and_then(|p| motions.get(p)) {
            Some(parent) => *parent,
            None => base,
        };
        S::section(|| {
            format!(
                "body {}: RNEA forward pass (velocity, acceleration)",
                joint.body_name
            )
        });
        let r = transform.translation;
        let rotation = &transform.rotation;
        let origin_acceleration =
            acceleration + velocity_product_operator(omega, omega_dot).mul_vec(r);
        let omega_in_child = rotation.transpose_mul_vec(omega);
        let omega_dot_in_child = rotation.transpose_mul_vec(omega_dot);
        let axis = joint.axis;
        let mut acceleration = rotation.transpose_mul_vec(origin_acceleration);
        let (omega, omega_dot) = match joint.kind {
            ChainJointKind::Revolute => (
                omega_in_child + axis.scale(rate),
                omega_dot_in_child + omega_in_child.cross(axis).scale(rate) + axis.scale(accel),
            ),
            ChainJointKind::Prismatic => {
                let coriolis = omega_in_child.cross(axis).scale(rate);
                acceleration = acceleration + coriolis + coriolis + axis.scale(accel);
                (omega_in_child, omega_dot_in_child)
            }
        };
        motions.push(BodyMotion {
            omega,
            omega_dot,
            acceleration,
        });
    }
    motions
}
