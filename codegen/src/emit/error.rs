//! Why emission failed.

use thiserror::Error;

/// Errors of [`super::emit_module`] and [`super::emit_crate`].
#[derive(Debug, Error)]
pub enum EmitError {
    /// A `--target-cpu` value that is not a CPU name.
    #[error("target CPU `{0}` is not a CPU name (letters, digits, `-`, `_`, `.`; e.g. x86-64-v3, native)")]
    InvalidTargetCpu(String),
    /// The module name is not a Rust identifier.
    #[error("module name `{0}` is not an identifier ([A-Za-z_][A-Za-z0-9_]*, no Rust, C or C++ keyword)")]
    InvalidModuleName(String),
    /// The model has no joints.
    #[error("the model has no joints")]
    NoJoints,
    /// The model has no task frame.
    #[error("the model has no task frame")]
    NoFrames,
    /// A term or metadata list does not have the size the DOF implies.
    #[error("{what} has {found} entries, expected {expected}")]
    DimensionMismatch {
        /// Which term or list.
        what: &'static str,
        /// The size the DOF implies.
        expected: usize,
        /// The size found.
        found: usize,
    },
    /// An expression handle does not belong to the graph.
    #[error("{function}: expression id {id} is not a node of the graph")]
    ForeignExpr {
        /// The function being emitted.
        function: String,
        /// The offending node id.
        id: usize,
    },
    /// An expression reads a variable the function has no parameter for.
    #[error("{function}: expression reads variable `{variable}`, which is not an input of it")]
    UnexpectedVariable {
        /// The function being emitted.
        function: String,
        /// The variable's name.
        variable: String,
    },
    /// Writing the crate failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}
