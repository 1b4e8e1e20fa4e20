//! Finiteness checks of a step's inputs and model terms: one branch-free pass in the
//! common case, and the failing value's name only when a check fails.

use crate::error::ControlError;

/// Σ 0·v over `values`: exactly ±0 when every value is finite, NaN otherwise (0·∞ and
/// 0·NaN are NaN): one branch-free pass instead of a test per value.
#[inline(always)]
pub(crate) fn finite_residue(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |sum, v| sum + v * 0.0)
}

/// `Ok` when every value is finite, else the input error naming `name`.
#[inline(always)]
pub(crate) fn check_finite(values: &[f64], name: &'static str) -> Result<(), ControlError> {
    if finite_residue(values) == 0.0 {
        Ok(())
    } else {
        Err(ControlError::NonFiniteInput(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residue_is_zero_exactly_when_every_value_is_finite() {
        assert_eq!(
            finite_residue(&[1.0, -3.5e300, 0.0, -0.0, f64::MIN_POSITIVE]),
            0.0
        );
        assert_eq!(finite_residue(&[]), 0.0);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(finite_residue(&[1.0, bad, 2.0]).is_nan());
            assert_eq!(
                check_finite(&[0.5, bad], "q"),
                Err(ControlError::NonFiniteInput("q"))
            );
        }
        assert_eq!(check_finite(&[0.5, 1e308], "q"), Ok(()));
    }
}
