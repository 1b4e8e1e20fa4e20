//! Inverse dynamics τ = M(q)q̈ + c(q, q̇) + g(q) by the recursive Newton–Euler
//! algorithm in local body frames, in its classical-acceleration form (Luh, Walker,
//! Paul 1980): no linear velocities are propagated, which keeps expressions small.

use super::body_accelerations::{body_accelerations, BodyMotion};
use super::chain_model::Configuration;
use super::spatial::{velocity_product_operator, Force, Vec3};
use super::{check_length, AlgorithmError};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// RNEA with the base accelerating at −g (gravity as a fictitious acceleration).
pub fn inverse_dynamics<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    gravity: [f64; 3],
) -> Result<Vec<S>, AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    check_length("ddq", ddq, config.dof())?;
    Ok(newton_euler(config, dq, ddq, gravity))
}

/// Forward pass [`body_accelerations`] from a base accelerating at −g; per body
/// f_i = m a_i + U_i h (U_i h = ω̇_i × h + ω_i × (ω_i × h), [`velocity_product_operator`]), n_i = Ī ω̇_i + ω_i × Ī ω_i + h × a_i about the
/// origin (with the regrouped inertias of [`super::base_parameters`], m = 0 for every body);
/// backward to the parent λ(i): f_λ(i) += R f_i, n_λ(i) += R n_i + r × R f_i, τ_i = aᵀn_i or aᵀf_i.
/// Lengths of `dq`, `ddq` must equal the configuration's (checked by the callers).
pub(crate) fn newton_euler<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    ddq: &[S],
    gravity: [f64; 3],
) -> Vec<S> {
    let base = Vec3::constant(gravity.map(|g| -g));
    let forces: Vec<Force<S>> = body_accelerations(config, dq, ddq, base)
        .iter()
        .zip(config.joints())
        .map(|(motion, (joint, _))| {
            S::section(|| format!("body {}: RNEA body force", joint.body_name));
            let BodyMotion {
                omega,
                omega_dot,
                acceleration,
            } = *motion;
            let inertia = &joint.inertia;
            let h = inertia.first_moment;
            let force = acceleration.scale(inertia.mass)
                + velocity_product_operator(omega, omega_dot).mul_vec(h);
            let moment = inertia.rotational.mul_vec(omega_dot)
                + omega.cross(inertia.rotational.mul_vec(omega))
                + h.cross(acceleration);
            Force { moment, force }
        })
        .collect();
    let joints: Vec<_> = config.joints().collect();
    let mut tau = vec![S::zero(); forces.len()];
    // Force transmitted by each body's children (summed into the parent, children first).
    let mut carried: Vec<Option<Force<S>>> = vec![None; forces.len()];
    for (i, (&(joint, transform), &body_force)) in joints.iter().zip(&forces).enumerate().rev() {
        S::section(|| format!("body {}: RNEA backward pass", joint.body_name));
        let force = match carried[i] {
            Some(children) => body_force + children,
            None => body_force,
        };
        tau[i] = match joint.kind {
            ChainJointKind::Revolute => joint.axis.dot(force.moment),
            ChainJointKind::Prismatic => joint.axis.dot(force.force),
        };
        if let Some(p) = joint.parent {
            let to_parent = transform.force_to_parent(force);
            carried[p] = Some(match carried[p] {
                Some(sum) => sum + to_parent,
                None => to_parent,
            });
        }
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
