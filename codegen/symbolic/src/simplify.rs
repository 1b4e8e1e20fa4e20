//! Node constructors with construction-time simplification.
//!
//! Every rule is local (looks at most two levels down), so construction stays O(1)
//! per node. Rules that change floating-point results are limited to constant
//! reassociation (`2·(3·x) = 6·x`, `1 + (2 + x) = 3 + x`) and the algebraic
//! identities listed on each constructor.

use crate::graph::{Expr, Graph, Node};

/// Operand order for commutative operators: constants first, then by id.
fn canonical_pair(graph: &Graph, a: Expr, b: Expr) -> (Expr, Expr) {
    let key = |e: Expr| (graph.constant_value(e).is_none(), e);
    if key(a) <= key(b) {
        (a, b)
    } else {
        (b, a)
    }
}

/// Whether 1/c is exact (c is a power of two within the normal range).
fn has_exact_reciprocal(c: f64) -> bool {
    c.is_normal() && (1.0 / c).is_normal() && {
        let bits = c.to_bits();
        bits & ((1u64 << 52) - 1) == 0
    }
}

impl Graph {
    /// a + b, with c₁+c₂ folded, x+0 = x, a+(−b) = a−b, x+x = 2·x, c₁+(c₂+x) = (c₁+c₂)+x.
    pub fn add(&mut self, a: Expr, b: Expr) -> Expr {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            (None, Some(0.0)) => return a,
            (None, Some(y)) if y < 0.0 => {
                let positive = self.constant(-y);
                return self.sub(a, positive);
            }
            (Some(x), None) if x < 0.0 => {
                let positive = self.constant(-x);
                return self.sub(b, positive);
            }
            _ => {}
        }
        if let Node::Neg(y) = self.node(b) {
            return self.sub(a, y);
        }
        if let Node::Neg(x) = self.node(a) {
            return self.sub(b, x);
        }
        if a == b {
            let two = self.constant(2.0);
            return self.mul(two, a);
        }
        let (lo, hi) = canonical_pair(self, a, b);
        if let (Some(c1), Node::Add(inner_lo, inner_hi)) = (self.constant_value(lo), self.node(hi))
        {
            if let Some(c2) = self.constant_value(inner_lo) {
                let sum = self.constant(c1 + c2);
                return self.add(sum, inner_hi);
            }
        }
        self.intern(Node::Add(lo, hi))
    }

    /// a − b, with c₁−c₂ folded, x−0 = x, 0−x = −x, x−x = 0, a−(−b) = a+b, (−a)−b = −(a+b).
    pub fn sub(&mut self, a: Expr, b: Expr) -> Expr {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (None, Some(0.0)) => return a,
            (Some(0.0), None) => return self.neg(b),
            (None, Some(y)) if y < 0.0 => {
                let positive = self.constant(-y);
                return self.add(a, positive);
            }
            _ => {}
        }
        if a == b {
            return self.constant(0.0);
        }
        if let Node::Neg(y) = self.node(b) {
            return self.add(a, y);
        }
        if let Node::Neg(x) = self.node(a) {
            let sum = self.add(x, b);
            return self.neg(sum);
        }
        self.intern(Node::Sub(a, b))
    }

    /// a · b, with c₁·c₂ folded, 0·x = 0, 1·x = x, (−1)·x = −x, (−a)·b = −(a·b),
    /// c₁·(c₂·x) = (c₁c₂)·x.
    pub fn mul(&mut self, a: Expr, b: Expr) -> Expr {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), None) => return b,
            (None, Some(1.0)) => return a,
            (Some(-1.0), None) => return self.neg(b),
            (None, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        if let Node::Neg(x) = self.node(a) {
            let product = self.mul(x, b);
            return self.neg(product);
        }
        if let Node::Neg(y) = self.node(b) {
            let product = self.mul(a, y);
            return self.neg(product);
        }
        let (lo, hi) = canonical_pair(self, a, b);
        if let (Some(c1), Node::Mul(inner_lo, inner_hi)) = (self.constant_value(lo), self.node(hi))
        {
            if let Some(c2) = self.constant_value(inner_lo) {
                let product = self.constant(c1 * c2);
                return self.mul(product, inner_hi);
            }
        }
        self.intern(Node::Mul(lo, hi))
    }

    /// a / b, with c₁/c₂ folded, 0/x = 0, x/1 = x, x/(−1) = −x, x/x = 1, signs pulled out,
    /// x/c = (1/c)·x when 1/c is exact.
    pub fn div(&mut self, a: Expr, b: Expr) -> Expr {
        match (self.constant_value(a), self.constant_value(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(0.0), None) => return self.constant(0.0),
            (_, Some(1.0)) => return a,
            (_, Some(-1.0)) => return self.neg(a),
            (None, Some(y)) if has_exact_reciprocal(y) => {
                let reciprocal = self.constant(1.0 / y);
                return self.mul(reciprocal, a);
            }
            _ => {}
        }
        if a == b {
            return self.constant(1.0);
        }
        if let Node::Neg(x) = self.node(a) {
            let quotient = self.div(x, b);
            return self.neg(quotient);
        }
        if let Node::Neg(y) = self.node(b) {
            let quotient = self.div(a, y);
            return self.neg(quotient);
        }
        self.intern(Node::Div(a, b))
    }

    /// −a, with −c folded, −(−x) = x, −(a−b) = b−a, −(c·x) = (−c)·x.
    pub fn neg(&mut self, a: Expr) -> Expr {
        match self.node(a) {
            Node::Constant(bits) => self.constant(-f64::from_bits(bits)),
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.sub(y, x),
            Node::Mul(lo, hi) => match self.constant_value(lo) {
                Some(c) => {
                    let negated = self.constant(-c);
                    self.mul(negated, hi)
                }
                None => self.intern(Node::Neg(a)),
            },
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// sin a, with sin c folded and sin(−x) = −sin x.
    pub fn sin(&mut self, a: Expr) -> Expr {
        match self.node(a) {
            Node::Constant(bits) => self.constant(f64::from_bits(bits).sin()),
            Node::Neg(x) => {
                let sine = self.sin(x);
                self.neg(sine)
            }
            _ => self.intern(Node::Sin(a)),
        }
    }

    /// cos a, with cos c folded and cos(−x) = cos x.
    pub fn cos(&mut self, a: Expr) -> Expr {
        match self.node(a) {
            Node::Constant(bits) => self.constant(f64::from_bits(bits).cos()),
            Node::Neg(x) => self.cos(x),
            _ => self.intern(Node::Cos(a)),
        }
    }
}
