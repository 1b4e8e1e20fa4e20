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
    /// Index of the parent movable joint (the body this joint is mounted on), `None` for
    /// a joint on the base. Always smaller than this joint's own index (depth-first order).
    pub parent: Option<usize>,
    /// Name of the URDF link this joint moves (the chain body).
    pub child_link: String,
    /// Revolute or prismatic.
    pub kind: ChainJointKind,
    /// Transform from the parent body frame (or the base link) to this joint's frame at q = 0.
    pub parent_to_joint: Transform,
    /// Unit joint axis in this joint's frame.
    pub axis: [f64; 3],
    /// Limits (infinite position limits for continuous joints).
    pub limit: ChainLimit,
    /// Inertia of the body moved by this joint, with everything rigidly attached to it
    /// lumped in, in this joint's frame.
    pub body: RigidInertia,
}

/// A task frame: a URDF link (plus an optional tool offset) rigidly attached to one body.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskFrame {
    /// The URDF link the frame is attached to (its name names the frame).
    pub link: String,
    /// The movable joint whose body carries the frame, `None` when the frame is fixed to
    /// the base.
    pub body: Option<usize>,
    /// Transform from that body's frame (or the base) to the task frame, including
    /// fixed joints, locked joints and the tool offset.
    pub offset: Transform,
}

/// A kinematic tree (a serial chain is the special case where joint i's parent is
/// i − 1) with its task frames: the model that the derivations consume.
///
/// Joints are numbered depth-first from the base, children in URDF document order, so
/// a joint's parent always comes before it.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Robot name from the URDF.
    pub robot_name: String,
    /// Base link name (the fixed frame of all base-frame quantities).
    pub base_link: String,
    /// Movable joints in depth-first order.
    pub joints: Vec<ChainJoint>,
    /// Task frames; the first is the primary frame (the old single "tip").
    pub frames: Vec<TaskFrame>,
}

impl Chain {
    /// A serial chain: joint i's parent becomes i − 1 (whatever `joints` say), and one
    /// task frame `tip_link` at `tip` on the last body (the base without joints).
    pub fn serial(
        robot_name: impl Into<String>,
        base_link: impl Into<String>,
        tip_link: impl Into<String>,
        mut joints: Vec<ChainJoint>,
        tip: Transform,
    ) -> Chain {
        for (i, joint) in joints.iter_mut().enumerate() {
            joint.parent = i.checked_sub(1);
        }
        let frames = vec![TaskFrame {
            link: tip_link.into(),
            body: joints.len().checked_sub(1),
            offset: tip,
        }];
        Chain {
            robot_name: robot_name.into(),
            base_link: base_link.into(),
            joints,
            frames,
        }
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The primary task frame (the tip of a serial chain), if any.
    pub fn tip(&self) -> Option<&TaskFrame> {
        self.frames.first()
    }

    /// Name of the primary frame's link, or the base link when there is no frame.
    pub fn tip_link(&self) -> &str {
        self.tip()
            .map_or(self.base_link.as_str(), |f| f.link.as_str())
    }

    /// Whether every joint's parent is the joint before it (a serial chain).
    pub fn is_serial(&self) -> bool {
        self.joints
            .iter()
            .enumerate()
            .all(|(i, j)| j.parent == i.checked_sub(1))
    }

    /// Joint indices from the base to `body` (inclusive), in that order.
    pub fn path_to(&self, body: Option<usize>) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = body;
        while let Some(k) = current {
            path.push(k);
            current = self.joints.get(k).and_then(|j| j.parent);
        }
        path.reverse();
        path
    }
}
