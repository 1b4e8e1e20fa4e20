//! Time derivative of the geometric Jacobian, J̇(q, q̇), and the tip's classical
//! acceleration at q̈ = 0, J̇q̇, by a forward recursion in the base frame.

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
    /// Joint velocities q̇.
    pub dq: Vec<S>,
    /// World joint axes z_i.
    pub axes: Vec<Vec3<S>>,
    /// ż_i = ω_{i−1} × z_i (the joint's own motion does not turn its axis).
    pub axis_rates: Vec<Vec3<S>>,
    /// Offsets d_i = p_i − p_{i−1} (p_{−1} = base origin); the last entry is p_tip − p_n.
    pub offsets: Vec<Vec3<S>>,
    /// Transport terms u_i = ω_{i−1} × d_i; the last entry is ω_n × (p_tip − p_n).
    pub transports: Vec<Vec3<S>>,
    /// Angular velocities ω_i of the bodies.
    pub angular: Vec<Vec3<S>>,
    /// Linear velocities ṗ_i of the body origins; the last entry is the tip's ṗ.
    pub linear: Vec<Vec3<S>>,
}

/// ω_i = ω_{i−1} + z_i q̇_i (revolute), ṗ_i = ṗ_{i−1} + ω_{i−1} × d_i (+ z_i q̇_i, prismatic).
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
        dq: dq.to_vec(),
        axes: axes.clone(),
        axis_rates: Vec::with_capacity(n),
        offsets: Vec::with_capacity(n + 1),
        transports: Vec::with_capacity(n + 1),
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
        let offset = body.translation - previous;
        let transport = omega.cross(offset);
        out.axis_rates.push(omega.cross(z));
        velocity = velocity + transport;
        match joint.kind {
            ChainJointKind::Revolute => omega = omega + z.scale(rate),
            ChainJointKind::Prismatic => velocity = velocity + z.scale(rate),
        }
        out.offsets.push(offset);
        out.transports.push(transport);
        out.angular.push(omega);
        out.linear.push(velocity);
        previous = body.translation;
    }
    let offset = kinematics.tip.translation - previous;
    let transport = omega.cross(offset);
    out.offsets.push(offset);
    out.transports.push(transport);
    out.linear.push(velocity + transport);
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

/// Tip classical acceleration at q̈ = 0 by the recursion
/// p̈_i = p̈_{i−1} + ω̇_{i−1} × d_i + ω_{i−1} × u_i (+ 2 ż_i q̇_i, prismatic),
/// ω̇_i = ω̇_{i−1} + ż_i q̇_i (revolute); returns [p̈_tip; ω̇_n].
pub fn jacobian_dot_qdot<S: Scalar>(
    config: &Configuration<'_, S>,
    velocities: &ChainVelocities<S>,
) -> [S; 6] {
    let mut omega = Vec3::zero();
    let mut omega_dot = Vec3::zero();
    let mut acceleration = Vec3::zero();
    let steps = config
        .joints()
        .zip(velocities.axis_rates.iter().zip(&velocities.dq))
        .zip(velocities.offsets.iter().zip(&velocities.transports))
        .zip(&velocities.angular);
    for ((((joint, _), (&z_dot, &rate)), (&offset, &transport)), &omega_i) in steps {
        acceleration = acceleration + omega_dot.cross(offset) + omega.cross(transport);
        match joint.kind {
            ChainJointKind::Revolute => omega_dot = omega_dot + z_dot.scale(rate),
            ChainJointKind::Prismatic => {
                let coriolis = z_dot.scale(rate);
                acceleration = acceleration + coriolis + coriolis;
            }
        }
        omega = omega_i;
    }
    if let (Some(&offset), Some(&transport)) =
        (velocities.offsets.last(), velocities.transports.last())
    {
        acceleration = acceleration + omega_dot.cross(offset) + omega.cross(transport);
    }
    stack(acceleration, omega_dot)
}
