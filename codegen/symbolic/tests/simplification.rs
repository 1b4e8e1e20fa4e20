//! Construction-time simplification and hash-consing.

use symbolic::{with_graph, Expr, Graph, Node};

fn setup() -> (Graph, Expr, Expr) {
    let mut graph = Graph::new();
    let x = graph.variable("x");
    let y = graph.variable("y");
    (graph, x, y)
}

#[test]
fn identities_return_the_operand() {
    let (mut g, x, _) = setup();
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    assert_eq!(g.mul(zero, x), zero);
    assert_eq!(g.mul(x, zero), zero);
    assert_eq!(g.mul(one, x), x);
    assert_eq!(g.mul(x, one), x);
    assert_eq!(g.add(x, zero), x);
    assert_eq!(g.add(zero, x), x);
    assert_eq!(g.sub(x, zero), x);
    assert_eq!(g.div(x, one), x);
    assert_eq!(g.sub(x, x), zero);
    assert_eq!(g.div(x, x), one);
    let minus_x = g.neg(x);
    assert_eq!(g.neg(minus_x), x);
    assert_eq!(g.node(minus_x), Node::Neg(x));
}

#[test]
fn minus_one_times_x_is_negation() {
    let (mut g, x, _) = setup();
    let minus_one = g.constant(-1.0);
    let product = g.mul(minus_one, x);
    assert_eq!(g.node(product), Node::Neg(x));
    assert_eq!(g.div(x, minus_one), product);
}

#[test]
fn constants_fold_and_combine() {
    let (mut g, x, _) = setup();
    let two = g.constant(2.0);
    let three = g.constant(3.0);
    let five = g.add(two, three);
    assert_eq!(g.constant_value(five), Some(5.0));
    let six = g.mul(two, three);
    assert_eq!(g.constant_value(six), Some(6.0));
    let three_x = g.mul(three, x);
    let six_x = g.mul(two, three_x);
    assert_eq!(g.node(six_x), Node::Mul(six, x));
    let sin_two = g.sin(two);
    assert_eq!(g.constant_value(sin_two), Some(2.0_f64.sin()));
    let one = g.constant(1.0);
    let one_plus_x = g.add(one, x);
    let three_plus_x = g.add(two, one_plus_x);
    assert_eq!(g.node(three_plus_x), Node::Add(three, x));
}

#[test]
fn commutative_operands_are_canonical() {
    let (mut g, x, y) = setup();
    assert_eq!(g.add(x, y), g.add(y, x));
    assert_eq!(g.mul(x, y), g.mul(y, x));
    assert_ne!(g.sub(x, y), g.sub(y, x));
    let two = g.constant(2.0);
    let product = g.mul(x, two);
    assert_eq!(g.node(product), Node::Mul(two, x), "constants go first");
}

#[test]
fn negations_move_outwards_and_are_absorbed() {
    let (mut g, x, y) = setup();
    let minus_x = g.neg(x);
    let minus_y = g.neg(y);
    let xy = g.mul(x, y);
    assert_eq!(g.mul(minus_x, y), g.neg(xy));
    assert_eq!(g.mul(minus_x, minus_y), xy);
    assert_eq!(g.add(x, minus_y), g.sub(x, y));
    assert_eq!(g.sub(x, minus_y), g.add(x, y));
    let x_minus_y = g.sub(x, y);
    assert_eq!(g.neg(x_minus_y), g.sub(y, x));
    assert_eq!(g.cos(minus_x), g.cos(x));
    let sin_x = g.sin(x);
    assert_eq!(g.sin(minus_x), g.neg(sin_x));
    let x_plus_x = g.add(x, x);
    assert_eq!(g.node(x_plus_x), Node::Mul(g.constant(2.0), x));
}

#[test]
fn identical_subexpressions_are_built_once() {
    let (mut g, x, y) = setup();
    let first = g.mul(x, y);
    let before = g.len();
    let second = g.mul(x, y);
    assert_eq!(first, second);
    assert_eq!(g.len(), before, "no new node");
    let s1 = g.sin(x);
    let s2 = g.sin(x);
    assert_eq!(s1, s2);
    assert_eq!(g.variable("x"), x);
}

#[test]
fn operators_build_into_the_installed_graph() {
    let (mut g, x, y) = setup();
    let (expr, same) = with_graph(&mut g, || {
        let e = (x * y + 1.0) / 2.0 - x.sin() * 0.0;
        (e, (y * x + 1.0) * 0.5)
    });
    assert_eq!(expr, same);
    let values = g.eval(&[expr], &[(x, 3.0), (y, 4.0)]).unwrap();
    assert_eq!(values, vec![6.5]);
}

#[test]
fn nested_with_graph_restores_the_outer_graph() {
    let (mut outer, x, _) = setup();
    let mut inner = Graph::new();
    let built = with_graph(&mut outer, || {
        let a = Expr::constant(1.0) + x;
        with_graph(&mut inner, || Expr::constant(5.0) * Expr::variable("z"));
        a + x
    });
    assert_eq!(inner.len(), 3);
    assert_eq!(outer.eval(&[built], &[(x, 2.0)]).unwrap(), vec![5.0]);
}

#[test]
#[should_panic(expected = "outside symbolic::with_graph")]
fn operators_without_a_graph_panic() {
    let (_, x, y) = setup();
    let _ = x + y;
}
