//! Hash-consed scalar expression graph for code generation.
//!
//! A [`Graph`] owns every node; an [`Expr`] is a `Copy` handle (an index) into it.
//! Nodes are hash-consed: building an identical node twice returns the same handle,
//! so common subexpressions are shared by construction. Every constructor applies
//! cheap local simplifications (constant folding, identities, sign normalisation and a
//! canonical operand order for commutative operators), see [`Graph::add`] and friends.
//!
//! Children are always created before their parents, so node ids are a topological
//! order: every pass over the graph ([`Graph::derivative`], [`Graph::eval`],
//! [`Graph::schedule`]) is a single iterative sweep in id order, with no recursion.
//!
//! # Operator overloading
//! `Expr` implements `+ - * /` and unary `-` (also mixed with `f64`) by calling into
//! the graph installed for the current thread by [`with_graph`]:
//!
//! ```
//! use symbolic::{with_graph, Expr, Graph};
//! let mut graph = Graph::new();
//! let q0 = graph.variable("q[0]");
//! let y = with_graph(&mut graph, || 2.0 * q0.sin() * q0.cos() + 0.0);
//! let values = graph.eval(&[y], &[(q0, 0.3)]).unwrap();
//! assert!((values[0] - (2.0 * 0.3_f64).sin()).abs() < 1e-15);
//! ```
//!
//! Using an operator on `Expr` outside `with_graph` is a programmer error and panics.

mod context;
mod derivative;
mod error;
mod eval;
mod graph;
mod operators;
mod schedule;
mod simplify;

pub use context::{begin_section, with_current_graph, with_graph};
pub use error::SymbolicError;
pub use graph::{Expr, ExprMap, Graph, Node};
pub use schedule::{OpCount, Schedule};
