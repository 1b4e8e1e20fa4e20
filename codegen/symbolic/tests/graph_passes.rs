//! Differentiation, evaluation and scheduling.

use symbolic::{Graph, OpCount, SymbolicError};

#[test]
fn derivative_of_known_functions() {
    let mut g = Graph::new();
    let x = g.variable("x");
    let y = g.variable("y");
    // f = x²·y + sin(x)/y
    let xx = g.mul(x, x);
    let xxy = g.mul(xx, y);
    let sx = g.sin(x);
    let quotient = g.div(sx, y);
    let f = g.add(xxy, quotient);
    let dfdx = g.derivative(f, x);
    let dfdy = g.derivative(f, y);
    let (xv, yv) = (0.7, 1.3);
    let got = g.eval(&[dfdx, dfdy], &[(x, xv), (y, yv)]).unwrap();
    let expected_dx = 2.0 * xv * yv + xv.cos() / yv;
    let expected_dy = xv * xv - xv.sin() / (yv * yv);
    assert!(
        (got[0] - expected_dx).abs() < 1e-14,
        "{} vs {expected_dx}",
        got[0]
    );
    assert!(
        (got[1] - expected_dy).abs() < 1e-14,
        "{} vs {expected_dy}",
        got[1]
    );
    let z = g.variable("z");
    let dfdz = g.derivative(f, z);
    assert_eq!(g.constant_value(dfdz), Some(0.0));
}

#[test]
fn directional_derivative_is_the_time_derivative() {
    let mut g = Graph::new();
    let q = g.variable("q[0]");
    let dq = g.variable("dq[0]");
    let c = g.cos(q);
    let d = g.directional_derivative(&[c], &[(q, dq)])[0];
    let got = g.eval(&[d], &[(q, 0.4), (dq, 2.0)]).unwrap()[0];
    assert!((got - (-(0.4_f64.sin()) * 2.0)).abs() < 1e-15);
}

#[test]
fn eval_reports_unbound_variables() {
    let mut g = Graph::new();
    let x = g.variable("x");
    let y = g.variable("y");
    let s = g.add(x, y);
    assert_eq!(
        g.eval(&[s], &[(x, 1.0)]),
        Err(SymbolicError::UnboundVariable("y".into()))
    );
    let other = {
        let mut big = Graph::new();
        for i in 0..10 {
            big.variable(&format!("v{i}"));
        }
        big.variable("last")
    };
    assert_eq!(g.eval(&[other], &[]), Err(SymbolicError::ForeignExpr(10)));
}

#[test]
fn schedule_eliminates_dead_code_and_counts_operations() {
    let mut g = Graph::new();
    let q = g.variable("q[0]");
    let s = g.sin(q);
    let c = g.cos(q);
    let sc = g.mul(s, c);
    let out = g.add(sc, s);
    let dead = g.div(c, s);
    let schedule = g.schedule(&[out, sc]);
    assert!(!schedule.contains(dead));
    assert_eq!(schedule.order(), &[q, s, c, sc, out]);
    assert_eq!(schedule.use_count(s), 2);
    assert_eq!(schedule.use_count(sc), 2, "read by `out` and as an output");
    assert_eq!(schedule.use_count(out), 1);
    assert_eq!(
        schedule.op_count(),
        OpCount {
            add: 1,
            mul: 1,
            trig: 1,
            total: 3,
            ..OpCount::default()
        },
        "sin and cos of q share one sin_cos"
    );
    let only_cos = g.schedule(&[dead]);
    assert_eq!(only_cos.op_count().trig, 1);
    let lone = g.cos(s);
    assert_eq!(g.schedule(&[lone]).op_count().trig, 2);
}

#[test]
fn deep_graphs_need_no_recursion() {
    let mut g = Graph::new();
    let x = g.variable("x");
    let mut e = x;
    for i in 0..200_000 {
        let c = g.constant(1.0 + (i % 7) as f64);
        let term = g.mul(c, x);
        let sine = g.sin(e);
        e = g.add(sine, term);
    }
    let d = g.derivative(e, x);
    let schedule = g.schedule(&[d]);
    assert!(schedule.order().len() > 200_000);
    let v = g.eval(&[e, d], &[(x, 0.1)]).unwrap();
    assert!(v[0].is_finite() && v[1].is_finite());
}
