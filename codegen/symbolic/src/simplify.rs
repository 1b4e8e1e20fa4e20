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
        if let Some(sum) = self.add_reassociating_constants(a, b) {
            return sum;
        }
        if let Some(sum) = self.add_cancelling(a, b) {
            return sum;
        }
        if let Some((c, x, y)) = self.common_constant_factor(a, b) {
            let sum = self.add(x, y);
            return self.mul(c, sum);
        }
        let (lo, hi) = canonical_pair(self, a, b);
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
        if let Some(difference) = self.sub_reassociating_constants(a, b) {
            return difference;
        }
        if let Some(difference) = self.sub_cancelling(a, b) {
            return difference;
        }
        if let Some((c, x, y)) = self.common_constant_factor(a, b) {
            let difference = self.sub(x, y);
            return self.mul(c, difference);
        }
        if let Some(existing) = self.find(Node::Sub(a, b)) {
            return existing;
        }
        if let Some(reversed) = self.find(Node::Sub(b, a)) {
            // Shared negation: y − x already exists, so x − y is its negation (exact).
            return self.intern(Node::Neg(reversed));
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
        if let Some(c) = self.constant_value(lo) {
            if c < 0.0 {
                // (−c)·x = −(c·x): c·x and −c·x share one product (exact).
                let positive = self.constant(-c);
                let product = self.mul(positive, hi);
                return self.intern(Node::Neg(product));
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
            // −(x − y) is y − x if that exists, else the negation of x − y (which exists):
            // one node per difference and its opposite, built either way round.
            Node::Sub(x, y) => match self.find(Node::Sub(y, x)) {
                Some(reversed) => reversed,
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

/// The constant part of a sum: `e = rest + offset` for `c + x`, `x − c` (and `rest = e`,
/// offset 0 otherwise). `c − x` has no such form without a negation and is not split.
#[derive(Clone, Copy)]
struct Offset {
    rest: Expr,
    offset: f64,
}

impl Graph {
    /// `e` as rest + constant offset (see [`Offset`]).
    fn split_offset(&self, e: Expr) -> Option<Offset> {
        match self.node(e) {
            Node::Add(lo, hi) => self.constant_value(lo).map(|c| Offset {
                rest: hi,
                offset: c,
            }),
            Node::Sub(x, y) => self
                .constant_value(y)
                .filter(|_| self.constant_value(x).is_none())
                .map(|c| Offset {
                    rest: x,
                    offset: -c,
                }),
            _ => None,
        }
    }

    /// `rest + offset` with the offset folded into one constant operand.
    fn with_offset(&mut self, rest: Expr, offset: f64) -> Expr {
        let constant = self.constant(offset);
        self.add(constant, rest)
    }

    /// Constant re-association in a sum: c₁ + (x − c₂) = (c₁ − c₂) + x, c₁ + (c₂ − x) =
    /// (c₁ + c₂) − x, c₁ + (c₂ + x) = (c₁ + c₂) + x. The folded constant is rounded once,
    /// so the result can differ from the written order by one rounding of the constants.
    fn add_reassociating_constants(&mut self, a: Expr, b: Expr) -> Option<Expr> {
        let (c1, other) = match (self.constant_value(a), self.constant_value(b)) {
            (Some(c), None) => (c, b),
            (None, Some(c)) => (c, a),
            _ => return None,
        };
        if let Some(Offset { rest, offset }) = self.split_offset(other) {
            return Some(self.with_offset(rest, c1 + offset));
        }
        if let Node::Sub(x, y) = self.node(other) {
            if let Some(c2) = self.constant_value(x) {
                let constant = self.constant(c1 + c2);
                return Some(self.sub(constant, y));
            }
        }
        None
    }

    /// Constant re-association in a difference: (x + c₁) − c₂ = x + (c₁ − c₂),
    /// (c₁ − x) − c₂ = (c₁ − c₂) − x, c₁ − (x + c₂) = (c₁ − c₂) − x, c₁ − (c₂ − x) =
    /// (c₁ − c₂) + x.
    fn sub_reassociating_constants(&mut self, a: Expr, b: Expr) -> Option<Expr> {
        match (self.constant_value(a), self.constant_value(b)) {
            (None, Some(c2)) => {
                if let Some(Offset { rest, offset }) = self.split_offset(a) {
                    return Some(self.with_offset(rest, offset - c2));
                }
                if let Node::Sub(x, y) = self.node(a) {
                    if let Some(c1) = self.constant_value(x) {
                        let constant = self.constant(c1 - c2);
                        return Some(self.sub(constant, y));
                    }
                }
                None
            }
            (Some(c1), None) => {
                if let Some(Offset { rest, offset }) = self.split_offset(b) {
                    let constant = self.constant(c1 - offset);
                    return Some(self.sub(constant, rest));
                }
                if let Node::Sub(x, y) = self.node(b) {
                    if let Some(c2) = self.constant_value(x) {
                        return Some(self.with_offset(y, c1 - c2));
                    }
                }
                None
            }
            _ => None,
        }
    }

    /// Cancellation in a sum: (x − y) + y = x, y + (x − y) = x.
    fn add_cancelling(&mut self, a: Expr, b: Expr) -> Option<Expr> {
        for (sum_side, other) in [(a, b), (b, a)] {
            if let Node::Sub(x, y) = self.node(sum_side) {
                if y == other {
                    return Some(x);
                }
            }
        }
        None
    }

    /// Cancellation in a difference: (x + y) − x = y, (x − y) − x = −y, x − (x + y) = −y,
    /// x − (x − y) = y.
    fn sub_cancelling(&mut self, a: Expr, b: Expr) -> Option<Expr> {
        match self.node(a) {
            Node::Add(x, y) if x == b => return Some(y),
            Node::Add(x, y) if y == b => return Some(x),
            Node::Sub(x, y) if x == b => return Some(self.neg(y)),
            _ => {}
        }
        match self.node(b) {
            Node::Add(x, y) if x == a => Some(self.neg(y)),
            Node::Add(x, y) if y == a => Some(self.neg(x)),
            Node::Sub(x, y) if x == a => Some(y),
            _ => None,
        }
    }
}

impl Graph {
    /// `e` as c·rest for a constant c: `c·y` itself, or `x·(c·y)` (one level down, as
    /// products of a rotation entry and a scaled offset are built).
    fn constant_factor(&self, e: Expr) -> Option<(Expr, Scaled)> {
        let Node::Mul(lo, hi) = self.node(e) else {
            return None;
        };
        if self.constant_value(lo).is_some() {
            return Some((lo, Scaled::Direct(hi)));
        }
        for (x, other) in [(lo, hi), (hi, lo)] {
            if let Node::Mul(c, y) = self.node(other) {
                if self.constant_value(c).is_some() {
                    return Some((c, Scaled::Product(x, y)));
                }
            }
        }
        None
    }

    /// The cofactor of a [`Scaled`] term, built.
    fn cofactor(&mut self, scaled: Scaled) -> Expr {
        match scaled {
            Scaled::Direct(y) => y,
            Scaled::Product(x, y) => self.mul(x, y),
        }
    }

    /// `(c, x, y)` when a = c·x and b = c·y for one constant c, where c may sit one
    /// product down (x·(c·y)): factoring c·x ± c·y = c·(x ± y) saves a multiplication
    /// (it rounds differently from the two products).
    fn common_constant_factor(&mut self, a: Expr, b: Expr) -> Option<(Expr, Expr, Expr)> {
        let (c1, x) = self.constant_factor(a)?;
        let (c2, y) = self.constant_factor(b)?;
        if c1 != c2 {
            return None;
        }
        let x = self.cofactor(x);
        let y = self.cofactor(y);
        Some((c1, x, y))
    }
}

/// A term c·rest as found by [`Graph::constant_factor`].
#[derive(Clone, Copy)]
enum Scaled {
    /// c·y: the cofactor is y.
    Direct(Expr),
    /// x·(c·y): the cofactor is x·y (built only when the factoring applies).
    Product(Expr, Expr),
}
