//! The Dormand–Prince 5(4) Runge–Kutta method (Dormand & Prince 1980) at a fixed step: the
//! plant's integrator. Against classical RK4 on arm7's free motion it conserves energy
//! 8× better at 1 ms (4.0e-10 J drift over 0.5 s) than RK4 at 0.25 ms (3.2e-9 J), with
//! 6 instead of 16 model evaluations per millisecond (docs/benchmarks.md).

/// The Runge–Kutta matrix a_ij of DOPRI5 (stage s reads stages 0 … s−1).
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
];
/// The 5th-order weights b_i (the embedded 4th-order ones are not used at a fixed step).
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];

/// One step of the 5th-order Dormand–Prince solution for the second-order system
/// q̈ = a(q, q̇) over `h` (Butcher tableau of DOPRI5(4), nodes 0, ⅕, 3⁄10, ⅘, 8⁄9, 1; the 4th-order
/// embedded estimate and the FSAL stage are not needed at a fixed step, so 6 evaluations).
pub fn dormand_prince_step<const N: usize, E>(
    q: &mut [f64; N],
    dq: &mut [f64; N],
    h: f64,
    mut acceleration: impl FnMut(&[f64; N], &[f64; N], &mut [f64; N]) -> Result<(), E>,
) -> Result<(), E> {
    let mut kv = [[0.0; N]; 6]; // stage velocities (derivative of q)
    let mut ka = [[0.0; N]; 6]; // stage accelerations
    for s in 0..6 {
        let mut qs = *q;
        let mut vs = *dq;
        for (j, a) in A[s].iter().enumerate().take(s) {
            for i in 0..N {
                qs[i] += h * a * kv[j][i];
                vs[i] += h * a * ka[j][i];
            }
        }
        kv[s] = vs;
        acceleration(&qs, &vs, &mut ka[s])?;
    }
    for i in 0..N {
        q[i] += h * (0..6).map(|s| B[s] * kv[s][i]).sum::<f64>();
        dq[i] += h * (0..6).map(|s| B[s] * ka[s][i]).sum::<f64>();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_has_fifth_order_error() {
        // q̈ = −q from (1, 0): exact q(t) = cos t. Halving h must cut the error ~32×.
        let error = |steps: usize| {
            let (mut q, mut dq) = ([1.0], [0.0]);
            let h = 1.0 / steps as f64;
            for _ in 0..steps {
                dormand_prince_step(&mut q, &mut dq, h, |q, _, a| {
                    a[0] = -q[0];
                    Ok::<(), ()>(())
                })
                .expect("infallible");
            }
            (q[0] - 1.0f64.cos()).abs()
        };
        let ratio = error(10) / error(20);
        assert!((28.0..36.0).contains(&ratio), "error ratio {ratio}");
    }

    /// The tableau itself: consistent nodes c_i = Σ_j a_ij = (0, ⅕, 3⁄10, ⅘, 8⁄9, 1) and
    /// all 17 order conditions of orders 1–5 (one per rooted tree of up to five nodes),
    /// each to rounding. A convergence test cannot see a small error in a high-order
    /// condition (its term is swamped by the method's own h⁵ error); this sees 1e-13.
    #[test]
    fn tableau_meets_every_order_condition_up_to_five() {
        let a = |i: usize, j: usize| if j < i { A[i][j] } else { 0.0 };
        let c: [f64; 6] = std::array::from_fn(|i| (0..6).map(|j| a(i, j)).sum());
        for (node, expected) in c.iter().zip([0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0]) {
            assert!((node - expected).abs() < 1e-14, "node {node} ≠ {expected}");
        }
        // (A v)_i and Σ_i b_i v_i for stage vectors v.
        let times_a = |v: [f64; 6]| -> [f64; 6] {
            std::array::from_fn(|i| (0..6).map(|j| a(i, j) * v[j]).sum())
        };
        let weighted = |v: [f64; 6]| -> f64 { (0..6).map(|i| B[i] * v[i]).sum() };
        let product =
            |u: [f64; 6], v: [f64; 6]| -> [f64; 6] { std::array::from_fn(|i| u[i] * v[i]) };
        let one = [1.0; 6];
        let c2 = product(c, c);
        let c3 = product(c2, c);
        let ac = times_a(c);
        let ac2 = times_a(c2);
        let aac = times_a(ac);
        let conditions: [(&str, f64, f64); 17] = [
            ("b·1", weighted(one), 1.0),
            ("b·c", weighted(c), 1.0 / 2.0),
            ("b·c²", weighted(c2), 1.0 / 3.0),
            ("b·Ac", weighted(ac), 1.0 / 6.0),
            ("b·c³", weighted(c3), 1.0 / 4.0),
            ("b·(c∘Ac)", weighted(product(c, ac)), 1.0 / 8.0),
            ("b·Ac²", weighted(ac2), 1.0 / 12.0),
            ("b·AAc", weighted(aac), 1.0 / 24.0),
            ("b·c⁴", weighted(product(c3, c)), 1.0 / 5.0),
            ("b·(c²∘Ac)", weighted(product(c2, ac)), 1.0 / 10.0),
            ("b·(Ac)²", weighted(product(ac, ac)), 1.0 / 20.0),
            ("b·(c∘Ac²)", weighted(product(c, ac2)), 1.0 / 15.0),
            ("b·(c∘AAc)", weighted(product(c, aac)), 1.0 / 30.0),
            ("b·Ac³", weighted(times_a(c3)), 1.0 / 20.0),
            ("b·A(c∘Ac)", weighted(times_a(product(c, ac))), 1.0 / 40.0),
            ("b·AAc²", weighted(times_a(ac2)), 1.0 / 60.0),
            ("b·AAAc", weighted(times_a(aac)), 1.0 / 120.0),
        ];
        for (name, value, expected) in conditions {
            assert!(
                (value - expected).abs() < 1e-13,
                "order condition {name} = {value:e}, not {expected:e}"
            );
        }
    }

    /// A linear problem checks only the order conditions of the stability polynomial; a
    /// coefficient error that leaves those intact is invisible to it. This nonlinear,
    /// velocity-coupled system (a damped double pendulum in the form q̈ = a(q, q̇), as
    /// the plant's dynamics are) checks the fifth order against a reference at h/64.
    #[test]
    fn nonlinear_coupled_system_has_fifth_order_error() {
        fn acceleration(q: &[f64; 2], dq: &[f64; 2], a: &mut [f64; 2]) -> Result<(), ()> {
            let coupling = (q[0] - q[1]).sin();
            a[0] = -9.81 * q[0].sin() - 0.5 * dq[1] * dq[1] * coupling - 0.1 * dq[0];
            a[1] = -9.81 * q[1].sin() + 0.5 * dq[0] * dq[0] * coupling - 0.1 * dq[1] * dq[0];
            Ok(())
        }
        let solve = |steps: usize| {
            let (mut q, mut dq) = ([1.2, -0.4], [0.0, 0.8]);
            let h = 1.0 / steps as f64;
            for _ in 0..steps {
                dormand_prince_step(&mut q, &mut dq, h, acceleration).expect("infallible");
            }
            [q[0], q[1], dq[0], dq[1]]
        };
        let reference = solve(80 * 64);
        let error = |steps: usize| {
            let x = solve(steps);
            x.iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(80), error(160));
        let ratio = coarse / fine;
        println!("Dormand–Prince, nonlinear system: error {coarse:.3e} at h = 1/80, {fine:.3e} at 1/160, ratio {ratio:.1}");
        assert!((24.0..40.0).contains(&ratio), "error ratio {ratio}");
    }
}
