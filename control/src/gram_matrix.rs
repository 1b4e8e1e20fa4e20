//! Symmetric Gram products of small fixed-size matrices, computing the lower triangle
//! once and mirroring it: half the multiplications of a general product, and the result
//! is exactly symmetric (no round-off asymmetry to clean up before a Cholesky factorisation).

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{Matrix6, SMatrix};

/// G = A Aᵀ, G_rc = Σ_k A_rk A_ck (the Jacobian Gram matrix J Jᵀ, seed 004 "Numerical inverse kinematics").
#[inline(always)]
pub fn row_gram<const N: usize>(a: &SMatrix<f64, 6, N>) -> Matrix6<f64> {
    let mut gram = Matrix6::zeros();
    for r in 0..6 {
        for c in 0..=r {
            let mut value = 0.0;
            for k in 0..N {
                value += a[(r, k)] * a[(c, k)];
            }
            gram[(r, c)] = value;
            gram[(c, r)] = value;
        }
    }
    gram
}

/// G = Yᵀ Y, G_rc = Σ_k Y_kr Y_kc (with Y = L⁻¹Jᵀ this is the mobility J M⁻¹ Jᵀ, seed 000
/// "Dynamics of Redundant Robots").
#[inline(always)]
pub fn column_gram<const N: usize>(y: &SMatrix<f64, N, 6>) -> Matrix6<f64> {
    let mut gram = Matrix6::zeros();
    for r in 0..6 {
        for c in 0..=r {
            let mut value = 0.0;
            for k in 0..N {
                value += y[(k, r)] * y[(k, c)];
            }
            gram[(r, c)] = value;
            gram[(c, r)] = value;
        }
    }
    gram
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grams_equal_the_general_products() {
        let a =
            SMatrix::<f64, 6, 7>::from_fn(|r, c| ((r * 7 + c * 3) as f64).sin() - 0.2 * c as f64);
        let expected = a * a.transpose();
        assert!((row_gram(&a) - expected).norm() <= 1e-14 * expected.norm());
        let y = a.transpose();
        assert!((column_gram(&y) - expected).norm() <= 1e-14 * expected.norm());
        assert_eq!(row_gram(&a), row_gram(&a).transpose());
    }
}
