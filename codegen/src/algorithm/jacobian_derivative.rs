//! Time derivative of the geometric Jacobian, J̇(q, q̇), by a forward velocity
//! recursion in the base frame, and the tip's classical acceleration at q̈ = 0, J̇q̇,
//! by a forward acceleration recursion in the body frames.

use super::body_accelerations::body_accelerations;
use super::chain_model::Configuration;
use super::forward_kinematics::Kinematics;
use super::jacobian::{joint_axes_world, stack};
use super::spatial::Vec3;
use super::{check_length, AlgorithmError};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// Base-frame velocities of every body frame at (q, q̇).
#[derive(Clone, Debug)]
pub struct ChainVelocities<S> {
    /// World joint axes z_i.
    pub axes: Vec<Vec3<S>>,
    /// ż_i = ω_{i−1} × z_i (the joint's own motion does not turn its axis).
    pub axis_rates: Vec<Vec3<S>>,
    /// Angular velocities ω_i of the bodies.
    pub angular: Vec<Vec3<S>>,
    /// Linear velocities ṗ_i of the body origins; the last entry is the tip's ṗ.
    pub linear: Vec<Vec3<S>>,
}

/// ω_i = ω_{i−1} + z_i q̇_i (revolute), ṗ_i = ṗ_{i−1} + ω_{i−1} × (p_i − p_{i−1}) (+ z_i q̇_i,
/// prismatic); base fixed.
pub fn chain_velocities<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
) -> Result<ChainVelocities<S>, AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    Ok(velocities_with_checked_length(config, kinematics, dq))
}

/// [`chain_velocities`] for a `dq` whose length the caller has checked.
pub(crate) fn velocities_with_checked_length<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
) -> ChainVelocities<S> {
    let n = config.dof();
    let axes = joint_axes_world(config, kinematics);
    let mut out = ChainVelocities {
        axes: axes.clone(),
        axis_rates: Vec::with_capacity(n),
        angular: Vec::with_capacity(n),
        linear: Vec::with_capacity(n + 1),
    };
    let mut omega = Vec3::zero();
    let mut velocity = Vec3::zero();
    let mut previous = Vec3::zero();
    for (((joint, _), body), (&z, &rate)) in config
        .joints()
        .zip(&kinematics.bodies)
        .zip(axes.iter().zip(dq))
    {
        out.axis_rates.push(omega.cross(z));
        velocity = velocity + omega.cross(body.translation - previous);
        match joint.kind {
            ChainJointKind::Revolute => omega = omega + z.scale(rate),
            ChainJointKind::Prismatic => velocity = velocity + z.scale(rate),
        }
        out.angular.push(omega);
        out.linear.push(velocity);
        previous = body.translation;
    }
    out.linear
        .push(velocity + omega.cross(kinematics.tip.translation - previous));
    out
}

/// Column i: revolute [ż_i × (p − p_i) + z_i × (ṗ − ṗ_i); ż_i], prismatic [ż_i; 0].
pub fn jacobian_derivative<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    velocities: &ChainVelocities<S>,
) -> Vec<[S; 6]> {
    let p = kinematics.tip.translation;
    let p_dot = velocities.linear.last().copied().unwrap_or_else(Vec3::zero);
    config
        .joints()
        .zip(&kinematics.bodies)
        .zip(velocities.axes.iter().zip(&velocities.axis_rates))
        .zip(&velocities.linear)
        .map(
            |((((joint, _), body), (&z, &z_dot)), &p_i_dot)| match joint.kind {
                ChainJointKind::Revolute => stack(
                    z_dot.cross(p - body.translation) + z.cross(p_dot - p_i_dot),
                    z_dot,
                ),
                ChainJointKind::Prismatic => stack(z_dot, Vec3::zero()),
            },
        )
        .collect()
}

/// Tip classical acceleration at q̈ = 0: the local forward recursion
/// [`body_accelerations`] (q̈ = 0, no gravity) to the last body n, then
/// a_tip = a_n + ω̇_n × r + ω_n × (ω_n × r) with r the tip offset, rotated to the base:
/// [^0R_n a_tip; ^0R_n ω̇_n].
pub fn jacobian_dot_qdot<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
) -> Result<[S; 6], AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    Ok(tip_acceleration_with_checked_length(config, kinematics, dq))
}

/// [`jacobian_dot_qdot`] for a `dq` whose length the caller has checked.
pub(crate) fn tip_acceleration_with_checked_length<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
) -> [S; 6] {
    let zeros = vec![S::zero(); dq.len()];
    let motions = body_accelerations(config, dq, &zeros, Vec3::zero());
    let Some(last) = motions.last() else {
        return [S::zero(); 6];
    };
    let r = config.model().tip.translation;
    let tip = last.acceleration + last.omega_dot.cross(r) + last.omega.cross(last.omega.cross(r));
    let rotation = kinematics.last_body().rotation;
    stack(rotation.mul_vec(tip), rotation.mul_vec(last.omega_dot))
}
