//! Numeric recursive Newton–Euler in body frames (classical-acceleration form, as the
//! generator's `algorithm/rnea.rs`) on run-time body inertias: the bias forces
//! b(q, q̇) = c(q, q̇) + g(q) = RNEA(q, q̇, q̈ = 0) of a plant whose bodies are scaled.

use crate::body_parameters::{ChainBody, OriginInertia};
use crate::joint_transform::JointTransform;
use nalgebra::{Matrix3, Vector3};

/// Ī as a matrix.
pub(crate) fn rotational(inertia: &OriginInertia) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| inertia.rotational[r][c])
}

/// b = c + g: forward ω_i = Rᵀω_{i−1} (+ a q̇_i), ω̇_i = Rᵀω̇_{i−1} + Rᵀω_{i−1} × a q̇_i,
/// a_i = Rᵀ(a_{i−1} + ω̇_{i−1} × p + ω_{i−1} × (ω_{i−1} × p)) (+ 2ω_i × a q̇_i, prismatic),
/// base a₀ = −g; f_i = m a_i + ω̇_i × h + ω_i × (ω_i × h), n_i = Īω̇_i + ω_i × Īω_i + h × a_i;
/// backward F_i = f_i + R F_{i+1}, N_i = n_i + R N_{i+1} + p × R F_{i+1}, τ_i = aᵀN_i (aᵀF_i).
pub fn bias_forces<const N: usize>(
    bodies: &[ChainBody; N],
    inertias: &[OriginInertia; N],
    transforms: &[JointTransform; N],
    gravity: [f64; 3],
    dq: &[f64; N],
) -> [f64; N] {
    let mut omega = Vector3::zeros();
    let mut omega_dot = Vector3::zeros();
    let mut accel = -Vector3::from(gravity);
    let mut forces = [Vector3::zeros(); N];
    let mut moments = [Vector3::zeros(); N];
    for i in 0..N {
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
        if bodies[i].prismatic {
            omega = omega_parent;
            omega_dot = omega_dot_parent;
            accel = lin + 2.0 * omega.cross(&joint_rate);
        } else {
            omega = omega_parent + joint_rate;
            omega_dot = omega_dot_parent + omega_parent.cross(&joint_rate);
            accel = lin;
        }
        let inertia = &inertias[i];
        let h = Vector3::from(inertia.first_moment);
        let bar = rotational(inertia);
        forces[i] = accel * inertia.mass + omega_dot.cross(&h) + omega.cross(&omega.cross(&h));
        moments[i] = bar * omega_dot + omega.cross(&(bar * omega)) + h.cross(&accel);
    }
    let mut tau = [0.0; N];
    for i in (0..N).rev() {
        if i + 1 < N {
            let JointTransform {
                rotation,
                translation: p,
            } = transforms[i + 1];
            let f_child = rotation * forces[i + 1];
            forces[i] += f_child;
            moments[i] += rotation * moments[i + 1] + p.cross(&f_child);
        }
        let axis = Vector3::from(bodies[i].axis);
        tau[i] = if bodies[i].prismatic {
            axis.dot(&forces[i])
        } else {
            axis.dot(&moments[i])
        };
    }
    tau
}
