//! `robot_model::sin_cos` against the platform libm (`f64::sin`, `f64::cos`): within 1 ulp
//! on 10⁶ random points of the joint range, and at the edges.

use robot_model::{sin_cos, REDUCTION_LIMIT};
use std::f64::consts::{FRAC_PI_2, PI};

/// Distance in units in the last place between two finite doubles of the same sign
/// (0 for equal values, including +0 and −0 when both are zero).
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    // Map the doubles onto a monotone integer line.
    let key = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 {
            i64::MIN - bits
        } else {
            bits
        }
    };
    key(a).abs_diff(key(b))
}

/// Worst (sin, cos) ulp distances from libm over `points`.
fn worst(points: impl Iterator<Item = f64>) -> (u64, u64, f64) {
    let mut worst = (0, 0, 0.0);
    for x in points {
        let (s, c) = sin_cos(x);
        let (ds, dc) = (ulps(s, x.sin()), ulps(c, x.cos()));
        if ds.max(dc) > worst.0.max(worst.1) {
            worst.2 = x;
        }
        worst.0 = worst.0.max(ds);
        worst.1 = worst.1.max(dc);
    }
    worst
}

/// A deterministic uniform generator on [0, 1) (xorshift64*).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let bits = state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn within_one_ulp_on_a_million_points_of_the_joint_range() {
    let mut next = uniform(0x9e37_79b9_7f4a_7c15);
    let (s, c, at) = worst((0..1_000_000).map(|_| (next() * 2.0 - 1.0) * 4.0 * PI));
    assert!(s <= 1 && c <= 1, "sin {s} ulp, cos {c} ulp at x = {at:e}");
}

#[test]
fn within_one_ulp_up_to_the_reduction_limit() {
    let mut next = uniform(0x0123_4567_89ab_cdef);
    let (s, c, at) = worst((0..100_000).map(|_| (next() * 2.0 - 1.0) * REDUCTION_LIMIT));
    assert!(s <= 1 && c <= 1, "sin {s} ulp, cos {c} ulp at x = {at:e}");
}

#[test]
fn within_one_ulp_at_the_edges() {
    let mut edges = vec![
        0.0,
        -0.0,
        1e-300,
        -1e-300,
        f64::MIN_POSITIVE,
        5e-324,
        1e-9,
        3.7e-8,
    ];
    for k in -64..=64 {
        let x = f64::from(k) * FRAC_PI_2;
        edges.extend([x, x.next_up(), x.next_down()]);
    }
    for x in [PI, 2.0 * PI, REDUCTION_LIMIT, 1e6, 1e10, 1e300, f64::MAX] {
        edges.extend([
            x,
            -x,
            x.next_up(),
            x.next_down(),
            -x.next_up(),
            -x.next_down(),
        ]);
    }
    for &x in &edges {
        let (s, c) = sin_cos(x);
        assert!(
            ulps(s, x.sin()) <= 1 && ulps(c, x.cos()) <= 1,
            "x = {x:e}: ({s:e}, {c:e}) vs libm ({:e}, {:e})",
            x.sin(),
            x.cos()
        );
    }
}

#[test]
fn signed_zero_tiny_arguments_nan_and_infinity_behave_as_libm() {
    let (s, c) = sin_cos(-0.0);
    assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    let (s, c) = sin_cos(0.0);
    assert!(s == 0.0 && s.is_sign_positive() && c == 1.0);
    assert_eq!(sin_cos(1e-20), (1e-20, 1.0));
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "x = {x}");
    }
}

/// `sin_cos_n` must give every element's `sin_cos` bit for bit (its two-lane path runs the
/// same operations), whatever the element's position and the other lane's value.
fn assert_same_bits_as_scalar<const N: usize>(x: [f64; N]) {
    let (sines, cosines) = robot_model::sin_cos_n(x);
    for (i, &xi) in x.iter().enumerate() {
        let (s, c) = sin_cos(xi);
        assert_eq!(
            (sines[i].to_bits(), cosines[i].to_bits()),
            (s.to_bits(), c.to_bits()),
            "element {i} of {N}: x = {xi:e}"
        );
    }
}

#[test]
fn sin_cos_n_equals_sin_cos_bit_for_bit() {
    let mut next = uniform(0x2545_f491_4f6c_dd1d);
    for _ in 0..200_000 {
        let pair = [
            (next() * 2.0 - 1.0) * 4.0 * PI,
            (next() * 2.0 - 1.0) * 4.0 * PI,
        ];
        assert_same_bits_as_scalar(pair);
    }
    for _ in 0..10_000 {
        let mut seven = [0.0; 7];
        for x in &mut seven {
            *x = (next() * 2.0 - 1.0) * 1e3;
        }
        assert_same_bits_as_scalar(seven);
    }
    // Edges: quadrant boundaries, signed zeros, tiny values, the reduction limit, and
    // lanes that leave the two-lane path (NaN, ±∞, beyond the limit) next to ordinary ones.
    let edges = [
        0.0,
        -0.0,
        1e-300,
        -1e-20,
        FRAC_PI_2,
        -FRAC_PI_2,
        PI,
        -PI,
        3.0 * FRAC_PI_2,
        REDUCTION_LIMIT,
        -REDUCTION_LIMIT,
        f64::from_bits(REDUCTION_LIMIT.to_bits() + 1),
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        0.5,
    ];
    for &a in &edges {
        for &b in &edges {
            let (sines, cosines) = robot_model::sin_cos_n([a, b]);
            for (k, &x) in [a, b].iter().enumerate() {
                let (s, c) = sin_cos(x);
                let same =
                    |p: f64, q: f64| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan());
                assert!(
                    same(sines[k], s) && same(cosines[k], c),
                    "lane {k} of ({a:e}, {b:e})"
                );
            }
        }
    }
    assert_same_bits_as_scalar::<0>([]);
    assert_same_bits_as_scalar([1.0]);
}
