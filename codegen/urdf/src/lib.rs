//! URDF reader, validation, chain selection and lumping (see `chain` for the output).

pub mod chain;

pub use chain::{Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, Transform};
