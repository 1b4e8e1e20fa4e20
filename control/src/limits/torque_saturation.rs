//! Joint torque saturation, τᵢ ← clamp(τᵢ, −τ_max,i, τ_max,i).

/// Clamp each torque to ±τ_max,i in place; returns true when any component was clipped.
#[inline(always)]
pub fn saturate_torque<const N: usize>(tau: &mut [f64; N], tau_max: &[f64; N]) -> bool {
    let mut saturated = false;
    for (value, &limit) in tau.iter_mut().zip(tau_max) {
        if value.abs() > limit {
            *value = value.clamp(-limit, limit);
            saturated = true;
        }
    }
    saturated
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_only_the_violating_joint() {
        let mut tau = [3.0, -12.0, 1.0];
        assert!(saturate_torque(&mut tau, &[5.0, 10.0, f64::INFINITY]));
        assert_eq!(tau, [3.0, -10.0, 1.0]);
        assert!(!saturate_torque(&mut tau, &[5.0, 10.0, 1.0]));
    }
}
