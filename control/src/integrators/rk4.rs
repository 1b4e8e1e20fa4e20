//! Classical fourth-order Runge–Kutta step for the second-order system q̈ = a(t, q, q̇).

/// One RK4 step of x = (q, q̇), ẋ = (q̇, a(t, q, q̇)) from `t` over `h` (Butcher tableau
/// 0, ½, ½, 1; weights ⅙, ⅓, ⅓, ⅙); `acceleration(t, q, q̇, q̈)` evaluates the dynamics at
/// each stage's time (t, t + h/2, t + h/2, t + h).
pub fn rk4_step_in_time<const N: usize, E>(
    t: f64,
    q: &mut [f64; N],
    dq: &mut [f64; N],
    h: f64,
    mut acceleration: impl FnMut(f64, &[f64; N], &[f64; N], &mut [f64; N]) -> Result<(), E>,
) -> Result<(), E> {
    let (mut k1, mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let (mut q_stage, mut dq_stage) = ([0.0; N], [0.0; N]);
    acceleration(t, q, dq, &mut k1)?;
    for i in 0..N {
        q_stage[i] = q[i] + 0.5 * h * dq[i];
        dq_stage[i] = dq[i] + 0.5 * h * k1[i];
    }
    let v2 = dq_stage;
    acceleration(t + 0.5 * h, &q_stage, &v2, &mut k2)?;
    for i in 0..N {
        q_stage[i] = q[i] + 0.5 * h * v2[i];
        dq_stage[i] = dq[i] + 0.5 * h * k2[i];
    }
    let v3 = dq_stage;
    acceleration(t + 0.5 * h, &q_stage, &v3, &mut k3)?;
    for i in 0..N {
        q_stage[i] = q[i] + h * v3[i];
        dq_stage[i] = dq[i] + h * k3[i];
    }
    let v4 = dq_stage;
    acceleration(t + h, &q_stage, &v4, &mut k4)?;
    for i in 0..N {
        q[i] += h / 6.0 * (dq[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        dq[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

/// [`rk4_step_in_time`] for an autonomous system q̈ = a(q, q̇).
pub fn rk4_step<const N: usize, E>(
    q: &mut [f64; N],
    dq: &mut [f64; N],
    h: f64,
    mut acceleration: impl FnMut(&[f64; N], &[f64; N], &mut [f64; N]) -> Result<(), E>,
) -> Result<(), E> {
    rk4_step_in_time(0.0, q, dq, h, |_, q, dq, ddq| acceleration(q, dq, ddq))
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
                    Ok::<(), ()>(())
                })
                .expect("infallible");
            }
            (q[0] - 1.0f64.cos()).abs()
        };
        let ratio = error(20) / error(40);
        assert!((14.0..18.0).contains(&ratio), "error ratio {ratio}");
    }

    #[test]
    fn forced_motion_sees_each_stage_time() {
        // q̈ = t from rest: q(1) = 1/6 exactly (RK4 integrates cubics in t exactly).
        let (mut q, mut dq) = ([0.0], [0.0]);
        for step in 0..10 {
            rk4_step_in_time(step as f64 * 0.1, &mut q, &mut dq, 0.1, |t, _, _, a| {
                a[0] = t;
                Ok::<(), ()>(())
            })
            .expect("infallible");
        }
        assert!((q[0] - 1.0 / 6.0).abs() < 1e-15, "q(1) = {}", q[0]);
        assert!((dq[0] - 0.5).abs() < 1e-15, "dq(1) = {}", dq[0]);
    }
}
