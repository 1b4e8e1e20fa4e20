//! The serial chain that derivations consume: the interface between this crate and
//! `codegen`. Pure numeric data (f64); no symbolic types here.
//!
//! Frames: body i's frame is the frame of the joint that moves it (URDF convention:
//! the child link frame equals the joint frame). At q = 0 the transform from body
//! i−1 (or the base link for i = 0) to body i is `parent_to_joint`; the joint then
//! rotates about / translates along `axis` (unit, in body i's frame).
//!
//! With axis canonicalisation (the default), a joint whose URDF axis is not ±x/±y/±z
//! gets a frame rotated so that its axis is +z: its body frame then differs from the
//! URDF link frame by that constant rotation (listed in `ChainReport`), while the
//! kinematics and the dynamics of the chain are those of the URDF.

/// A rigid transform: x_parent = rotation · x_child + translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Rotation matrix, row-major: `rotation[row][col]`.
    pub rotation: [[f64; 3]; 3],
    /// Translation \[m\].
    pub translation: [f64; 3],
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };
}

/// Kind of a movable chain joint (`continuous` is `Revolute` with infinite limits).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChainJointKind {
    /// Rotation about `axis`.
    Revolute,
    /// Translation along `axis`.
    Prismatic,
}

/// Limits of a chain joint (infinite where the URDF gives none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainLimit {
    /// Lower position limit \[rad or m\].
    pub lower: f64,
    /// Upper position limit \[rad or m\].
    pub upper: f64,
    /// Effort limit \[N·m or N\].
    pub effort: f64,
    /// Velocity limit \[rad/s or m/s\].
    pub velocity: f64,
}

/// Rigid-body inertia: mass, centre of mass and rotational inertia about the centre of
/// mass, all expressed in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidInertia {
    /// Mass \[kg\] (≥ 0; 0 for a massless body).
    pub mass: f64,
    /// Centre of mass in the body frame \[m\].
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, body-frame axes, symmetric \[kg·m²\].
    pub inertia: [[f64; 3]; 3],
}

impl RigidInertia {
    /// A body without mass.
    pub const ZERO: RigidInertia = RigidInertia {
        mass: 0.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    };
}

/// One movable joint of the chain and the (lumped) body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// URDF joint name.
    pub name: String,
    /// Name of the URDF link this joint moves (the chain body).
    pub child_link: String,
    /// Revolute or prismatic.
    pub kind: ChainJointKind,
    /// Transform from the previous body frame (or the base link) to this joint's frame at q = 0.
    pub parent_to_joint: Transform,
    /// Unit joint axis in this joint's frame.
    pub axis: [f64; 3],
    /// Limits (infinite position limits for continuous joints).
    pub limit: ChainLimit,
    /// Inertia of the body moved by this joint, with everything rigidly attached to it
    /// lumped in, in this joint's frame.
    pub body: RigidInertia,
}

/// A serial chain from a base link to a tip frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Robot name from the URDF.
    pub robot_name: String,
    /// Base link name (the fixed frame of all base-frame quantities).
    pub base_link: String,
    /// Tip link name.
    pub tip_link: String,
    /// Movable joints, base → tip.
    pub joints: Vec<ChainJoint>,
    /// Transform from the last joint's frame (or the base, for a chain without joints)
    /// to the tip frame, including fixed joints and the tool offset.
    pub tip: Transform,
}

impl Chain {
    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
}
