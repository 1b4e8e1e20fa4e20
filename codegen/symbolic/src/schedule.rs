//! Scheduling a set of outputs: reachable nodes in topological order (dead code
//! eliminated), use counts, and the operations straight-line code would execute.

use std::fmt;
use std::ops::{Add, AddAssign};

use rustc_hash::FxHashMap;

use crate::graph::{Expr, Graph, Node};

/// Arithmetic operations executed by code that computes every scheduled node once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions.
    pub add: usize,
    /// Subtractions.
    pub sub: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Trigonometric calls: a `sin` and a `cos` of the same argument count once (`sin_cos`).
    pub trig: usize,
    /// Sum of the above.
    pub total: usize,
}

impl Add for OpCount {
    type Output = OpCount;
    fn add(self, rhs: OpCount) -> OpCount {
        OpCount {
            add: self.add + rhs.add,
            sub: self.sub + rhs.sub,
            mul: self.mul + rhs.mul,
            div: self.div + rhs.div,
            neg: self.neg + rhs.neg,
            trig: self.trig + rhs.trig,
            total: self.total + rhs.total,
        }
    }
}

impl AddAssign for OpCount {
    fn add_assign(&mut self, rhs: OpCount) {
        *self = *self + rhs;
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops (add {}, sub {}, mul {}, div {}, neg {}, trig {})",
            self.total, self.add, self.sub, self.mul, self.div, self.neg, self.trig
        )
    }
}

/// The evaluation plan of a set of outputs.
#[derive(Clone, Debug)]
pub struct Schedule {
    order: Vec<Expr>,
    use_counts: FxHashMap<Expr, u32>,
    op_count: OpCount,
}

impl Schedule {
    /// Every node the outputs need (leaves included), in topological order.
    pub fn order(&self) -> &[Expr] {
        &self.order
    }

    /// How often `expr` is read: by scheduled nodes plus once per output slot naming it
    /// (0 if it is not scheduled).
    pub fn use_count(&self, expr: Expr) -> u32 {
        self.use_counts.get(&expr).copied().unwrap_or(0)
    }

    /// Whether `expr` is needed by the outputs.
    pub fn contains(&self, expr: Expr) -> bool {
        self.use_counts.contains_key(&expr)
    }

    /// Operations of the scheduled nodes.
    pub fn op_count(&self) -> OpCount {
        self.op_count
    }
}

impl Graph {
    /// Schedules `outputs`: topological order of the nodes reachable from them, use
    /// counts, and the operation count of computing each reachable node exactly once.
    pub fn schedule(&self, outputs: &[Expr]) -> Schedule {
        let order = self.reachable(outputs);
        let mut use_counts: FxHashMap<Expr, u32> = FxHashMap::default();
        use_counts.reserve(order.len());
        for &expr in &order {
            use_counts.entry(expr).or_insert(0);
            for operand in self.node(expr).operands() {
                *use_counts.entry(operand).or_insert(0) += 1;
            }
        }
        for &output in outputs {
            *use_counts.entry(output).or_insert(0) += 1;
        }
        let mut op_count = OpCount::default();
        for &expr in &order {
            match self.node(expr) {
                Node::Constant(_) | Node::Variable(_) => {}
                Node::Add(..) => op_count.add += 1,
                Node::Sub(..) => op_count.sub += 1,
                Node::Mul(..) => op_count.mul += 1,
                Node::Div(..) => op_count.div += 1,
                Node::Neg(_) => op_count.neg += 1,
                Node::Sin(_) => op_count.trig += 1,
                Node::Cos(a) => {
                    let paired = self
                        .find(Node::Sin(a))
                        .is_some_and(|sine| use_counts.contains_key(&sine));
                    if !paired {
                        op_count.trig += 1;
                    }
                }
            }
        }
        op_count.total = op_count.add
            + op_count.sub
            + op_count.mul
            + op_count.div
            + op_count.neg
            + op_count.trig;
        Schedule {
            order,
            use_counts,
            op_count,
        }
    }
}
