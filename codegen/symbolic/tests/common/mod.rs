//! Random expression trees for property tests, with an unsimplified reference evaluator.

use proptest::prelude::*;
use symbolic::{Expr, Graph};

/// Number of distinct variables random trees draw from.
pub const VARIABLE_COUNT: usize = 3;

/// An expression tree built without any simplification.
#[derive(Clone, Debug)]
pub enum Tree {
    Constant(f64),
    Variable(usize),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Div(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
}

/// Random trees of bounded depth; constants include the special values 0, ±1, ±2.
pub fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        prop_oneof![
            Just(0.0),
            Just(1.0),
            Just(-1.0),
            Just(2.0),
            Just(-2.0),
            -3.0..3.0f64
        ]
        .prop_map(Tree::Constant),
        (0..VARIABLE_COUNT).prop_map(Tree::Variable),
    ];
    leaf.prop_recursive(5, 48, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Mul(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Div(Box::new(a), Box::new(b))),
            inner.clone().prop_map(|a| Tree::Neg(Box::new(a))),
            inner.clone().prop_map(|a| Tree::Sin(Box::new(a))),
            inner.prop_map(|a| Tree::Cos(Box::new(a))),
        ]
    })
}

/// A value with a forward bound on its accumulated rounding error.
#[derive(Clone, Copy, Debug)]
pub struct Bounded {
    pub value: f64,
    pub error: f64,
}

/// Smallest admissible |denominator| in the reference evaluation.
pub const MIN_DENOMINATOR: f64 = 0.1;

/// Evaluates `tree` exactly as written, with a first-order rounding-error bound
/// (unit roundoff per operation). `None` if a denominator is near zero.
pub fn reference_eval(tree: &Tree, vars: &[f64]) -> Option<Bounded> {
    let u = f64::EPSILON;
    let out = |value: f64, error: f64| Bounded {
        value,
        error: error + u * value.abs(),
    };
    Some(match tree {
        Tree::Constant(c) => Bounded {
            value: *c,
            error: 0.0,
        },
        Tree::Variable(i) => Bounded {
            value: vars[*i],
            error: 0.0,
        },
        Tree::Add(a, b) => {
            let (a, b) = (reference_eval(a, vars)?, reference_eval(b, vars)?);
            out(a.value + b.value, a.error + b.error)
        }
        Tree::Sub(a, b) => {
            let (a, b) = (reference_eval(a, vars)?, reference_eval(b, vars)?);
            out(a.value - b.value, a.error + b.error)
        }
        Tree::Mul(a, b) => {
            let (a, b) = (reference_eval(a, vars)?, reference_eval(b, vars)?);
            out(
                a.value * b.value,
                a.value.abs() * b.error + b.value.abs() * a.error + a.error * b.error,
            )
        }
        Tree::Div(a, b) => {
            let (a, b) = (reference_eval(a, vars)?, reference_eval(b, vars)?);
            if b.value.abs() < MIN_DENOMINATOR || b.error > 0.5 * b.value.abs() {
                return None;
            }
            let q = a.value / b.value;
            out(q, (a.error + q.abs() * b.error) / (b.value.abs() - b.error))
        }
        Tree::Neg(a) => {
            let a = reference_eval(a, vars)?;
            Bounded {
                value: -a.value,
                error: a.error,
            }
        }
        Tree::Sin(a) => {
            let a = reference_eval(a, vars)?;
            out(a.value.sin(), a.error + u)
        }
        Tree::Cos(a) => {
            let a = reference_eval(a, vars)?;
            out(a.value.cos(), a.error + u)
        }
    })
}

/// Builds `tree` in `graph` through the simplifying constructors.
pub fn build(graph: &mut Graph, tree: &Tree, vars: &[Expr]) -> Expr {
    match tree {
        Tree::Constant(c) => graph.constant(*c),
        Tree::Variable(i) => vars[*i],
        Tree::Add(a, b) => {
            let (a, b) = (build(graph, a, vars), build(graph, b, vars));
            graph.add(a, b)
        }
        Tree::Sub(a, b) => {
            let (a, b) = (build(graph, a, vars), build(graph, b, vars));
            graph.sub(a, b)
        }
        Tree::Mul(a, b) => {
            let (a, b) = (build(graph, a, vars), build(graph, b, vars));
            graph.mul(a, b)
        }
        Tree::Div(a, b) => {
            let (a, b) = (build(graph, a, vars), build(graph, b, vars));
            graph.div(a, b)
        }
        Tree::Neg(a) => {
            let a = build(graph, a, vars);
            graph.neg(a)
        }
        Tree::Sin(a) => {
            let a = build(graph, a, vars);
            graph.sin(a)
        }
        Tree::Cos(a) => {
            let a = build(graph, a, vars);
            graph.cos(a)
        }
    }
}

/// A graph with the variables `v0 … v{VARIABLE_COUNT-1}`.
pub fn graph_with_variables() -> (Graph, Vec<Expr>) {
    let mut graph = Graph::new();
    let vars = (0..VARIABLE_COUNT)
        .map(|i| graph.variable(&format!("v{i}")))
        .collect();
    (graph, vars)
}
