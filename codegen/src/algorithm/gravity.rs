//! Gravity torques g(q) = ∂U/∂q from composite first moments of mass, a cheaper
//! special case of RNEA(q, 0, 0, gravity) that reuses the forward kinematics.

use super::chain_model::Configuration;
use super::forward_kinematics::Kinematics;
use super::spatial::Vec3;
use crate::Scalar;
use urdf_model::ChainJointKind;

/// g_i = a_i · (g_i⁽ⁱ⁾ × h^c_i) (revolute), −M_i a_i · g_i⁽ⁱ⁾ (prismatic), with the gravity
/// vector in body i's frame g_i⁽ⁱ⁾ = ^0R_iᵀ g, composite mass M_i = m_i + Σ_c M_c and
/// composite first moment h^c_i = h_i + Σ_c (R_c h^c_c + M_c r_c) over the children c
/// (frame i).
pub fn gravity<S: Scalar>(
    config: &Configuration<'_, S>,
    kinematics: &Kinematics<S>,
    gravity: [f64; 3],
) -> Vec<S> {
    let n = config.dof();
    let g = Vec3::constant(gravity);
    let joints: Vec<_> = config.joints().collect();
    let mut tau = vec![S::zero(); n];
    // (Σ M_c, Σ h^c_c expressed in frame i) of the children of each body.
    let mut carried: Vec<Option<(S, Vec3<S>)>> = vec![None; n];
    for i in (0..n).rev() {
        let (joint, transform) = joints[i];
        S::section(|| format!("g: composite first moment of body {}", joint.body_name));
        let (mass, first_moment) = match carried[i] {
            Some((mass, moment)) => (
                joint.inertia.mass + mass,
                joint.inertia.first_moment + moment,
            ),
            None => (joint.inertia.mass, joint.inertia.first_moment),
        };
        let local_gravity = match kinematics.bodies.get(i) {
            Some(body) => body.rotation.transpose_mul_vec(g),
            None => g,
        };
        tau[i] = match joint.kind {
            ChainJointKind::Revolute => joint.axis.dot(local_gravity.cross(first_moment)),
            ChainJointKind::Prismatic => -(joint.axis.dot(local_gravity) * mass),
        };
        if let Some(p) = joint.parent {
            let moment =
                transform.rotation.mul_vec(first_moment) + transform.translation.scale(mass);
            carried[p] = Some(match carried[p] {
                Some((sum_mass, sum_moment)) => (sum_mass + mass, sum_moment + moment),
                None => (mass, moment),
            });
        }
    }
    tau
}
