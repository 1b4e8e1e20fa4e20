//! The derivation on symbolic scalars: evaluating the expressions gives the f64
//! derivation's numbers, structural zeros fold away, and the operation counts per term
//! (printed with `--nocapture`) stay small.

mod algorithm_support;

use algorithm_support::*;
use codegen::derive::derive_symbolic;
use codegen::ModelExprs;
use symbolic::{Expr, Graph, OpCount};

const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Every term's expressions, named, in the order of `ModelExprs`.
fn terms_of(e: &ModelExprs<Expr>) -> Vec<(&'static str, Vec<Expr>)> {
    let flat6 = |m: &[[Expr; 6]]| m.iter().flatten().copied().collect::<Vec<_>>();
    vec![
        (
            "forward_kinematics",
            e.position
                .iter()
                .chain(e.rotation.iter().flatten())
                .copied()
                .collect(),
        ),
        ("jacobian", flat6(&e.jacobian)),
        ("jacobian_derivative", flat6(&e.jacobian_derivative)),
        ("jacobian_dot_qdot", e.jacobian_dot_qdot.to_vec()),
        (
            "mass_matrix",
            e.mass_matrix.iter().flatten().copied().collect(),
        ),
        ("coriolis", e.coriolis.clone()),
        ("gravity", e.gravity.clone()),
    ]
}

/// The same terms from the f64 derivation.
fn values_of(t: &ModelExprs<f64>) -> Vec<Vec<f64>> {
    vec![
        t.position
            .iter()
            .chain(t.rotation.iter().flatten())
            .copied()
            .collect(),
        flat(&t.jacobian),
        flat(&t.jacobian_derivative),
        t.jacobian_dot_qdot.to_vec(),
        flat_vec(&t.mass_matrix),
        t.coriolis.clone(),
        t.gravity.clone(),
    ]
}

#[test]
fn symbolic_expressions_evaluate_to_the_numeric_derivation() {
    let mut rng = Rng::new(31);
    for c in 0..14 {
        let dof = 1 + (c % 7);
        let chain = random_chain(&mut rng, dof);
        let (mut graph, exprs) = derive_symbolic(&chain, GRAVITY);
        let q_vars: Vec<Expr> = (0..dof)
            .map(|i| graph.variable(&format!("q[{i}]")))
            .collect();
        let dq_vars: Vec<Expr> = (0..dof)
            .map(|i| graph.variable(&format!("dq[{i}]")))
            .collect();
        let symbolic_terms = terms_of(&exprs);
        for _ in 0..8 {
            let q = rng.vec(dof, -3.0, 3.0);
            let dq = rng.vec(dof, -2.0, 2.0);
            let values: Vec<(Expr, f64)> = q_vars
                .iter()
                .zip(&q)
                .chain(dq_vars.iter().zip(&dq))
                .map(|(&v, &x)| (v, x))
                .collect();
            let numeric = values_of(&terms(&chain, &q, &dq, GRAVITY));
            for ((name, outputs), expected) in symbolic_terms.iter().zip(&numeric) {
                let evaluated = match graph.eval(outputs, &values) {
                    Ok(v) => v,
                    Err(e) => panic!("{name}: {e}"),
                };
                assert_close(name, &evaluated, expected, 1e-12);
            }
        }
    }
}

