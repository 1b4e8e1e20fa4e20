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

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{Matrix6, SymmetricEigen, Vector6};
use serde::{Deserialize, Serialize};

use crate::cholesky::CholeskyFactor;
use crate::error::ControlError;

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

/// G = J_s J_sᵀ + (I − S)·c with c = tr(J_s J_sᵀ) + 1 above every selected eigenvalue.
///
/// `gram` is J_s J_sᵀ (6×6, zero rows/columns at unselected axes) and `selection` the
/// diagonal of S (1 = axis controlled), so λ_min(G) = σ_min(J_s)².
#[inline(always)]
fn padded_gram(gram: &Matrix6<f64>, selection: &[f64; 6]) -> Matrix6<f64> {
    let mut padded = *gram;
    let padding = gram.trace().abs() + 1.0;
    for (axis, &selected) in selection.iter().enumerate() {
        if selected == 0.0 {
            padded[(axis, axis)] = padding;
        }
    }
    padded
}

/// G⁻¹x = Wᵀ(W x) for W = L⁻¹ (lower triangular, `w[row][col]`, G = L Lᵀ): two
/// triangular matrix–vector products, each row independent of the others.
#[inline(always)]
fn apply_inverse_gram(w: &[[f64; 6]; 6], x: &Vector6<f64>) -> Vector6<f64> {
    let mut whitened = [0.0; 6];
    for i in 0..6 {
        for k in 0..=i {
            whitened[i] += w[i][k] * x[k];
        }
    }
    let mut next = Vector6::<f64>::zeros();
    for i in 0..6 {
        for k in i..6 {
            next[i] += w[k][i] * whitened[k];
        }
    }
    next
}

/// Exact σ_min(J_s) = √λ_min(G) by a full symmetric eigen-decomposition (reference; ~3 µs).
pub fn smallest_singular_value(gram: &Matrix6<f64>, selection: &[f64; 6]) -> f64 {
    let eigen = SymmetricEigen::new(padded_gram(gram, selection));
    eigen.eigenvalues.min().max(0.0).sqrt()
}

/// σ_min(J_s) by inverse iteration on G, warm-started from the previous step's vector.
///
/// x ← G⁻¹x/‖G⁻¹x‖ (G⁻¹ from its Cholesky factor), σ̂² = xᵀGx. The Rayleigh quotient satisfies
/// σ̂ ≥ σ_min, with an error that shrinks as (λ₁/λ₂)^{2k}: near a singularity
/// (λ₁ ≪ λ₂, where the value matters for damping) one iteration is already exact to
/// round-off, and along a trajectory the warm start tracks the smallest direction;
/// where the two smallest eigenvalues nearly cross it lags by up to ~0.1 %.
/// Because σ̂ ≥ σ_min, a well-conditioned J is never damped by an estimation error.
///
/// Serialized (controller snapshots) as [`SingularValueTrackerRecord`]; reading one back
/// checks it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    into = "SingularValueTrackerRecord",
    try_from = "SingularValueTrackerRecord"
)]
pub struct SmallestSingularValueTracker {
    direction: Vector6<f64>,
    warm: bool,
}

impl Default for SmallestSingularValueTracker {
    fn default() -> Self {
        SmallestSingularValueTracker {
            direction: Vector6::repeat(1.0 / 6f64.sqrt()),
            warm: false,
        }
    }
}

impl SmallestSingularValueTracker {
    /// Inverse iterations per update once warm (the first update does more).
    pub const ITERATIONS: usize = 3;
    /// Inverse iterations of the first (cold) update.
    pub const COLD_ITERATIONS: usize = 12;

    /// Forget the tracked direction (after a reset).
    pub fn reset(&mut self) {
        *self = SmallestSingularValueTracker::default();
    }

