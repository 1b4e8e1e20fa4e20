//! Cholesky factorisation A = L Lᵀ of a small symmetric positive definite matrix with
//! forward/back substitution, for fixed sizes known at compile time.
//!
//! nalgebra's `Cholesky` does the same job but, being written for views of any size, it
//! costs ~4× more at 6×6 and 7×7 — which was most of the 1 µs control-step budget. This
//! is the textbook column algorithm L_jj = √(A_jj − Σ_k L_jk²),
//! L_ij = (A_ij − Σ_k L_ik L_jk)/L_jj (k < j), with loops the compiler fully unrolls.

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{SMatrix, SVector};

/// Lower-triangular factor L of A = L Lᵀ (stored row-major, `l[row][col]`, row ≥ col).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CholeskyFactor<const D: usize> {
    l: [[f64; D]; D],
    /// 1/L_jj, so the substitutions multiply instead of divide.
    inverse_diagonal: [f64; D],
}

impl<const D: usize> CholeskyFactor<D> {
    /// Factor A = L Lᵀ (only the lower triangle of A is read); None unless A is positive definite.
    #[inline]
    pub fn new(a: &SMatrix<f64, D, D>) -> Option<Self> {
        let mut l = [[0.0; D]; D];
        let mut inverse_diagonal = [0.0; D];
        for j in 0..D {
            let mut diagonal = a[(j, j)];
            for k in 0..j {
                diagonal -= l[j][k] * l[j][k];
            }
            // Rejects zero, negative and NaN pivots.
            if diagonal.is_nan() || diagonal <= 0.0 || diagonal.is_infinite() {
                return None;
            }
            let pivot = diagonal.sqrt();
            l[j][j] = pivot;
            let inverse = 1.0 / pivot;
            inverse_diagonal[j] = inverse;
            for i in (j + 1)..D {
                let mut value = a[(i, j)];
                for k in 0..j {
                    value -= l[i][k] * l[j][k];
                }
                l[i][j] = value * inverse;
            }
        }
        Some(CholeskyFactor {
            l,
            inverse_diagonal,
        })
    }

    /// x = A⁻¹ b by L y = b (forward) then Lᵀ x = y (backward substitution).
    #[inline]
    pub fn solve(&self, b: &SVector<f64, D>) -> SVector<f64, D> {
        let mut x = [0.0; D];
        for i in 0..D {
            let mut value = b[i];
            for k in 0..i {
                value -= self.l[i][k] * x[k];
            }
            x[i] = value * self.inverse_diagonal[i];
        }
        for i in (0..D).rev() {
            let mut value = x[i];
            for k in (i + 1)..D {
                value -= self.l[k][i] * x[k];
            }
            x[i] = value * self.inverse_diagonal[i];
        }
        SVector::from(x)
    }

    /// Y = L⁻¹ B by forward substitution for C right-hand sides at once (the columns are
    /// independent, so the inner loop over them keeps it from being latency-bound).
    #[inline]
    pub fn forward_columns<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        let mut y = [[0.0; C]; D];
        for i in 0..D {
            let mut row = [0.0; C];
            for c in 0..C {
                row[c] = b[(i, c)];
            }
            for k in 0..i {
                let factor = self.l[i][k];
                for c in 0..C {
                    row[c] -= factor * y[k][c];
                }
            }
            for c in 0..C {
                y[i][c] = row[c] * self.inverse_diagonal[i];
            }
        }
        SMatrix::<f64, D, C>::from_fn(|r, c| y[r][c])
    }

    /// X = L⁻ᵀ Y by backward substitution for C right-hand sides at once.
    #[inline]
    pub fn backward_columns<const C: usize>(&self, y: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        let mut x = [[0.0; C]; D];
        for i in (0..D).rev() {
            let mut row = [0.0; C];
            for c in 0..C {
                row[c] = y[(i, c)];
            }
            for k in (i + 1)..D {
                let factor = self.l[k][i];
                for c in 0..C {
                    row[c] -= factor * x[k][c];
                }
            }
            for c in 0..C {
                x[i][c] = row[c] * self.inverse_diagonal[i];
            }
        }
        SMatrix::<f64, D, C>::from_fn(|r, c| x[r][c])
    }

    /// X = A⁻¹ B = L⁻ᵀ(L⁻¹B) for C right-hand sides at once.
    #[inline]
    pub fn solve_columns<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        self.backward_columns(&self.forward_columns(b))
    }

    /// W = L⁻¹ (lower triangular): W_ii = 1/L_ii, W_ij = −(Σ_{j≤k<i} L_ik W_kj)/L_ii.
    #[inline]
    pub fn inverse_factor(&self) -> [[f64; D]; D] {
        let mut w = [[0.0; D]; D];
        for i in 0..D {
            w[i][i] = self.inverse_diagonal[i];
            for j in 0..i {
                let mut value = 0.0;
                for k in j..i {
                    value -= self.l[i][k] * w[k][j];
                }
                w[i][j] = value * self.inverse_diagonal[i];
            }
        }
        w
    }

    /// A⁻¹ (for telemetry and tests; prefer `solve`).
    pub fn inverse(&self) -> SMatrix<f64, D, D> {
        self.solve_columns(&SMatrix::<f64, D, D>::identity())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};

    fn spd() -> Matrix6<f64> {
        let a = Matrix6::from_fn(|r, c| {
            ((r * 5 + c * 3) as f64).sin() + if r == c { 2.0 } else { 0.0 }
        });
        a * a.transpose()
    }

    #[test]
    fn solves_like_nalgebra_cholesky() {
        let a = spd();
        let b = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 0.25);
        let ours = CholeskyFactor::new(&a).expect("SPD").solve(&b);
        let reference = a.cholesky().expect("SPD").solve(&b);
        assert!((ours - reference).norm() <= 1e-12 * reference.norm());
        assert!((a * ours - b).norm() <= 1e-12 * b.norm());
        let rhs = nalgebra::SMatrix::<f64, 6, 3>::from_fn(|r, c| (r as f64 - 2.0 * c as f64).cos());
        let many = CholeskyFactor::new(&a).expect("SPD").solve_columns(&rhs);
        assert!((a * many - rhs).norm() <= 1e-12 * rhs.norm());
        let factor = CholeskyFactor::new(&a).expect("SPD");
        let whitened = factor.forward_columns(&rhs);
        let reference_l = a.cholesky().expect("SPD").l();
        assert!((reference_l * whitened - rhs).norm() <= 1e-12 * rhs.norm());
        let w = Matrix6::from_fn(|r, c| factor.inverse_factor()[r][c]);
        assert!((w * reference_l - Matrix6::identity()).norm() < 1e-12);
        assert!((w.transpose() * w - a.try_inverse().expect("regular")).norm() < 1e-10);
        let inverse = CholeskyFactor::new(&a).expect("SPD").inverse();
        assert!((a * inverse - Matrix6::identity()).norm() < 1e-12);
    }

    #[test]
    fn rejects_indefinite_and_nan_matrices() {
        let mut a = spd();
        a[(3, 3)] = -1.0;
        assert!(CholeskyFactor::new(&a).is_none());
        let mut a = spd();
        a[(2, 0)] = f64::NAN;
        assert!(CholeskyFactor::new(&a).is_none());
        assert!(CholeskyFactor::new(&Matrix6::zeros()).is_none());
    }
}
