//! The parsed, validated URDF: links and joints as written (no chain selection yet).

use std::collections::HashMap;

use crate::error::UrdfError;

/// A URDF `<origin>`: translation `xyz` \[m\] and fixed-axis roll-pitch-yaw `rpy` \[rad\]
/// (R = Rz(yaw)·Ry(pitch)·Rx(roll)); both default to zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Origin {
    /// Translation \[m\].
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw \[rad\].
    pub rpy: [f64; 3],
}

/// A link's `<inertial>`, as written: the tensor is about the centre of mass in the
/// frame of `origin` (use [`Inertial::inertia_in_link_frame`] for the link frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Pose of the centre-of-mass frame in the link frame.
    pub origin: Origin,
    /// Mass \[kg\].
    pub mass: f64,
    /// Inertia tensor about the centre of mass, `origin`-frame axes, symmetric \[kg·m²\].
    pub inertia: [[f64; 3]; 3],
}

/// A URDF `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Link name.
    pub name: String,
    /// Inertial data; `None` for a massless link.
    pub inertial: Option<Inertial>,
    /// 1-based line of the `<link>` element.
    pub line: usize,
}

/// Joint types this crate accepts (`floating` and `planar` are rejected when parsing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// Rotation about the axis, limited.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// Rigid connection.
    Fixed,
}

impl JointType {
    /// The URDF spelling of the type.
    pub fn as_str(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
        }
    }
}

/// A URDF `<limit>`. Missing `lower`/`upper` are 0 (URDF default); missing
/// `effort`/`velocity` are infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// Lower position limit \[rad or m\].
    pub lower: f64,
    /// Upper position limit \[rad or m\].
    pub upper: f64,
    /// Effort limit \[N·m or N\].
    pub effort: f64,
    /// Velocity limit \[rad/s or m/s\].
    pub velocity: f64,
}

/// A URDF `<mimic>`: q = multiplier · q_joint + offset.
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The mimicked joint.
    pub joint: String,
    /// Multiplier (default 1).
    pub multiplier: f64,
    /// Offset (default 0).
    pub offset: f64,
}

/// A URDF `<joint>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Joint type.
    pub kind: JointType,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// Pose of the joint (= child link) frame in the parent link frame at q = 0.
    pub origin: Origin,
    /// Unit axis in the joint frame (default x; ignored for fixed joints).
    pub axis: [f64; 3],
    /// Limits, if given.
    pub limit: Option<Limit>,
    /// Mimic coupling, if given.
    pub mimic: Option<Mimic>,
    /// 1-based line of the `<joint>` element.
    pub line: usize,
}

/// A parsed and validated URDF: a tree of links connected by joints. Read-only (the
/// indices below must stay consistent with the links and joints), built by
/// [`crate::parse_urdf`].
#[derive(Clone, Debug, PartialEq)]
pub struct Urdf {
    /// Robot name.
    pub(crate) name: String,
    /// Links in document order.
    pub(crate) links: Vec<Link>,
    /// Joints in document order.
    pub(crate) joints: Vec<Joint>,
    /// Index of the root link in `links`.
    pub(crate) root: usize,
    /// Link name → index in `links`.
    pub(crate) link_index: HashMap<String, usize>,
    /// For each link, the index of the joint whose child it is (`None` for the root).
    pub(crate) parent_joint: Vec<Option<usize>>,
    /// For each joint, the indices of its (parent, child) links.
    pub(crate) joint_links: Vec<(usize, usize)>,
    /// For each link, the indices of the joints whose parent it is, in document order.
    pub(crate) child_joints: Vec<Vec<usize>>,
    /// Problems accepted while parsing (a missing robot name), as the error they become
    /// under `strict`.
    pub(crate) warnings: Vec<UrdfError>,
}

impl Urdf {
    /// Robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Problems accepted while parsing (each as the error it is under `strict`).
    pub fn warnings(&self) -> &[UrdfError] {
        &self.warnings
    }

    /// Links in document order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Joints in document order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The root link (the only link without a parent joint).
    pub fn root_link(&self) -> &Link {
        &self.links[self.root]
    }

    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.link_index.get(name).map(|&i| &self.links[i])
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The parent link index of link `link` (through its parent joint).
    pub(crate) fn parent_link(&self, link: usize) -> Option<usize> {
        self.parent_joint[link].map(|j| self.joint_links[j].0)
    }

    /// The child link index of joint `joint`.
    pub(crate) fn child_link(&self, joint: usize) -> usize {
        self.joint_links[joint].1
    }
}
