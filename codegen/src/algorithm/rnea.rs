//! Inverse dynamics τ = M(q)q̈ + c(q, q̇) + g(q) by the recursive Newton–Euler
//! algorithm in local body frames.

use super::chain_model::Configuration;
use super::crba::motion_subspace;
use super::spatial::{Force, Motion, Vec3};
use super::{check_length, AlgorithmError};
use crate::Scalar;

/// RNEA (Featherstone Table 5.1): v_i = X_i v_{i−1} + S_i q̇_i,
/// a_i = X_i a_{i−1} + S_i q̈_i + v_i ×ₘ S_i q̇_i with a_0 = −g,
/// f_i = I_i a_i + v_i ×* I_i v_i, τ_i = S_iᵀ f_i, f_{i−1} += X_iᵀ f_i.
pub fn inverse_dynamics<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    gravity: [f64; 3],
) -> Result<Vec<S>, AlgorithmError> {
    let n = config.dof();
    check_length("dq", dq, n)?;
    check_length("ddq", ddq, n)?;
    Ok(newton_euler(config, dq, ddq, gravity))
}

/// The RNEA passes for inputs whose lengths the caller has checked.
pub(crate) fn newton_euler<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    gravity: [f64; 3],
) -> Vec<S> {
    let n = config.dof();
    let mut velocity = Motion::zero();
    let mut acceleration = Motion {
        angular: Vec3::zero(),
        linear: Vec3::constant(gravity.map(|g| -g)),
    };
    let mut forces: Vec<Force<S>> = Vec::with_capacity(n);
    for ((joint, transform), (&rate, &accel)) in config.joints().zip(dq.iter().zip(ddq)) {
        let subspace = motion_subspace(joint);
        let joint_velocity = subspace.scale(rate);
        velocity = transform.motion_to_child(velocity) + joint_velocity;
        acceleration = transform.motion_to_child(acceleration)
            + subspace.scale(accel)
            + velocity.cross_motion(joint_velocity);
        let momentum = joint.inertia.mul_motion(velocity);
        forces.push(joint.inertia.mul_motion(acceleration) + velocity.cross_force(momentum));
    }
    let mut tau = vec![S::zero(); n];
    let joints: Vec<_> = config.joints().collect();
    let mut carried: Option<Force<S>> = None;
    for i in (0..n).rev() {
        let (joint, _) = joints[i];
        let force = match carried {
            Some(child) => forces[i] + child,
            None => forces[i],
        };
        tau[i] = force.dot_motion(motion_subspace(joint));
        carried = Some(joints[i].1.force_to_parent(force));
    }
    tau
}

/// c(q, q̇) = RNEA(q, q̇, 0, 0).
pub fn coriolis<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
) -> Result<Vec<S>, AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    let zeros = vec![S::zero(); config.dof()];
    Ok(newton_euler(config, dq, &zeros, [0.0; 3]))
}

/// g(q) = RNEA(q, 0, 0, gravity).
pub fn gravity<S: Scalar>(config: &Configuration<'_, S>, gravity: [f64; 3]) -> Vec<S> {
    let zeros = vec![S::zero(); config.dof()];
    newton_euler(config, &zeros, &zeros, gravity)
}
