//! Operator overloading on [`Expr`] through the graph installed by [`crate::with_graph`].

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::context::with_current_graph;
use crate::graph::{Expr, Graph};

impl Expr {
    /// The constant `value` in the current graph.
    pub fn constant(value: f64) -> Expr {
        with_current_graph(|graph| graph.constant(value))
    }

    /// The variable `name` in the current graph.
    pub fn variable(name: &str) -> Expr {
        with_current_graph(|graph| graph.variable(name))
    }

    /// sin(self) in the current graph.
    pub fn sin(self) -> Expr {
        with_current_graph(|graph| graph.sin(self))
    }

    /// cos(self) in the current graph.
    pub fn cos(self) -> Expr {
        with_current_graph(|graph| graph.cos(self))
    }

    /// ∂self/∂var in the current graph (see [`Graph::derivative`]).
    pub fn derivative(self, var: Expr) -> Expr {
        with_current_graph(|graph| graph.derivative(self, var))
    }
}

macro_rules! binary_operator {
    ($trait:ident, $method:ident, $assign_trait:ident, $assign_method:ident, $graph_method:path) => {
        impl $trait for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                with_current_graph(|graph| $graph_method(graph, self, rhs))
            }
        }
        impl $trait<f64> for Expr {
            type Output = Expr;
            fn $method(self, rhs: f64) -> Expr {
                with_current_graph(|graph| {
                    let rhs = graph.constant(rhs);
                    $graph_method(graph, self, rhs)
                })
            }
        }
        impl $trait<Expr> for f64 {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                with_current_graph(|graph| {
                    let lhs = graph.constant(self);
                    $graph_method(graph, lhs, rhs)
                })
            }
        }
        impl $assign_trait for Expr {
            fn $assign_method(&mut self, rhs: Expr) {
                *self = $trait::$method(*self, rhs);
            }
        }
        impl $assign_trait<f64> for Expr {
            fn $assign_method(&mut self, rhs: f64) {
                *self = $trait::$method(*self, rhs);
            }
        }
    };
}

binary_operator!(Add, add, AddAssign, add_assign, Graph::add);
binary_operator!(Sub, sub, SubAssign, sub_assign, Graph::sub);
binary_operator!(Mul, mul, MulAssign, mul_assign, Graph::mul);
binary_operator!(Div, div, DivAssign, div_assign, Graph::div);

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        with_current_graph(|graph| graph.neg(self))
    }
}
