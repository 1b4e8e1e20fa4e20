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

/// CRBA (Featherstone Table 6.2) on a tree: I^c_i = I_i + Σ_{children c} ^iX*_c I^c_c ^cX_i,
/// F = I^c_j S_j, M_jj = S_jᵀF, then for each ancestor i of j (k the child of i on the
/// path) F ← ^iX*_k F and M_ij = M_ji = S_iᵀF. Entries of joints on different branches
/// are structural zeros. Returns `m[col][row]` (symmetric).
pub fn mass_matrix<S: Scalar>(config: &Configuration<'_, S>) -> Vec<Vec<S>> {
    let n = config.dof();
    let joints: Vec<_> = config.joints().collect();
    let mut m = vec![vec![S::zero(); n]; n];
    let mut composite = vec![None; n];
    for j in (0..n).rev() {
        let (joint, transform) = joints[j];
        S::section(|| format!("M: composite inertia of body {}", joint.body_name));
        let inertia = match composite[j] {
            Some(children) => joint.inertia + children,
            None => joint.inertia,
        };
        S::section(|| format!("M: column {j} ({})", joint.body_name));
        let subspace = motion_subspace(joint);
        let mut force: Force<S> = inertia.mul_motion(subspace);
        m[j][j] = force.dot_motion(subspace);
        let mut child = j;
        while let Some(i) = joints[child].0.parent {
            force = joints[child].1.force_to_parent(force);
            let value = force.dot_motion(motion_subspace(joints[i].0));
            m[j][i] = value;
            m[i][j] = value;
            child = i;
        }
        if let Some(p) = joint.parent {
            S::section(|| {
                format!(
                    "M: composite inertia of body {} to its parent",
                    joint.body_name
                )
            });
            let to_parent = inertia_to_parent(joint, transform, config.q()[j], &inertia);
            composite[p] = Some(match composite[p] {
                Some(sum) => sum + to_parent,
                None => to_parent,
            });
        }
    }
    m
}
