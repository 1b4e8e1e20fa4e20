//! Joint-space mass matrix M(q) by the composite-rigid-body algorithm, in local frames.

use super::chain_model::{Configuration, JointModel};
use super::joint_transform::inertia_to_parent;
use super::spatial::{Force, Motion, Vec3};
use crate::Scalar;
use urdf_model::ChainJointKind;

/// Motion subspace S_i of a joint in its body frame: [a; 0] revolute, [0; a] prismatic.
pub fn motion_subspace<S: Scalar>(joint: &JointModel<S>) -> Motion<S> {
    match joint.kind {
        ChainJointKind::Revolute => Motion {
            angular: joint.axis,
            linear: Vec3::zero(),
        },
        ChainJointKind::Prismatic => Motion {
            angular: Vec3::zero(),
            linear: joint.axis,
        },
    }
}

/// CRBA (Featherstone Table 6.2): I^c_i = I_i + Σ children ^iX*_{i+1} I^c_{i+1} ^{i+1}X_i,
/// F = I^c_j S_j, M_jj = S_jᵀF, then F ← ^{i−1}X*_i F and M_ij = M_ji = S_iᵀF up the chain.
/// Returns `m[col][row]` (symmetric).
pub fn mass_matrix<S: Scalar>(config: &Configuration<'_, S>) -> Vec<Vec<S>> {
    let n = config.dof();
    let joints: Vec<_> = config.joints().collect();
    let mut m = vec![vec![S::zero(); n]; n];
    let mut composite = None;
    for j in (0..n).rev() {
        let (joint, _) = joints[j];
        let inertia = match composite {
            Some(child) => joint.inertia + child,
            None => joint.inertia,
        };
        let subspace = motion_subspace(joint);
        let mut force: Force<S> = inertia.mul_motion(subspace);
        m[j][j] = force.dot_motion(subspace);
        for i in (0..j).rev() {
            let (_, child_transform) = joints[i + 1];
            force = child_transform.force_to_parent(force);
            let value = force.dot_motion(motion_subspace(joints[i].0));
            m[j][i] = value;
            m[i][j] = value;
        }
        let (_, transform) = joints[j];
        composite = Some(inertia_to_parent(joint, transform, config.q()[j], &inertia));
    }
    m
}
