//! Classical fourth-order Runge–Kutta step for the second-order system q̈ = a(q, q̇).

use fmu::ModelError;

/// One RK4 step of x = (q, q̇), ẋ = (q̇, a(q, q̇)) over `h` (Butcher tableau 0, ½, ½, 1;
/// weights ⅙, ⅓, ⅓, ⅙); `acceleration(q, q̇, q̈)` evaluates the dynamics.
pub fn rk4_step<const N: usize>(
    q: &mut [f64; N],
    dq: &mut [f64; N],
    h: f64,
    mut acceleration: impl FnMut(&[f64; N], &[f64; N], &mut [f64; N]) -> Result<(), ModelError>,
) -> Result<(), ModelError> {
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let (mut q_stage, mut dq_stage) = ([0.0; N], [0.0; N]);
    acceleration(q, dq, &mut k1)?;
    for i in 0..N {
        q_stage[i] = q[i] + 0.5 * h * dq[i];
        dq_stage[i] = dq[i] + 0.5 * h * k1[i];
    }
    let v2 = dq_stage;
    acceleration(&q_stage, &v2, &mut k2)?;
    for i in 0..N {
        q_stage[i] = q[i] + 0.5 * h * v2[i];
        dq_stage[i] = dq[i] + 0.5 * h * k2[i];
    }
    let v3 = dq_stage;
    acceleration(&q_stage, &v3, &mut k3)?;
    for i in 0..N {
        q_stage[i] = q[i] + h * v3[i];
        dq_stage[i] = dq[i] + h * k3[i];
    }
    let v4 = dq_stage;
    acceleration(&q_stage, &v4, &mut k4)?;
    for i in 0..N {
        q[i] += h / 6.0 * (dq[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        dq[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_has_fourth_order_error() {
        // q̈ = −q from (1, 0): exact q(t) = cos t. Halving h must cut the error ~16×.
        let error = |steps: usize| {
            let (mut q, mut dq) = ([1.0], [0.0]);
            let h = 1.0 / steps as f64;
            for _ in 0..steps {
                rk4_step(&mut q, &mut dq, h, |q, _, a| {
                    a[0] = -q[0];
                    Ok(())
                })
                .unwrap();
            }
            (q[0] - 1.0f64.cos()).abs()
        };
        let ratio = error(20) / error(40);
        assert!((14.0..18.0).contains(&ratio), "error ratio {ratio}");
    }
}
