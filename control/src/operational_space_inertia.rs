//! Operational-space inertia with damped least squares:
//! Λ = (J M⁻¹ Jᵀ + (I − S) + λ² I)⁻¹ (seed 001 "Redundant manipulators": Λ = (JM⁻¹Jᵀ)⁻¹,
//! defined for redundant arms when J has full row rank; seed 000 "Dynamics of Redundant
//! Robots": the mobility matrix M_C,R⁻¹ = JM⁻¹Jᵀ).
//!
//! J is the selected Jacobian S J (unselected rows zero); adding I − S makes the
//! unselected block the identity, so Λ stays invertible and decoupled from it. λ² is
//! the damping of [`crate::damped_least_squares`]; λ = 0 gives the exact Λ.

use nalgebra::{Matrix6, SMatrix, Vector6};

use crate::cholesky::CholeskyFactor;

use crate::error::ControlError;

/// M⁻¹Jᵀ (N×6) and the damped Λ (6×6, kept factored) for a selected Jacobian.
#[derive(Clone, Copy, Debug)]
pub struct OperationalSpaceInertia<const N: usize> {
    /// M⁻¹ J_sᵀ (the dynamically consistent inverse is J̄ = M⁻¹ J_sᵀ Λ).
    pub inverse_mass_jacobian_t: SMatrix<f64, N, 6>,
    /// Cholesky factor of Λ⁻¹ = J_s M⁻¹ J_sᵀ + (I − S) + λ² I.
    mobility_cholesky: CholeskyFactor<6>,
}

impl<const N: usize> OperationalSpaceInertia<N> {
    /// Λ and M⁻¹Jᵀ from the Cholesky factor of M, the selected J, S and λ² (equation above).
    pub fn compute(
        mass_cholesky: &CholeskyFactor<N>,
        selected_jacobian: &SMatrix<f64, 6, N>,
        selection: &[f64; 6],
        damping_squared: f64,
    ) -> Result<Self, ControlError> {
        let inverse_mass_jacobian_t = mass_cholesky.solve_columns(&selected_jacobian.transpose());
        let mut mobility: Matrix6<f64> = selected_jacobian * inverse_mass_jacobian_t;
        for (axis, &selected) in selection.iter().enumerate() {
            mobility[(axis, axis)] += (1.0 - selected) + damping_squared;
        }
        // Symmetrise against round-off before the Cholesky factorisation.
        let mobility = (mobility + mobility.transpose()) * 0.5;
        let mobility_cholesky =
            CholeskyFactor::new(&mobility).ok_or(ControlError::TaskInertiaSingular)?;
        Ok(OperationalSpaceInertia {
            inverse_mass_jacobian_t,
            mobility_cholesky,
        })
    }

    /// Λ y, by solving Λ⁻¹ x = y with the Cholesky factor (no explicit inverse).
    pub fn apply_lambda(&self, y: &Vector6<f64>) -> Vector6<f64> {
        self.mobility_cholesky.solve(y)
    }

    /// Λ as a matrix (for telemetry and tests; the control step uses `apply_lambda`).
    pub fn lambda(&self) -> Matrix6<f64> {
        self.mobility_cholesky.inverse()
    }
}
