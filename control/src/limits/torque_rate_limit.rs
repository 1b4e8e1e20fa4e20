//! Torque-rate limit given per second: |τᵢ(k) − τᵢ(k−1)| ≤ τ̇_max,i · Δt.

/// Limit each change from `previous` to τ̇_max,i·dt in place; true when any was limited.
///
/// The limit is a rate [N·m/s], so the allowed change scales with the step `dt` and the
/// behaviour does not depend on the controller's sampling period.
#[inline(always)]
pub fn limit_torque_rate<const N: usize>(
    tau: &mut [f64; N],
    previous: &[f64; N],
    tau_rate_max: &[f64; N],
    dt: f64,
) -> bool {
    let mut limited = false;
    for ((value, &last), &rate) in tau.iter_mut().zip(previous).zip(tau_rate_max) {
        let max_change = rate * dt;
        let change = *value - last;
        if change.abs() > max_change {
            *value = last + change.clamp(-max_change, max_change);
            limited = true;
        }
    }
    limited
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn change_scales_with_time_step() {
        let previous = [0.0, 0.0];
        let mut fast = [10.0, -10.0];
        assert!(limit_torque_rate(
            &mut fast,
            &previous,
            &[100.0, 100.0],
            1e-3
        ));
        assert_eq!(fast, [0.1, -0.1]);
        let mut slow = [10.0, -10.0];
        assert!(limit_torque_rate(
            &mut slow,
            &previous,
            &[100.0, 100.0],
            1e-2
        ));
        assert_eq!(slow, [1.0, -1.0]);
        let mut unlimited = [10.0, -10.0];
        assert!(!limit_torque_rate(
            &mut unlimited,
            &previous,
            &[f64::INFINITY; 2],
            1e-3
        ));
    }
}
