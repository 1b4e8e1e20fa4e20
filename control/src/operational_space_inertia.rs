//! Operational-space inertia with damped least squares:
//! Λ = (J M⁻¹ Jᵀ + (I − S) + λ² I)⁻¹ (seed 001 "Redundant manipulators": Λ = (JM⁻¹Jᵀ)⁻¹,
//! defined for redundant arms when J has full row rank; seed 000 "Dynamics of Redundant
//! Robots": the mobility matrix M_C,R⁻¹ = JM⁻¹Jᵀ).
//!
//! J is the selected Jacobian S J (unselected rows zero); adding I − S makes the
//! unselected block the identity, so Λ stays invertible and decoupled from it. λ² is
//! the damping of [`crate::damped_least_squares`]; λ = 0 gives the exact Λ.

use nalgebra::{Matrix6, SMatrix, SVector, Vector6};

use crate::cholesky::CholeskyFactor;
use crate::gram_matrix::column_gram;

use crate::error::ControlError;

/// Y = L⁻¹J_sᵀ (N×6, with M = LLᵀ), the factor of M and the damped Λ (6×6, kept factored).
#[derive(Clone, Copy, Debug)]
pub struct OperationalSpaceInertia<'m, const N: usize> {
    /// Cholesky factor L of the mass matrix M = LLᵀ (borrowed: no copy per step).
    mass_cholesky: &'m CholeskyFactor<N>,
    /// Y = L⁻¹ J_sᵀ, so J_s M⁻¹ x = Yᵀ(L⁻¹x) and J_s M⁻¹ J_sᵀ = YᵀY.
    whitened_jacobian_t: SMatrix<f64, N, 6>,
    /// Cholesky factor of Λ⁻¹ = J_s M⁻¹ J_sᵀ + (I − S) + λ² I.
    mobility_cholesky: CholeskyFactor<6>,
}

impl<'m, const N: usize> OperationalSpaceInertia<'m, N> {
    /// Λ and L⁻¹Jᵀ from the Cholesky factor of M, the selected J, S and λ² (equation above).
    #[inline(always)]
    pub fn compute(
        mass_cholesky: &'m CholeskyFactor<N>,
        selected_jacobian: &SMatrix<f64, 6, N>,
        selection: &[f64; 6],
        damping_squared: f64,
    ) -> Result<Self, ControlError> {
        // With M = L Lᵀ and Y = L⁻¹J_sᵀ: J_s M⁻¹ J_sᵀ = YᵀY (exactly symmetric, half the
        // products, one forward substitution and no backward one).
        let whitened_jacobian_t = mass_cholesky.forward_columns(&selected_jacobian.transpose());
        let mut mobility: Matrix6<f64> = column_gram(&whitened_jacobian_t);
        for (axis, &selected) in selection.iter().enumerate() {
            mobility[(axis, axis)] += (1.0 - selected) + damping_squared;
        }
        let mobility_cholesky =
            CholeskyFactor::new(&mobility).ok_or(ControlError::TaskInertiaSingular)?;
        Ok(OperationalSpaceInertia {
            mass_cholesky,
            whitened_jacobian_t,
            mobility_cholesky,
        })
    }

    /// J_s M⁻¹ x = Yᵀ(L⁻¹x): the task acceleration caused by the joint torque x.
    #[inline]
    pub fn task_mobility(&self, x: &SVector<f64, N>) -> Vector6<f64> {
        let whitened = self.mass_cholesky.forward_columns(x);
        self.whitened_jacobian_t.transpose() * whitened
    }

    /// J_s M⁻¹ X = Yᵀ(L⁻¹X) for C joint torques at once: one forward substitution through
    /// the shared factor of M for all of them (each column as [`Self::task_mobility`]).
    #[inline(always)]
    pub fn task_mobility_columns<const C: usize>(
        &self,
        x: &SMatrix<f64, N, C>,
    ) -> SMatrix<f64, 6, C> {
        let whitened = self.mass_cholesky.forward_columns(x);
        self.whitened_jacobian_t.transpose() * whitened
    }

    /// Λ Y for C task vectors at once (each column as [`Self::apply_lambda`]).
    #[inline]
    pub fn apply_lambda_columns<const C: usize>(
        &self,
        y: &SMatrix<f64, 6, C>,
    ) -> SMatrix<f64, 6, C> {
        self.mobility_cholesky.solve_many(y)
    }

    /// M⁻¹J_sᵀ = L⁻ᵀY (for telemetry and tests; the control step uses `task_mobility`).
    pub fn inverse_mass_jacobian_t(&self) -> SMatrix<f64, N, 6> {
        self.mass_cholesky
            .backward_columns(&self.whitened_jacobian_t)
    }

    /// Λ y, by solving Λ⁻¹ x = y with the Cholesky factor (no explicit inverse).
    #[inline]
    pub fn apply_lambda(&self, y: &Vector6<f64>) -> Vector6<f64> {
        self.mobility_cholesky.solve(y)
    }

    /// Λ as a matrix (for telemetry and tests; the control step uses `apply_lambda`).
    pub fn lambda(&self) -> Matrix6<f64> {
        self.mobility_cholesky.inverse()
    }
}
