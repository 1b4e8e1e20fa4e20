//! The Dormand–Prince 5(4) Runge–Kutta method (Dormand & Prince 1980) at a fixed step: the
//! plant's integrator. Against classical RK4 on arm7's free motion it conserves energy
//! 8× better at 1 ms (4.0e-10 J drift over 0.5 s) than RK4 at 0.25 ms (3.2e-9 J), with
//! 6 instead of 16 model evaluations per millisecond (docs/benchmarks.md).

/// One step of the 5th-order Dormand–Prince solution for the second-order system
/// q̈ = a(q, q̇) over `h` (Butcher tableau of DOPRI5(4), nodes 0, ⅕, 3⁄10, ⅘, 8⁄9, 1; the 4th-order
/// embedded estimate and the FSAL stage are not needed at a fixed step, so 6 evaluations).
pub fn dormand_prince_step<const N: usize, E>(
    q: &mut [f64; N],
    dq: &mut [f64; N],
    h: f64,
    mut acceleration: impl FnMut(&[f64; N], &[f64; N], &mut [f64; N]) -> Result<(), E>,
) -> Result<(), E> {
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
    const B: [f64; 6] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ];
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
}
