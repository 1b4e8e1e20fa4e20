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

#[test]
fn sums_cancel_their_own_terms() {
    let (mut g, x, y) = setup();
    let sum = g.add(x, y);
    assert_eq!(g.sub(sum, x), y, "(x + y) − x = y");
    assert_eq!(g.sub(sum, y), x, "(x + y) − y = x");
    let minus_y = g.neg(y);
    assert_eq!(g.sub(x, sum), minus_y, "x − (x + y) = −y");
    let difference = g.sub(x, y);
    assert_eq!(g.add(difference, y), x, "(x − y) + y = x");
    assert_eq!(g.add(y, difference), x, "y + (x − y) = x");
    assert_eq!(g.sub(x, difference), y, "x − (x − y) = y");
    assert_eq!(g.sub(difference, x), minus_y, "(x − y) − x = −y");
}

#[test]
fn cancellation_does_not_fire_on_other_terms() {
    let (mut g, x, y) = setup();
    let z = g.variable("z");
    let sum = g.add(x, y);
    let kept = g.sub(sum, z);
    assert_eq!(g.node(kept), Node::Sub(sum, z));
    // (x·y) − x shares no additive term with x.
    let product = g.mul(x, y);
    let kept_product = g.sub(product, x);
    assert_eq!(g.node(kept_product), Node::Sub(product, x));
}

#[test]
fn opposite_differences_share_one_node() {
    let (mut g, x, y) = setup();
    let x_minus_y = g.sub(x, y);
    let y_minus_x = g.sub(y, x);
    assert_eq!(g.node(y_minus_x), Node::Neg(x_minus_y));
    assert_eq!(g.neg(x_minus_y), y_minus_x);
    assert_eq!(g.neg(y_minus_x), x_minus_y);
    // The same value built again is the same handle, whichever way round.
    assert_eq!(g.sub(y, x), y_minus_x);
    assert_eq!(g.sub(x, y), x_minus_y);
    // The negation is absorbed by a sum: a + (y − x) = a − (x − y).
    let a = g.variable("a");
    let sum = g.add(a, y_minus_x);
    assert_eq!(g.node(sum), Node::Sub(a, x_minus_y));
}

#[test]
fn constants_reassociate_across_sums_and_differences() {
    let (mut g, x, _) = setup();
    let c = |g: &mut Graph, v: f64| g.constant(v);
    let third = c(&mut g, 0.333);
    let offset = g.add(third, x);
    assert_eq!(g.sub(offset, third), x, "(0.333 + x) − 0.333 = x");
    let two = c(&mut g, 2.0);
    let x_minus_two = g.sub(x, two);
    let five = c(&mut g, 5.0);
    let three = c(&mut g, 3.0);
    assert_eq!(
        g.add(five, x_minus_two),
        g.add(three, x),
        "5 + (x − 2) = 3 + x"
    );
    assert_eq!(
        g.sub(x_minus_two, three),
        g.sub(x, five),
        "(x − 2) − 3 = x − 5"
    );
    let two_minus_x = g.sub(two, x);
    assert_eq!(
        g.add(three, two_minus_x),
        g.sub(five, x),
        "3 + (2 − x) = 5 − x"
    );
    assert_eq!(
        g.sub(five, two_minus_x),
        g.add(three, x),
        "5 − (2 − x) = 3 + x"
    );
    assert_eq!(g.sub(five, offset), {
        let folded = c(&mut g, 5.0 - 0.333);
        g.sub(folded, x)
    });
}

#[test]
fn reassociation_leaves_residue_free_constants() {
    // 0.1 + 0.2 − 0.3 written as a chain: the constants fold into one (its rounding
    // residue 5.6e-17 stays, rather than a separate residue term appearing in the code).
    let (mut g, x, _) = setup();
    let a = g.constant(0.1);
    let b = g.constant(0.2);
    let s = g.add(a, x);
    let s = g.add(s, b);
    let e = g.constant(0.3);
    let s = g.sub(s, e);
    match g.node(s) {
        Node::Add(constant, rest) => {
            assert_eq!(rest, x);
            assert_eq!(g.constant_value(constant), Some(0.1 + 0.2 - 0.3));
        }
        other => panic!("expected one constant plus x, got {other:?}"),
    }
}

#[test]
fn common_constant_factors_are_factored() {
    let (mut g, x, y) = setup();
    let c = g.constant(9.81);
    let cx = g.mul(c, x);
    let cy = g.mul(c, y);
    let sum = g.add(cx, cy);
    let x_plus_y = g.add(x, y);
    assert_eq!(
        g.node(sum),
        Node::Mul(c, x_plus_y),
        "9.81x + 9.81y = 9.81(x + y)"
    );
    let minus = g.constant(-9.81);
    let mx = g.mul(minus, x);
    let my = g.mul(minus, y);
    let negative_sum = g.add(mx, my);
    assert_eq!(negative_sum, g.neg(sum), "−9.81x − 9.81y = −(9.81(x + y))");
    let difference = g.sub(cx, cy);
    let x_minus_y = g.sub(x, y);
    assert_eq!(g.node(difference), Node::Mul(c, x_minus_y));
}

#[test]
fn different_constants_are_not_factored() {
    let (mut g, x, y) = setup();
    let two = g.constant(2.0);
    let three = g.constant(3.0);
    let a = g.mul(two, x);
    let b = g.mul(three, y);
    let sum = g.add(a, b);
    assert_eq!(g.node(sum), Node::Add(a, b));
    // Nor is a product of two variables (x·y + x·z stays: distributing non-constant
    // factors is not done).
    let z = g.variable("z");
    let xy = g.mul(x, y);
    let xz = g.mul(x, z);
    let kept = g.add(xy, xz);
    assert_eq!(g.node(kept), Node::Add(xy, xz));
}

#[test]
fn constant_factors_one_product_down_factor_and_negative_ones_share_the_product() {
    let (mut g, x, y) = setup();
    let z = g.variable("z");
    let c = g.constant(0.0825);
    let cy = g.mul(c, y);
    let product = g.mul(x, cy);
    // Alone, x·(c·y) keeps sharing c·y (no hoisting: it would cost a product per user).
    assert_eq!(g.node(product), Node::Mul(x, cy));
    // In a sum with another multiple of c: x·(c·y) + c·z = c·(x·y + z).
    let cz = g.mul(c, z);
    let sum = g.add(product, cz);
    let xy = g.mul(x, y);
    let inner = g.add(xy, z);
    assert_eq!(g.node(sum), Node::Mul(c, inner));
    let minus_c = g.constant(-0.0825);
    let negative = g.mul(minus_c, y);
    assert_eq!(g.node(negative), Node::Neg(cy), "−0.0825·y = −(0.0825·y)");
    assert_eq!(g.neg(negative), cy);
}

#[test]
fn floating_point_unsafe_identities_are_not_applied() {
    // x·y/y, (x/y)·y and (x + y) + (−x) in another association than the ones above
    // are left alone, as is x + x·c (no distribution over non-constant factors).
    let (mut g, x, y) = setup();
    let quotient = g.div(x, y);
    let back = g.mul(quotient, y);
    assert_eq!(g.node(back), Node::Mul(y, quotient));
    let xy = g.mul(x, y);
    let over = g.div(xy, y);
    assert_eq!(g.node(over), Node::Div(xy, y));
    // sin²+cos² is not folded to 1.
    let s = g.sin(x);
    let c = g.cos(x);
    let ss = g.mul(s, s);
    let cc = g.mul(c, c);
    let one = g.add(ss, cc);
    assert_eq!(g.node(one), Node::Add(ss, cc));
}
