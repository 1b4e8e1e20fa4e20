//! Symbolic differentiation by forward-mode propagation of tangents over the DAG.

use rustc_hash::FxHashMap;

use crate::graph::{Expr, Graph, Node};

impl Graph {
    /// ∂expr/∂var. Every occurrence of the node `var` has tangent 1 (if `var` is not a
    /// variable this is the partial derivative holding that subexpression independent).
    pub fn derivative(&mut self, expr: Expr, var: Expr) -> Expr {
        self.derivatives(&[expr], var)[0]
    }

    /// [∂eᵢ/∂var] for several expressions at once, sharing the work on common nodes.
    pub fn derivatives(&mut self, exprs: &[Expr], var: Expr) -> Vec<Expr> {
        let one = self.constant(1.0);
        self.directional_derivative(exprs, &[(var, one)])
    }

    /// Directional derivative ḟ = Σₖ ∂f/∂xₖ · tₖ for each f in `exprs`, with seeds
    /// `(xₖ, tₖ)` (e.g. `(q[k], dq[k])` gives the time derivative along q̇).
    ///
    /// Chain rule per node: (a±b)' = a'±b', (ab)' = a'b + ab', (a/b)' = (a' − (a/b)b')/b,
    /// (−a)' = −a', (sin a)' = cos a · a', (cos a)' = −sin a · a'.
    pub fn directional_derivative(&mut self, exprs: &[Expr], seeds: &[(Expr, Expr)]) -> Vec<Expr> {
        let seed_of: FxHashMap<Expr, Expr> = seeds.iter().copied().collect();
        let mut tangent: FxHashMap<Expr, Expr> = FxHashMap::default();
        for expr in self.reachable(exprs) {
            let derived = if let Some(&seed) = seed_of.get(&expr) {
                Some(seed)
            } else {
                self.tangent_of(expr, &tangent)
            };
            if let Some(t) = derived {
                if !self.is_constant(t, 0.0) {
                    tangent.insert(expr, t);
                }
            }
        }
        let zero = self.constant(0.0);
        exprs
            .iter()
            .map(|e| tangent.get(e).copied().unwrap_or(zero))
            .collect()
    }

    /// The tangent of one node from its operands' tangents (`None` = structurally zero).
    fn tangent_of(&mut self, expr: Expr, tangent: &FxHashMap<Expr, Expr>) -> Option<Expr> {
        let t = |e: Expr| tangent.get(&e).copied();
        match self.node(expr) {
            Node::Constant(_) | Node::Variable(_) => None,
            Node::Add(a, b) => match (t(a), t(b)) {
                (Some(ta), Some(tb)) => Some(self.add(ta, tb)),
                (ta, tb) => ta.or(tb),
            },
            Node::Sub(a, b) => match (t(a), t(b)) {
                (Some(ta), Some(tb)) => Some(self.sub(ta, tb)),
                (Some(ta), None) => Some(ta),
                (None, Some(tb)) => Some(self.neg(tb)),
                (None, None) => None,
            },
            Node::Mul(a, b) => {
                let left = t(a).map(|ta| self.mul(ta, b));
                let right = t(b).map(|tb| self.mul(a, tb));
                match (left, right) {
                    (Some(l), Some(r)) => Some(self.add(l, r)),
                    (l, r) => l.or(r),
                }
            }
            Node::Div(a, b) => {
                let numerator = match (t(a), t(b)) {
                    (Some(ta), Some(tb)) => {
                        let quotient_times_tb = self.mul(expr, tb);
                        Some(self.sub(ta, quotient_times_tb))
                    }
                    (Some(ta), None) => Some(ta),
                    (None, Some(tb)) => {
                        let quotient_times_tb = self.mul(expr, tb);
                        Some(self.neg(quotient_times_tb))
                    }
                    (None, None) => None,
                };
                numerator.map(|n| self.div(n, b))
            }
            Node::Neg(a) => t(a).map(|ta| self.neg(ta)),
            Node::Sin(a) => t(a).map(|ta| {
                let cosine = self.cos(a);
                self.mul(cosine, ta)
            }),
            Node::Cos(a) => t(a).map(|ta| {
                let sine = self.sin(a);
                let product = self.mul(sine, ta);
                self.neg(product)
            }),
        }
    }
}
