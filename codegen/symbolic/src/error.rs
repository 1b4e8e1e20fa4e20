//! Errors of graph evaluation.

use thiserror::Error;

/// Why a graph operation on user data failed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SymbolicError {
    /// An evaluated expression depends on a variable that was given no value.
    #[error("variable `{0}` has no value")]
    UnboundVariable(String),
    /// A handle does not belong to this graph.
    #[error("expression id {0} is not a node of this graph")]
    ForeignExpr(usize),
}
