//! The scalar type the derivation algorithms are generic over.
//!
//! Implemented for `f64` (numeric evaluation, used to cross-check) and for
//! `symbolic::Expr` (expression building, used to generate code).

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A field-like scalar with the operations rigid-body algorithms need.
pub trait Scalar:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A numeric constant.
    fn constant(value: f64) -> Self;
    /// The additive identity.
    fn zero() -> Self {
        Self::constant(0.0)
    }
    /// The multiplicative identity.
    fn one() -> Self {
        Self::constant(1.0)
    }
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Names the derivation step that the following operations belong to (a comment in
    /// generated code; nothing for numbers).
    fn section(_label: impl FnOnce() -> String) {}
}

impl Scalar for f64 {
    fn constant(value: f64) -> Self {
        value
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// Symbolic scalars: every operation adds a node to the graph installed by
/// [`symbolic::with_graph`] (using them outside it panics: a programmer error).
impl Scalar for symbolic::Expr {
    fn constant(value: f64) -> Self {
        symbolic::Expr::constant(value)
    }
    fn sin(self) -> Self {
        symbolic::Expr::sin(self)
    }
    fn cos(self) -> Self {
        symbolic::Expr::cos(self)
    }
    fn section(label: impl FnOnce() -> String) {
        symbolic::begin_section(label);
    }
}
