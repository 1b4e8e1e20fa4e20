//! Symbolic derivation of a robot's kinematics and dynamics from its URDF, and
//! emission of optimized, allocation-free Rust for it.

pub mod algorithm;
pub mod derive;
pub mod emit;
pub mod generate;
pub mod model_exprs;
pub mod scalar;

pub use generate::{generate_module, GenerateError, Generated, Options};
pub use model_exprs::{FrameExprs, ModelExprs};
pub use scalar::Scalar;
