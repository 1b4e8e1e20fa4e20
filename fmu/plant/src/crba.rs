//! Numeric composite-rigid-body algorithm (Featherstone, RBDA §6.2) in body frames on
//! run-time body inertias: the mass matrix M(q) of a plant (a tree: `ChainBody::parent`)
//! whose bodies are scaled.

use crate::body_parameters::{ChainBody, OriginInertia};
use crate::joint_transform::JointTransform;
use crate::rnea::rotational;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Composite inertia of body i and its descendants about origin i (m, h, Ī), adding each
/// child k's expressed in frame i through ^iT_k = (R, p): h' = R h + m p,
/// Ī' = RĪRᵀ − m[p]×² − [p]×[Rh]× − [Rh]×[p]×. Then per joint i the unit-acceleration
/// force (revolute f = a × h, n = Ī a; prismatic f = m a, n = h × a) is carried to each
/// ancestor j along the path (f ← R f, n ← R n + p × f), M_ij = a_jᵀ n (a_jᵀ f for a
/// prismatic joint j); joints on different branches have M_ij = 0.
pub fn mass_matrix<const N: usize>(
    bodies: &[ChainBody; N],
    inertias: &[OriginInertia; N],
    transforms: &[JointTransform; N],
) -> SMatrix<f64, N, N> {
    let mut mass = [0.0; N];
    let mut first = [Vector3::zeros(); N];
    let mut bar = [Matrix3::zeros(); N];
    for i in 0..N {
        mass[i] = inertias[i].mass;
        first[i] = Vector3::from(inertias[i].first_moment);
        bar[i] = rotational(&inertias[i]);
    }
    // Children have larger indices than their parents: leaves first.
    for k in (0..N).rev() {
        let Some(i) = bodies[k].parent else { continue };
        let JointTransform {
            rotation,
            translation: p,
        } = transforms[k];
        let m = mass[k];
        let rh = rotation * first[k];
        mass[i] += m;
        first[i] += rh + p * m;
        // −m[p]×² − [p]×[Rh]× − [Rh]×[p]× = m(|p|² 1 − p pᵀ) + 2(p·Rh) 1 − Rh pᵀ − p Rhᵀ
        // (from [a]×[b]× = b aᵀ − (a·b) 1).
        let shift = Matrix3::identity() * (m * p.dot(&p) + 2.0 * p.dot(&rh))
            - p * p.transpose() * m
            - rh * p.transpose()
            - p * rh.transpose();
        bar[i] += rotation * bar[k] * rotation.transpose() + shift;
    }
    let mut out = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        let axis = Vector3::from(bodies[i].axis);
        let (mut f, mut n) = if bodies[i].prismatic {
            (axis * mass[i], first[i].cross(&axis))
        } else {
            (axis.cross(&first[i]), bar[i] * axis)
        };
        let project = |j: usize, f: &Vector3<f64>, n: &Vector3<f64>| {
            let a = Vector3::from(bodies[j].axis);
            if bodies[j].prismatic {
                a.dot(f)
            } else {
                a.dot(n)
            }
        };
        out[(i, i)] = project(i, &f, &n);
        let mut child = i;
        while let Some(j) = bodies[child].parent {
            let JointTransform {
                rotation,
                translation: p,
            } = transforms[child];
            f = rotation * f;
            n = rotation * n + p.cross(&f);
            let value = project(j, &f, &n);
            out[(i, j)] = value;
            out[(j, i)] = value;
            child = j;
        }
    }
    out
}