#[test]
fn planar_chain_folds_out_of_plane_terms_to_constant_zeros() {
    let mut rng = Rng::new(32);
    let mut chain = random_chain(&mut rng, 4);
    for joint in &mut chain.joints {
        joint.kind = urdf_model::ChainJointKind::Revolute;
        joint.axis = [0.0, 0.0, 1.0];
        joint.parent_to_joint.rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    chain.frames[0].offset.rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let (graph, exprs) = derive_symbolic(&chain, GRAVITY);
    for column in exprs.jacobian.iter().chain(&exprs.jacobian_derivative) {
        for row in [2, 3, 4] {
            assert_eq!(
                graph.constant_value(column[row]),
                Some(0.0),
                "row {row} not folded"
            );
        }
    }
    for row in 2..5 {
        assert_eq!(
            graph.constant_value(exprs.jacobian_dot_qdot[row]),
            Some(0.0)
        );
    }
    assert_eq!(graph.constant_value(exprs.rotation[2][2]), Some(1.0));
    // Gravity along z does no work on joints about z.
    for g in &exprs.gravity {
        assert_eq!(graph.constant_value(*g), Some(0.0));
    }
}

/// Operation count of each term alone and of all terms together (shared nodes once).
fn op_counts(graph: &Graph, exprs: &ModelExprs<Expr>) -> (Vec<(&'static str, OpCount)>, OpCount) {
    let terms = terms_of(exprs);
    let each = terms
        .iter()
        .map(|(name, outputs)| (*name, graph.schedule(outputs).op_count()))
        .collect();
    let all: Vec<Expr> = terms.iter().flat_map(|(_, o)| o.iter().copied()).collect();
    (each, graph.schedule(&all).op_count())
}

/// Operations of the fused `terms` function: FK, J, J̇q̇, M, c, g (not J̇).
fn terms_count(graph: &Graph, exprs: &ModelExprs<Expr>) -> OpCount {
    let outputs: Vec<Expr> = terms_of(exprs)
        .into_iter()
        .filter(|(name, _)| *name != "jacobian_derivative")
        .flat_map(|(_, o)| o)
        .collect();
    graph.schedule(&outputs).op_count()
}

/// What each term adds to the fused `terms` function (total minus total without it).
fn marginal_counts(graph: &Graph, exprs: &ModelExprs<Expr>) -> Vec<(&'static str, usize)> {
    let terms: Vec<_> = terms_of(exprs)
        .into_iter()
        .filter(|(name, _)| *name != "jacobian_derivative")
        .collect();
    let total = terms_count(graph, exprs).total;
    terms
        .iter()
        .map(|(name, _)| {
            let rest: Vec<Expr> = terms
                .iter()
                .filter(|(other, _)| other != name)
                .flat_map(|(_, o)| o.iter().copied())
                .collect();
            (*name, total - graph.schedule(&rest).op_count().total)
        })
        .collect()
}

#[test]
fn panda_like_arm_operation_counts() {
    let chain = panda_like_chain();
    let (graph, exprs) = derive_symbolic(&chain, GRAVITY);
    let (each, total) = op_counts(&graph, &exprs);
    println!("panda-like 7-DOF, graph nodes {}", graph.len());
    for (name, count) in &each {
        println!("  {name:<20} {count}");
    }
    println!("  {:<20} {total}", "all (fused)");
    println!("  {:<20} {}", "terms (no J̇)", terms_count(&graph, &exprs));
    for (name, marginal) in marginal_counts(&graph, &exprs) {
        println!("  marginal in terms: {name:<20} {marginal}");
    }
    // Sharing: the fused total is at most the sum of the parts.
    let sum: usize = each.iter().map(|(_, c)| c.total).sum();
    assert!(total.total <= sum);
    // One sin_cos per joint and no divisions anywhere.
    assert_eq!(total.trig, 7);
    assert_eq!(total.div, 0);
}

#[test]
fn general_axes_arm_operation_counts() {
    let mut rng = Rng::new(33);
    let chain = random_chain(&mut rng, 7);
    let (graph, exprs) = derive_symbolic(&chain, GRAVITY);
    let (each, total) = op_counts(&graph, &exprs);
    println!(
        "random 7-DOF (general axes and rotations), graph nodes {}",
        graph.len()
    );
    for (name, count) in &each {
        println!("  {name:<20} {count}");
    }
    println!("  {:<20} {total}", "all (fused)");
    let revolute = chain
        .joints
        .iter()
        .filter(|j| j.kind == urdf_model::ChainJointKind::Revolute)
        .count();
    assert_eq!(total.trig, revolute);
    assert_eq!(total.div, 0);
}
