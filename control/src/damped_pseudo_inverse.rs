//! Damped (kinematic) pseudo-inverse J# = Jᵀ(JJᵀ + (I − S) + λ²I)⁻¹ (seed 004
//! "Numerical inverse kinematics", solution A: J⁻¹ ≈ Jᵀ(JJᵀ + λI)⁻¹; with λ = 0 it is
//! the Moore–Penrose inverse of seed 000 "Dynamics of Redundant Robots").
//!
//! J is the selected Jacobian S J; the I − S term keeps the Gram matrix invertible
//! without affecting the selected axes.

use nalgebra::{Matrix6, SMatrix};

use crate::cholesky::CholeskyFactor;

use crate::error::ControlError;

/// Cholesky factor of the damped Gram matrix JJᵀ + (I − S) + λ²I, from which J# is applied.
#[derive(Clone, Copy, Debug)]
pub struct DampedPseudoInverse {
    gram_cholesky: CholeskyFactor<6>,
}

impl DampedPseudoInverse {
    /// Factor G = J_s J_sᵀ + (I − S) + λ²I (given J_s J_sᵀ as `gram`).
    pub fn new(
        gram: &Matrix6<f64>,
        selection: &[f64; 6],
        damping_squared: f64,
    ) -> Result<Self, ControlError> {
        let mut damped = *gram;
        for (axis, &selected) in selection.iter().enumerate() {
            damped[(axis, axis)] += (1.0 - selected) + damping_squared;
        }
        CholeskyFactor::new(&damped)
            .map(|gram_cholesky| DampedPseudoInverse { gram_cholesky })
            .ok_or(ControlError::TaskInertiaSingular)
    }

    /// G⁻¹ y (the task-space half of J# y = Jᵀ G⁻¹ y).
    pub fn solve_gram(&self, y: &nalgebra::Vector6<f64>) -> nalgebra::Vector6<f64> {
        self.gram_cholesky.solve(y)
    }

    /// J# y = J_sᵀ G⁻¹ y.
    pub fn apply<const N: usize>(
        &self,
        selected_jacobian: &SMatrix<f64, 6, N>,
        y: &nalgebra::Vector6<f64>,
    ) -> nalgebra::SVector<f64, N> {
        selected_jacobian.transpose() * self.solve_gram(y)
    }
}
