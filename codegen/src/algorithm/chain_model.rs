//! The tree's constant data as scalars, and the joint transforms at a configuration.

use super::base_parameters::base_parameters;
use super::joint_transform::joint_transform;
use super::spatial::{SpatialInertia, Transform, Vec3};
use super::{check_length, AlgorithmError};
use crate::Scalar;
use urdf_model::{reduce_body_frames, Chain, ChainJointKind};

/// One joint of the chain with its constants converted to scalars.
#[derive(Clone, Debug)]
pub struct JointModel<S> {
    /// The URDF link this joint moves (names the body in generated code's comments).
    pub body_name: String,
    /// Index of the parent joint (`None`: mounted on the base); smaller than this one's.
    pub parent: Option<usize>,
    /// Revolute or prismatic.
    pub kind: ChainJointKind,
    /// Transform from the previous body (or the base) to the joint frame at q = 0.
    pub parent_to_joint: Transform<S>,
    /// Unit joint axis in the joint frame (constants).
    pub axis: Vec3<S>,
    /// The same axis as numbers, to choose the cheapest rotation formula.
    pub axis_value: [f64; 3],
    /// Regrouped spatial inertia of the body moved by the joint, about the joint frame
    /// origin ([`base_parameters`]: the same joint torques as the URDF's bodies).
    pub inertia: SpatialInertia<S>,
    /// Whether the fixed rotation is a signed permutation (entries 0, ±1 only).
    pub fixed_rotation_is_permutation: bool,
    /// The joint's angle offset θ from the body-frame reduction: the joint turns by
    /// q + θ about its axis. `None`: no offset.
    pub angle_offset: Option<f64>,
}

/// A task frame's constants as scalars.
#[derive(Clone, Debug)]
pub struct FrameModel<S> {
    /// The joint whose body carries the frame (`None`: the base).
    pub body: Option<usize>,
    /// Transform from that body (or the base) to the frame.
    pub offset: Transform<S>,
}

/// A kinematic tree's constants as scalars (a serial chain: parent of i is i − 1).
#[derive(Clone, Debug)]
pub struct ChainModel<S> {
    /// Movable joints, depth-first (parents first).
    pub joints: Vec<JointModel<S>>,
    /// Task frames; the first is the primary frame (the tip of a chain).
    pub frames: Vec<FrameModel<S>>,
}

impl<S: Scalar> ChainModel<S> {
    /// Converts the chain's f64 data to scalar constants, after the body-frame reduction
    /// ([`reduce_body_frames`]: body frames turned about and slid along their joint axes
    /// and joint angle offsets, which give the constant transforms exact zeros; same
    /// kinematics and dynamics) and the regrouping of the inertias ([`base_parameters`]:
    /// same joint torques).
    pub fn new(chain: &Chain) -> Self {
        let reduced = reduce_body_frames(chain);
        let chain = &reduced.chain;
        let inertias = base_parameters(chain);
        let joints = chain
            .joints
            .iter()
            .zip(&reduced.angle_offsets)
            .zip(&inertias)
            .map(|((j, angle_offset), inertia)| JointModel {
                body_name: j.child_link.clone(),
                parent: j.parent,
                kind: j.kind,
                parent_to_joint: Transform::constant(&j.parent_to_joint),
                axis: Vec3::constant(j.axis),
                axis_value: j.axis,
                inertia: SpatialInertia::from_values(inertia),
                fixed_rotation_is_permutation: j
                    .parent_to_joint
                    .rotation
                    .iter()
                    .flatten()
                    .all(|&x| x == 0.0 || x.abs() == 1.0),
                angle_offset: angle_offset.map(|[cos, sin]| sin.atan2(cos)),
            })
            .collect();
        let frames = chain
            .frames
            .iter()
            .map(|f| FrameModel {
                body: f.body,
                offset: Transform::constant(&f.offset),
            })
            .collect();
        ChainModel { joints, frames }
    }

    /// Parent joint of joint `i` (`None` for the base or an out-of-range index).
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.joints.get(i).and_then(|j| j.parent)
    }

    /// Joints from the base to `body` inclusive, in that order (empty for the base).
    pub fn path_to(&self, body: Option<usize>) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = body;
        while let Some(k) = current {
            path.push(k);
            current = self.parent(k);
        }
        path.reverse();
        path
    }

    /// Whether joint `j` lies on the path from the base to `body`.
    pub fn supports(&self, j: usize, body: Option<usize>) -> bool {
        let mut current = body;
        while let Some(k) = current {
            if k == j {
                return true;
            }
            current = self.parent(k);
        }
        false
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}

/// A chain at a configuration q: the parent-from-child transform of every body.
#[derive(Clone, Debug)]
pub struct Configuration<'a, S> {
    model: &'a ChainModel<S>,
    q: Vec<S>,
    transforms: Vec<Transform<S>>,
}

impl<'a, S: Scalar> Configuration<'a, S> {
    /// Builds the joint transforms ^{i−1}T_i(q_i) of every joint.
    pub fn new(model: &'a ChainModel<S>, q: &[S]) -> Result<Self, AlgorithmError> {
        check_length("q", q, model.dof())?;
        Ok(Self::with_checked_length(model, q))
    }

    /// [`Configuration::new`] for a `q` whose length the caller has checked.
    pub(crate) fn with_checked_length(model: &'a ChainModel<S>, q: &[S]) -> Self {
        let transforms = model
            .joints
            .iter()
            .zip(q)
            .map(|(joint, &qi)| {
                S::section(|| format!("body {}: joint transform", joint.body_name));
                joint_transform(joint, qi)
            })
            .collect();
        Configuration {
            model,
            q: q.to_vec(),
            transforms,
        }
    }

    /// The chain's constants.
    pub fn model(&self) -> &'a ChainModel<S> {
        self.model
    }

    /// Joint positions.
    pub fn q(&self) -> &[S] {
        &self.q
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.transforms.len()
    }

    /// Joints with their transform at q, base → tip.
    pub fn joints(
        &self,
    ) -> impl ExactSizeIterator<Item = (&JointModel<S>, &Transform<S>)> + DoubleEndedIterator {
        self.model.joints.iter().zip(&self.transforms)
    }

    /// The parent-from-child transforms, base → tip.
    pub fn transforms(&self) -> &[Transform<S>] {
        &self.transforms
    }
}
