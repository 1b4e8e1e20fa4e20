//! Axis canonicalisation: a joint whose axis a is not ±x/±y/±z gets its frame rotated
//! by R (R·e_z = a) so the axis becomes +z; the rotation is absorbed into the joint's
//! `parent_to_joint`, its body inertia and the transforms of its children and frames, so FK/M/c/g are unchanged.

use nalgebra::{Matrix3, Vector3};

use crate::chain::{ChainJoint, TaskFrame};
use crate::lumping::rotate_inertia;
use crate::snapping::Snapper;
use crate::transform_algebra::{compose, pure_rotation};

/// Whether `axis` is ±x, ±y or ±z exactly.
fn is_coordinate_axis(axis: &[f64; 3]) -> bool {
    axis.iter().filter(|v| **v == 0.0).count() == 2
}

/// A rotation R with R·e_z = a for unit `a`: Rodrigues' minimal rotation
/// R = E + [v]× + [v]×²/(1 + c), v = e_z × a, c = e_z · a, when a_z ≥ 0; otherwise
/// R = R'·Rx(π) with R' the minimal rotation taking e_z to −a (avoids 1 + c → 0).
pub(crate) fn rotation_taking_z_to(a: &Vector3<f64>) -> Matrix3<f64> {
    let minimal = |target: &Vector3<f64>| {
        let skew = Vector3::z().cross(target).cross_matrix();
        Matrix3::identity() + skew + skew * skew / (1.0 + target[2])
    };
    if a[2] >= 0.0 {
        minimal(a)
    } else {
        let flip_about_x = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
        minimal(&-a) * flip_about_x
    }
}

/// Snaps axis components, then rotates every non-coordinate-axis joint frame so its axis
/// is +z. Returns the names of the joints whose frames were rotated.
pub(crate) fn canonicalize_axes(
    joints: &mut [ChainJoint],
    frames: &mut [TaskFrame],
    snapper: &mut Snapper,
    rotate_frames: bool,
) -> Vec<String> {
    let mut rotated = Vec::new();
    for k in 0..joints.len() {
        let mut axis = joints[k].axis.map(|v| snapper.unit_value(v));
        let norm = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm > 0.0 {
            axis = axis.map(|v| v / norm);
        }
        joints[k].axis = axis;
        if !rotate_frames || is_coordinate_axis(&axis) {
            continue;
        }
        let rotation = rotation_taking_z_to(&Vector3::from(axis));
        let old_to_new = pure_rotation(&rotation);
        let new_to_old = pure_rotation(&rotation.transpose());
        let joint = &mut joints[k];
        joint.parent_to_joint = compose(&joint.parent_to_joint, &old_to_new);
        joint.axis = [0.0, 0.0, 1.0];
        joint.body = rotate_inertia(&joint.body, &rotation);
        rotated.push(joint.name.clone());
        for child in joints.iter_mut().filter(|j| j.parent == Some(k)) {
            child.parent_to_joint = compose(&new_to_old, &child.parent_to_joint);
        }
        for frame in frames.iter_mut().filter(|f| f.body == Some(k)) {
            frame.offset = compose(&new_to_old, &frame.offset);
        }
    }
    rotated
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_takes_z_to_the_axis_and_is_orthonormal() {
        let axes = [
            [0.0, 0.6, 0.8],
            [0.0, 0.6, -0.8],
            [1e-13, 0.0, -1.0],
            [0.0, -1e-12, 1.0],
            [0.3, -0.4, 0.5],
            [-0.2, 0.1, -0.9],
            [1.0, 1e-14, 0.0],
        ];
        for axis in axes {
            let a = Vector3::from(axis).normalize();
            let r = rotation_taking_z_to(&a);
            assert!((r * Vector3::z() - a).norm() < 1e-15, "{axis:?}");
            assert!(
                (r.transpose() * r - Matrix3::identity()).norm() < 1e-15,
                "{axis:?}"
            );
            assert!((r.determinant() - 1.0).abs() < 1e-15, "{axis:?}");
        }
    }
}
