//! Property: building a random tree through the simplifying constructors does not
//! change its value beyond the rounding-error bound of the unsimplified evaluation.

mod common;

use common::{build, graph_with_variables, reference_eval, tree, VARIABLE_COUNT};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn simplified_graph_evaluates_like_the_tree(
        tree in tree(),
        values in proptest::collection::vec(-2.0..2.0f64, VARIABLE_COUNT),
    ) {
        let reference = reference_eval(&tree, &values);
        prop_assume!(reference.is_some_and(|r| r.value.is_finite() && r.error.is_finite()));
        let reference = reference.unwrap();
        let (mut graph, vars) = graph_with_variables();
        let expr = build(&mut graph, &tree, &vars);
        let bindings: Vec<_> = vars.iter().copied().zip(values.iter().copied()).collect();
        let simplified = graph.eval(&[expr], &bindings).unwrap()[0];
        // Both evaluations carry rounding errors of the same first-order bound.
        let tolerance = 4.0 * reference.error + f64::MIN_POSITIVE;
        prop_assert!(
            (simplified - reference.value).abs() <= tolerance,
            "simplified {simplified} vs reference {} (bound {tolerance})",
            reference.value
        );
    }
}
