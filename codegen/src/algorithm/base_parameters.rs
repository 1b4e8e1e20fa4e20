//! Regrouped inertial parameters (Khalil and Kleinfinger 1987, Gautier and Khalil 1990):
//! the part of each body's inertia that its joint cannot move relative to the parent is
//! lumped into the parent. The joint torques τ(q, q̇, q̈) — hence M, c, g, inverse and
//! forward dynamics — are unchanged; the recursions multiply by fewer nonzero constants
//! (every body's mass, for one, ends up on the fixed base, where it does not move at all).
//!
//! Condition for a part I_move of body i's spatial inertia to be moved: it must be
//! invariant under the joint's motion (X_J(q)ᵀ I_move X_J(q) = I_move for every q, so in the
//! parent frame it is a constant) and carry no momentum along the joint (I_move S_i = 0, so
//! its motion is the parent's). Then it moves exactly like the parent and can be added to
//! the parent's inertia through the joint's fixed transform. With I = (m, h, Ī) about the
//! joint frame origin and a the joint axis:
//! - revolute about a: I_move = (m, (hᵀa) a, α(1 − a aᵀ)), with α = Ī_jj when a = ±e_k
//!   ((i, j) = (k+1, k+2) mod 3), which leaves Ī_jj = 0, and α = 0 for another axis;
//! - prismatic along a: I_move = (0, 0, Ī), the whole rotational inertia.
//!
//! Only joint torques are preserved: the wrench each joint transmits in its constrained
//! directions, and the bodies' individual inertias, are not (no generated function outputs
//! them).

use super::joint_transform::coordinate_axis;
use super::spatial::{SpatialInertia, SymMat3, Transform, Vec3};
use urdf_model::{Chain, ChainJointKind};

/// The regrouped inertia of every joint's body, about its joint frame origin (joint-frame
/// axes): the URDF body plus what its children passed on, less what it passes on to its
/// own parent (module doc); same order as `chain.joints`, which is depth-first (a parent
/// before its children).
pub fn base_parameters(chain: &Chain) -> Vec<SpatialInertia<f64>> {
    let n = chain.joints.len();
    // (m, h = m c, Ī = I_c + m((cᵀc)1 − c cᵀ)) of each URDF body, about its joint origin.
    let mut inertias: Vec<SpatialInertia<f64>> = chain
        .joints
        .iter()
        .map(|joint| SpatialInertia::constant(&joint.body))
        .collect();
    for i in (0..n).rev() {
        let joint = &chain.joints[i];
        let (kept, moved) = split(joint.kind, joint.axis, &inertias[i]);
        inertias[i] = kept;
        if let Some(p) = joint.parent {
            let fixed = Transform::<f64>::constant(&joint.parent_to_joint);
            inertias[p] = inertias[p] + moved.to_parent(&fixed);
        }
        // A joint on the fixed base: the moved part does not move at all and is dropped.
    }
    inertias
}

/// (kept, moved) parts of a body inertia across its joint (module doc).
fn split(
    kind: ChainJointKind,
    axis: [f64; 3],
    inertia: &SpatialInertia<f64>,
) -> (SpatialInertia<f64>, SpatialInertia<f64>) {
    let zero = SpatialInertia {
        mass: 0.0,
        first_moment: Vec3([0.0; 3]),
        rotational: SymMat3([0.0; 6]),
    };
    match kind {
        ChainJointKind::Prismatic => (
            SpatialInertia {
                rotational: SymMat3([0.0; 6]),
                ..*inertia
            },
            SpatialInertia {
                rotational: inertia.rotational,
                ..zero
            },
        ),
        ChainJointKind::Revolute => {
            let along_axis = Vec3(axis).dot(inertia.first_moment);
            let mut kept_moment = inertia.first_moment;
            let mut rotational = inertia.rotational;
            let mut alpha = 0.0;
            match coordinate_axis(axis) {
                Some((k, _)) => {
                    // Exact zeros where the moved part takes everything.
                    kept_moment.0[k] = 0.0;
                    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                    alpha = rotational.get(j, j);
                    // [xx, yy, zz, …]: slot i is the diagonal entry (i, i).
                    rotational.0[i] -= alpha;
                    rotational.0[j] = 0.0;
                }
                None => kept_moment = kept_moment - Vec3(axis).scale(along_axis),
            }
            let moved_rotational = SymMat3::from_upper(|r, c| {
                let identity = if r == c { 1.0 } else { 0.0 };
                alpha * (identity - axis[r] * axis[c])
            });
            (
                SpatialInertia {
                    mass: 0.0,
                    first_moment: kept_moment,
                    rotational,
                },
                SpatialInertia {
                    mass: inertia.mass,
                    first_moment: Vec3(axis).scale(along_axis),
                    rotational: moved_rotational,
                },
            )
        }
    }
}