    /// σ̂_min of the selected Jacobian from its Gram matrix J_s J_sᵀ (algorithm above).
    #[inline(always)]
    pub fn update(&mut self, gram: &Matrix6<f64>, selection: &[f64; 6]) -> f64 {
        let padded = padded_gram(gram, selection);
        let Some(cholesky) = CholeskyFactor::new(&padded) else {
            // Not positive definite: J_s has lost rank (σ_min = 0 to working precision).
            return 0.0;
        };
        let iterations = if self.warm {
            Self::ITERATIONS
        } else {
            Self::COLD_ITERATIONS
        };
        // W = L⁻¹ once (G⁻¹ = WᵀW), then each iteration is two triangular matrix–vector
        // products x ← Wᵀ(W x), whose rows are independent (not latency-bound substitutions).
        let w = cholesky.inverse_factor();
        let apply_inverse = |x: &Vector6<f64>| apply_inverse_gram(&w, x);
        // Scaling does not change the direction, so normalise once after all iterations
        // (G⁻ᵏx grows at most like σ_min^{-2k}); only if that over- or underflows, repeat
        // with a normalisation after every iteration.
        let mut unscaled = self.direction;
        for _ in 0..iterations {
            unscaled = apply_inverse(&unscaled);
        }
        let norm = unscaled.norm();
        let direction = if norm.is_finite() && norm > f64::MIN_POSITIVE {
            unscaled / norm
        } else {
            let mut direction = self.direction;
            for _ in 0..iterations {
                let next = apply_inverse(&direction);
                let norm = next.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    break;
                }
                direction = next / norm;
            }
            direction
        };
        self.direction = direction;
        self.warm = true;
        direction.dot(&(padded * direction)).max(0.0).sqrt()
    }
}

/// The serialized form of a [`SmallestSingularValueTracker`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SingularValueTrackerRecord {
    /// The warm-start direction, a unit vector.
    pub direction: [f64; 6],
    /// Whether the direction has been iterated (the next update does fewer iterations).
    pub warm: bool,
}

impl From<SmallestSingularValueTracker> for SingularValueTrackerRecord {
    fn from(tracker: SmallestSingularValueTracker) -> Self {
        SingularValueTrackerRecord {
            direction: tracker.direction.into(),
            warm: tracker.warm,
        }
    }
}

impl TryFrom<SingularValueTrackerRecord> for SmallestSingularValueTracker {
    type Error = ControlError;

    /// Refuses a non-finite direction or one off unit norm by more than 1e-9; a valid
    /// record is taken as is (bit for bit).
    fn try_from(record: SingularValueTrackerRecord) -> Result<Self, ControlError> {
        if record.direction.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteState("sigma_tracker.direction"));
        }
        let direction = Vector6::from(record.direction);
        if (direction.norm() - 1.0).abs() > 1e-9 {
            return Err(ControlError::InvalidState(
                "sigma_tracker.direction is not a unit vector",
            ));
        }
        Ok(SmallestSingularValueTracker {
            direction,
            warm: record.warm,
        })
    }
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
        let mut tracker = SmallestSingularValueTracker::default();
        assert!((tracker.update(&gram, &selection) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn tracker_follows_exact_value_along_a_path_and_never_underestimates() {
        let mut tracker = SmallestSingularValueTracker::default();
        let mut worst: f64 = 0.0;
        for step in 0..2000 {
            let s = step as f64 * 1e-3;
            // A smoothly rotating, shrinking-and-recovering 6×6 Gram matrix A Aᵀ.
            let a = Matrix6::from_fn(|r, c| {
                let base = if r == c { 1.0 + 0.3 * r as f64 } else { 0.0 };
                let shrink = if r == 2 {
                    (2.0 * s - 1.0).abs() + 1e-4
                } else {
                    1.0
                };
                (base + 0.2 * ((r * 7 + c * 3) as f64 + s * (1 + r) as f64).sin()) * shrink
            });
            let gram = a * a.transpose();
            let exact = smallest_singular_value(&gram, &[1.0; 6]);
            let tracked = tracker.update(&gram, &[1.0; 6]);
            // Both values carry an absolute eigenvalue round-off of ~ε‖G‖.
            let round_off = 1e-14 * gram.norm();
            assert!(
                tracked * tracked >= exact * exact - round_off,
                "step {step}: tracked {tracked:e} < exact {exact:e}"
            );
            worst = worst.max((tracked - exact) / exact);
        }
        // Where the two smallest eigenvalues nearly cross, inverse iteration converges
        // slowly; on this path that costs at most ~0.1 % (measured 0.09 %).
        println!("σ_min tracker: worst relative over-estimate along the path {worst:.2e}");
        assert!(worst < 2e-3, "worst relative over-estimate of σ {worst:e}");
    }
}
