//! URDF reader, validation, chain selection and lumping (see `chain` for the output).
//!
//! The reader walks quick-xml events into a small element tree that keeps line
//! numbers, so every validation error can point at the offending element.

mod axis_canonicalization;
pub mod chain;
mod chain_report;
mod chain_selection;
mod error;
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

pub use chain::{Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, Transform};
pub use chain_report::{ChainReport, LumpedBody, SnapReport};
pub use chain_selection::{ChainOptions, DEFAULT_SNAP_TOLERANCE};
pub use error::UrdfError;
pub use inertia_validation::{principal_moments, INERTIA_RELATIVE_TOLERANCE};
pub use lumping::combine_inertias;
pub use model::{Inertial, Joint, JointType, Limit, Link, Mimic, Origin, Urdf};
pub use parse::parse_urdf;
pub use rpy_rotation::rotation_from_rpy_row_major;
pub use spatial_chain::spatial_chain_urdf;
