//! Numeric evaluation of expressions in f64 (for tests and cross-checks), with the
//! generated code's `robot_model::sin_cos` for sine and cosine.

use rustc_hash::FxHashMap;

use crate::error::SymbolicError;
use crate::graph::{Expr, Graph, Node};

impl Graph {
    /// Evaluates `outputs` in f64 with the variable values `values` (pairs of variable
    /// handle and value), applying each node's operation in id (topological) order.
    pub fn eval(
        &self,
        outputs: &[Expr],
        values: &[(Expr, f64)],
    ) -> Result<Vec<f64>, SymbolicError> {
        if let Some(foreign) = outputs.iter().find(|e| e.id() >= self.len()) {
            return Err(SymbolicError::ForeignExpr(foreign.id()));
        }
        let given: FxHashMap<Expr, f64> = values.iter().copied().collect();
        let mut value = vec![f64::NAN; self.len()];
        for expr in self.reachable(outputs) {
            let v = |e: Expr| value[e.id()];
            value[expr.id()] = match self.node(expr) {
                Node::Constant(bits) => f64::from_bits(bits),
                Node::Variable(index) => match given.get(&expr) {
                    Some(&x) => x,
                    None => {
                        let name = self.variable_names().get(index as usize).cloned();
                        return Err(SymbolicError::UnboundVariable(name.unwrap_or_default()));
                    }
                },
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
                // The generated code's routine, so that `eval` equals it bit for bit.
                Node::Sin(a) => robot_model::sin_cos(v(a)).0,
                Node::Cos(a) => robot_model::sin_cos(v(a)).1,
            };
        }
        Ok(outputs.iter().map(|e| value[e.id()]).collect())
    }
}
