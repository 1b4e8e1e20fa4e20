//! Numeric recursive Newton–Euler in body frames (classical-acceleration form, as the
//! generator's `algorithm/rnea.rs`) on run-time body inertias: the bias forces
//! b(q, q̇) = c(q, q̇) + g(q) = RNEA(q, q̇, q̈ = 0) of a plant (a tree:
//! `ChainBody::parent`) whose bodies are scaled.

use crate::body_parameters::{ChainBody, OriginInertia};
use crate::joint_transform::JointTransform;
use nalgebra::{Matrix3, Vector3};

/// Ī as a matrix.
pub(crate) fn rotational(inertia: &OriginInertia) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| inertia.rotational[r][c])
}

/// b = c + g, with λ the parent (the base: ω = ω̇ = 0, a₀ = −g) and ^λT_i = (R, p):
/// forward ω_i = Rᵀω_λ (+ a q̇_i), ω̇_i = Rᵀω̇_λ + Rᵀω_λ × a q̇_i,
/// a_i = Rᵀ(a_λ + ω̇_λ × p + ω_λ × (ω_λ × p)) (+ 2ω_i × a q̇_i, prismatic);
/// f_i = m a_i + ω̇_i × h + ω_i × (ω_i × h), n_i = Īω̇_i + ω_i × Īω_i + h × a_i;
/// backward (children first) F_λ += R F_i, N_λ += R N_i + p × R F_i, τ_i = aᵀN_i (aᵀF_i).
pub fn bias_forces<const N: usize>(
    bodies: &[ChainBody; N],
    inertias: &[OriginInertia; N],
    transforms: &[JointTransform; N],
    gravity: [f64; 3],
    dq: &[f64; N],
) -> [f64; N] {
    let base_accel = -Vector3::from(gravity);
    let mut omegas = [Vector3::zeros(); N];
    let mut omega_dots = [Vector3::zeros(); N];
    let mut accels = [Vector3::zeros(); N];
    let mut forces = [Vector3::zeros(); N];
    let mut moments = [Vector3::zeros(); N];
    for i in 0..N {
        let (omega, omega_dot, accel) = match bodies[i].parent {
            Some(parent) => (omegas[parent], omega_dots[parent], accels[parent]),
            None => (Vector3::zeros(), Vector3::zeros(), base_accel),
        };
        let JointTransform {
            rotation,
            translation: p,
        } = transforms[i];
        let rt = rotation.transpose();
        let axis = Vector3::from(bodies[i].axis);
        let lin = rt * (accel + omega_dot.cross(&p) + omega.cross(&omega.cross(&p)));
        let omega_parent = rt * omega;
        let omega_dot_parent = rt * omega_dot;
        let joint_rate = axis * dq[i];
        let (omega, omega_dot, accel) = if bodies[i].prismatic {
            (
                omega_parent,
                omega_dot_parent,
                lin + 2.0 * omega_parent.cross(&joint_rate),
            )
        } else {
            (
                omega_parent + joint_rate,
                omega_dot_parent + omega_parent.cross(&joint_rate),
                lin,
            )
        };
        (omegas[i], omega_dots[i], accels[i]) = (omega, omega_dot, accel);
        let inertia = &inertias[i];
        let h = Vector3::from(inertia.first_moment);
        let bar = rotational(inertia);
        forces[i] = accel * inertia.mass + omega_dot.cross(&h) + omega.cross(&omega.cross(&h));
        moments[i] = bar * omega_dot + omega.cross(&(bar * omega)) + h.cross(&accel);
    }
    let mut tau = [0.0; N];
    // Children have larger indices than their parents: each body's force is complete
    // when it is visited.
    for i in (0..N).rev() {
        let axis = Vector3::from(bodies[i].axis);
        tau[i] = if bodies[i].prismatic {
            axis.dot(&forces[i])
        } else {
            axis.dot(&moments[i])
        };
        if let Some(parent) = bodies[i].parent {
            let JointTransform {
                rotation,
                translation: p,
            } = transforms[i];
            let f_child = rotation * forces[i];
            forces[parent] += f_child;
            moments[parent] += rotation * moments[i] + p.cross(&f_child);
        }
    }
    tau
}
