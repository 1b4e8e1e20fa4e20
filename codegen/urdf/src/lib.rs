//! URDF reader, validation, chain selection and lumping (see `chain` for the output).
//!
//! - [`parse_urdf`]: the reader walks quick-xml events into a small element tree that
//!   keeps the line of every element (serde deserialisation would lose positions and
//!   turn every problem into one generic message), then reads links and joints,
//!   validating every number, the tree topology and the inertias ([`UrdfError`]).
//! - [`Urdf::chain`]: cuts the serial chain base → tip, folds fixed joints into constant
//!   transforms, lumps every rigidly attached link into its chain body (as Pinocchio's
//!   `buildReducedModel` at q = 0), snaps constants and canonicalises joint axes
//!   ([`ChainOptions`], [`ChainReport`]).
//! - [`spatial_chain_urdf`]: a deterministic n-DOF test arm for scaling tests.

mod axis_canonicalization;
pub mod chain;
mod chain_report;
mod chain_selection;
mod error;
mod frame_reduction;
mod inertia_validation;
mod lumping;
mod model;
mod parse;
mod rpy_rotation;
mod snapping;
mod spatial_chain;
mod topology;
mod transform_algebra;
mod xml_tree;

pub use chain::{
    Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, TaskFrame, Transform,
};
pub use chain_report::{ChainReport, LumpedBody, SnapReport};
pub use chain_selection::{ChainOptions, FrameOption, LockedJoint, DEFAULT_SNAP_TOLERANCE};
pub use error::UrdfError;
pub use frame_reduction::{reduce_body_frames, rotation_about, ReducedFrames, RESIDUE};
pub use inertia_validation::{
    principal_moments, INERTIA_ABSOLUTE_TOLERANCE, INERTIA_NEGATIVE_WARNING,
    INERTIA_RELATIVE_TOLERANCE,
};
pub use lumping::combine_inertias;
pub use model::{Inertial, Joint, JointType, Limit, Link, Mimic, Origin, Urdf};
pub use parse::parse_urdf;
pub use rpy_rotation::rotation_from_rpy_row_major;
pub use spatial_chain::{spatial_chain_urdf, spatial_tree_urdf};
