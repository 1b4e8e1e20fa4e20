//! Singularity robustness: the smallest singular value of the task Jacobian and the
//! smooth damping schedule of damped least squares (DLS).
//!
//! Seed 004 ("Numerical inverse kinematics", problem A) replaces J⁻¹ by the damped
//! pseudo-inverse Jᵀ(JJᵀ + λI)⁻¹; seed 001 ("Remarks on Cartesian space inverse
//! dynamics") asks for the same singularity robustness inside Λ. Here the damping
//! λ² is not constant but scheduled on the smallest singular value σ_min of J:
//!
//! λ²(σ) = λ_max² (1 − (σ/ε)²)²  for σ < ε,   λ²(σ) = 0  for σ ≥ ε,
//!
//! which is continuous with a continuous derivative at σ = ε (no switching jump), is
//! λ_max² at σ = 0, and is exactly zero when well conditioned, so the damped law is
//! then bit-for-bit the undamped one.

use nalgebra::{Matrix6, SymmetricEigen};

/// λ² = λ_max²(1 − (σ/ε)²)² below the threshold ε, 0 above (the DLS schedule above).
pub fn damping_squared(sigma_min: f64, sigma_threshold: f64, lambda_max: f64) -> f64 {
    // NaN σ_min or threshold: no damping decision possible, treat as well conditioned.
    if sigma_min.is_nan() || sigma_min >= sigma_threshold || sigma_threshold <= 0.0 {
        return 0.0;
    }
    let ratio = (sigma_min / sigma_threshold).max(0.0);
    let gap = 1.0 - ratio * ratio;
    lambda_max * lambda_max * gap * gap
}

/// σ_min of the selected rows of J from the eigenvalues of G = J_s J_sᵀ + (I − S)·c.
///
/// `gram` is J_s J_sᵀ (6×6, zero rows/columns at unselected axes) and `selection` the
/// diagonal of S (1 = axis controlled). Unselected axes get the eigenvalue c, chosen
/// above every selected eigenvalue, so the minimum is that of the selected block.
pub fn smallest_singular_value(gram: &Matrix6<f64>, selection: &[f64; 6]) -> f64 {
    let mut padded = *gram;
    let padding = gram.trace().abs() + 1.0;
    for (axis, &selected) in selection.iter().enumerate() {
        if selected == 0.0 {
            padded[(axis, axis)] = padding;
        }
    }
    let eigen = SymmetricEigen::new(padded);
    eigen.eigenvalues.min().max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damping_is_zero_above_threshold_and_continuous_at_it() {
        assert_eq!(damping_squared(0.2, 0.1, 0.5), 0.0);
        assert_eq!(damping_squared(0.1, 0.1, 0.5), 0.0);
        assert!(damping_squared(0.1 - 1e-9, 0.1, 0.5) < 1e-15);
        assert!((damping_squared(0.0, 0.1, 0.5) - 0.25).abs() < 1e-15);
        // Monotonically decreasing in σ on [0, ε].
        let mut previous = f64::INFINITY;
        for step in 0..=100 {
            let value = damping_squared(step as f64 * 1e-3, 0.1, 0.5);
            assert!(value <= previous);
            previous = value;
        }
    }

    #[test]
    fn smallest_singular_value_of_selected_rows() {
        // J = diag(3, 2, 0.5, 7, 1, 4) (as 6×6); selecting axes 0..3 gives σ_min = 0.5.
        let diag = [3.0, 2.0, 0.5, 7.0, 1.0, 4.0];
        let mut gram = Matrix6::zeros();
        let selection = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        for axis in 0..6 {
            gram[(axis, axis)] = diag[axis] * diag[axis] * selection[axis];
        }
        assert!((smallest_singular_value(&gram, &selection) - 0.5).abs() < 1e-12);
        let mut full = Matrix6::zeros();
        for axis in 0..6 {
            full[(axis, axis)] = diag[axis] * diag[axis];
        }
        assert!((smallest_singular_value(&full, &[1.0; 6]) - 0.5).abs() < 1e-12);
    }
}
