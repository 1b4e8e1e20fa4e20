//! Property: the symbolic derivative of a random tree matches a central finite difference.

mod common;

use common::{build, graph_with_variables, reference_eval, tree, VARIABLE_COUNT};
use proptest::prelude::*;

/// Central difference (f(x+h) − f(x−h)) / 2h of the unsimplified tree in variable `var`.
fn central_difference(tree: &common::Tree, values: &[f64], var: usize, h: f64) -> Option<f64> {
    let mut plus = values.to_vec();
    plus[var] += h;
    let mut minus = values.to_vec();
    minus[var] -= h;
    let f_plus = reference_eval(tree, &plus)?.value;
    let f_minus = reference_eval(tree, &minus)?.value;
    Some((f_plus - f_minus) / (2.0 * h))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]
    #[test]
    fn derivative_matches_central_difference(
        tree in tree(),
        values in proptest::collection::vec(-2.0..2.0f64, VARIABLE_COUNT),
        var in 0..VARIABLE_COUNT,
    ) {
        let h = 1e-5;
        let value = reference_eval(&tree, &values);
        let fd = central_difference(&tree, &values, var, h);
        // Denominators stay ≥ 0.1 in the whole stencil, so the tree is smooth there.
        prop_assume!(value.is_some_and(|v| v.value.abs() < 1e3));
        prop_assume!(fd.is_some_and(|d| d.is_finite() && d.abs() < 1e3));
        let fd = fd.unwrap();
        let (mut graph, vars) = graph_with_variables();
        let expr = build(&mut graph, &tree, &vars);
        let derivative = graph.derivative(expr, vars[var]);
        let bindings: Vec<_> = vars.iter().copied().zip(values.iter().copied()).collect();
        let symbolic = graph.eval(&[derivative], &bindings).unwrap()[0];
        // Truncation O(h²·f‴) plus cancellation O(ε·|f|/h).
        prop_assert!(
            (symbolic - fd).abs() <= 1e-4 * (1.0 + fd.abs()),
            "symbolic {symbolic} vs finite difference {fd}"
        );
    }
}
