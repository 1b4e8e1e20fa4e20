//! Finiteness checks of a step's inputs and model terms: one branch-free pass in the
//! common case, and the failing value's name only when a check fails.

use crate::error::ControlError;

/// Σ 0·v over `values`: exactly ±0 when every value is finite, NaN otherwise (0·∞ and
/// 0·NaN are NaN): one branch-free pass instead of a test per value.
///
/// The sum runs in eight independent lanes (the answer does not depend on the order):
/// one chain of additions over a tree's ~500 terms would be ~500 additions, each waiting
/// for the one before.
#[inline(always)]
pub(crate) fn finite_residue(values: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 8];
    let mut chunks = values.chunks_exact(8);
    for chunk in &mut chunks {
        for (lane, value) in lanes.iter_mut().zip(chunk) {
            *lane += value * 0.0;
        }
    }
    let tail = chunks
        .remainder()
        .iter()
        .fold(0.0, |sum, value| sum + value * 0.0);
    lanes.iter().fold(tail, |sum, lane| sum + lane)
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
            // Every position of a longer slice: in each of the eight lanes and the tail.
            for len in [8, 9, 16, 23] {
                for at in 0..len {
                    let mut values = vec![0.25; len];
                    values[at] = bad;
                    assert!(finite_residue(&values).is_nan(), "len {len}, at {at}");
                }
                assert_eq!(finite_residue(&vec![-7.0; len]), 0.0);
            }
            assert_eq!(
                check_finite(&[0.5, bad], "q"),
                Err(ControlError::NonFiniteInput("q"))
            );
        }
        assert_eq!(check_finite(&[0.5, 1e308], "q"), Ok(()));
    }
}
