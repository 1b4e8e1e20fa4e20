//! Time derivative of the geometric Jacobian, J̇(q, q̇), by a forward velocity
//! recursion in the base frame, and a frame's classical acceleration at q̈ = 0, J̇q̇,
//! by a forward acceleration recursion in the body frames.

use super::body_accelerations::body_accelerations;
use super::chain_model::Configuration;
use super::forward_kinematics::Kinematics;
use super::jacobian::{joint_axes_world, stack};
use super::spatial::{velocity_product_operator, Vec3};
use super::{check_length, AlgorithmError};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// Base-frame velocities of every body frame and task frame at (q, q̇).
#[derive(Clone, Debug)]
pub struct ChainVelocities<S> {
    /// World joint axes z_i.
    pub axes: Vec<Vec3<S>>,
    /// ż_i = ω_λ(i) × z_i (the joint's own motion does not turn its axis).
    pub axis_rates: Vec<Vec3<S>>,
    /// Angular velocities ω_i of the bodies.
    pub angular: Vec<Vec3<S>>,
    /// Linear velocities ṗ_i of the body origins.
    pub linear: Vec<Vec3<S>>,
    /// Linear velocities ṗ_f of the task frame origins.
    pub frames: Vec<Vec3<S>>,
}

/// ω_i = ω_λ(i) + z_i q̇_i (revolute), ṗ_i = ṗ_λ(i) + ω_λ(i) × (p_i − p_λ(i)) (+ z_i q̇_i,
/// prismatic), base fixed; frames ṗ_f = ṗ_b + ω_b × (p_f − p_b).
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
        linear: Vec::with_capacity(n),
        frames: Vec::new(),
    };
    for (((joint, _), body), (&z, &rate)) in config
        .joints()
        .zip(&kinematics.bodies)
        .zip(axes.iter().zip(dq))
    {
        S::section(|| format!("body {}: base-frame velocity (J̇)", joint.body_name));
        let (omega, velocity, previous) = match joint.parent {
            Some(p) => (
                out.angular[p],
                out.linear[p],
                kinematics.bodies[p].translation,
            ),
            None => (Vec3::zero(), Vec3::zero(), Vec3::zero()),
        };
        out.axis_rates.push(omega.cross(z));
        let mut velocity = velocity + omega.cross(body.translation - previous);
        let mut omega = omega;
        match joint.kind {
            ChainJointKind::Revolute => omega = omega + z.scale(rate),
            ChainJointKind::Prismatic => velocity = velocity + z.scale(rate),
        }
        out.angular.push(omega);
        out.linear.push(velocity);
    }
    out.frames = config
        .model()
        .frames
        .iter()
        .zip(&kinematics.frames)
        .map(|(frame, pose)| match frame.body {
            Some(b) => {
                out.linear[b]
                    + out.angular[b].cross(pose.translation - kinematics.bodies[b].translation)
            }
            None => Vec3::zero(),
        })
        .collect();
    out
}

/// J̇ of task frame `frame`: column i (joint i supporting the frame) revolute
/// [ż_i × (p − p_i) + z_i × (ṗ − ṗ_i); ż_i], prismatic [ż_i; 0]; other columns zero.
pub fn jacobian_derivative<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    velocities: &ChainVelocities<S>,
    frame: usize,
) -> Vec<[S; 6]> {
    let model = config.model();
    let Some(body) = model.frames.get(frame).map(|f| f.body) else {
        return vec![[S::zero(); 6]; config.dof()];
    };
    let p = kinematics.frames[frame].translation;
    let p_dot = velocities.frames[frame];
    config
        .joints()
        .zip(&kinematics.bodies)
        .zip(velocities.axes.iter().zip(&velocities.axis_rates))
        .zip(&velocities.linear)
        .enumerate()
        .map(|(i, ((((joint, _), pose), (&z, &z_dot)), &p_i_dot))| {
            if !model.supports(i, body) {
                return [S::zero(); 6];
            }
            match joint.kind {
                ChainJointKind::Revolute => stack(
                    z_dot.cross(p - pose.translation) + z.cross(p_dot - p_i_dot),
                    z_dot,
                ),
                ChainJointKind::Prismatic => stack(z_dot, Vec3::zero()),
            }
        })
        .collect()
}

/// Classical acceleration of task frame `frame` at q̈ = 0: the local forward recursion
/// [`body_accelerations`] (q̈ = 0, no gravity) to the frame's body b, then
/// a_f = a_b + ω̇_b × r + ω_b × (ω_b × r) with r the frame offset, rotated to the base:
/// [^0R_b a_f; ^0R_b ω̇_b].
pub fn jacobian_dot_qdot<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
    frame: usize,
) -> Result<[S; 6], AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    Ok(
        frame_accelerations_with_checked_length(config, kinematics, dq)
            .get(frame)
            .copied()
            .unwrap_or([S::zero(); 6]),
    )
}

/// J̇q̇ of every task frame, for a `dq` whose length the caller has checked.
pub(crate) fn frame_accelerations_with_checked_length<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    dq: &[S],
) -> Vec<[S; 6]> {
    let zeros = vec![S::zero(); dq.len()];
    let motions = body_accelerations(config, dq, &zeros, Vec3::zero());
    config
        .model()
        .frames
        .iter()
        .map(|frame| {
            let Some(b) = frame.body else {
                return [S::zero(); 6];
            };
            S::section(|| "J̇q̇: task-frame classical acceleration".to_owned());
            let motion = &motions[b];
            let r = frame.offset.translation;
            let a = motion.acceleration
                + velocity_product_operator(motion.omega, motion.omega_dot).mul_vec(r);
            let rotation = kinematics.bodies[b].rotation;
            stack(rotation.mul_vec(a), rotation.mul_vec(motion.omega_dot))
        })
        .collect()
}
