//! Rigid lumping of link inertias into one body (parallel-axis theorem), as Pinocchio's
//! `buildReducedModel` does at the neutral configuration.

use nalgebra::{Matrix3, Vector3};

use crate::chain::{RigidInertia, Transform};
use crate::model::Inertial;
use crate::rpy_rotation::origin_transform;
use crate::snapping::Snapper;
use crate::transform_algebra::{compose, rotation_matrix};

fn inertia_matrix(inertia: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| inertia[r][c])
}

fn inertia_array(matrix: &Matrix3<f64>) -> [[f64; 3]; 3] {
    // Symmetrise to remove round-off asymmetry from the rotations.
    std::array::from_fn(|r| std::array::from_fn(|c| 0.5 * (matrix[(r, c)] + matrix[(c, r)])))
}

/// A link's inertial in a body frame given T_body_link: c = T·c', I = R I' Rᵀ.
pub(crate) fn inertial_in_body_frame(
    inertial: &Inertial,
    body_to_link: &Transform,
    snapper: &mut Snapper,
) -> RigidInertia {
    let body_to_com = compose(body_to_link, &origin_transform(&inertial.origin, snapper));
    let rotation = rotation_matrix(&body_to_com);
    let inertia = rotation * inertia_matrix(&inertial.inertia) * rotation.transpose();
    RigidInertia {
        mass: inertial.mass,
        com: body_to_com.translation,
        inertia: inertia_array(&inertia),
    }
}

/// Composite of rigidly joined inertias in one frame: m = Σmᵢ, c = Σmᵢcᵢ/m,
/// I = Σ [Iᵢ + mᵢ(|dᵢ|²E − dᵢdᵢᵀ)] with dᵢ = cᵢ − c.
pub fn combine_inertias(parts: &[RigidInertia]) -> RigidInertia {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    let com = if mass > 0.0 {
        parts.iter().fold(Vector3::zeros(), |acc, p| {
            acc + Vector3::from(p.com) * p.mass
        }) / mass
    } else {
        Vector3::zeros()
    };
    let inertia = parts.iter().fold(Matrix3::zeros(), |acc, p| {
        let d = Vector3::from(p.com) - com;
        acc + inertia_matrix(&p.inertia)
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass
    });
    RigidInertia {
        mass,
        com: [com[0], com[1], com[2]],
        inertia: inertia_array(&inertia),
    }
}

/// The same inertia seen from a frame rotated by R (T_old_new = (R, 0)):
/// c' = Rᵀc, I' = Rᵀ I R.
pub(crate) fn rotate_inertia(body: &RigidInertia, rotation: &Matrix3<f64>) -> RigidInertia {
    let com = rotation.transpose() * Vector3::from(body.com);
    let inertia = rotation.transpose() * inertia_matrix(&body.inertia) * rotation;
    RigidInertia {
        mass: body.mass,
        com: [com[0], com[1], com[2]],
        inertia: inertia_array(&inertia),
    }
}

impl Inertial {
    /// This inertial in its link frame: c = xyz, I = R(rpy) I' R(rpy)ᵀ (no snapping).
    pub fn inertia_in_link_frame(&self) -> RigidInertia {
        inertial_in_body_frame(self, &Transform::IDENTITY, &mut Snapper::new(0.0))
    }
}
