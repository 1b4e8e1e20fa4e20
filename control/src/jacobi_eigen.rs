//! Cyclic Jacobi eigen-decomposition A = V diag(μ) Vᵀ of a small symmetric matrix of a
//! run-time size, in place and allocation-free (Golub and Van Loan, "Matrix
//! Computations", §8.5 "Jacobi methods"): each rotation zeroes one off-diagonal pair,
//! sweeps repeat until the off-diagonal mass is at round-off. It is accurate for the
//! small eigenvalues too (relative to ‖A‖), which is what damping direction by direction
//! needs; the hierarchy calls it only for levels that have (nearly) lost rank.

/// Largest number of sweeps (quadratic convergence: 5–8 suffice for m ≤ 30).
const MAX_SWEEPS: usize = 30;

/// Eigen-decompose the symmetric m × m matrix `a` (column-major, overwritten: its
/// diagonal ends up holding μ) into `vectors` (column-major, columns the eigenvectors)
/// and `values` (μ_i, unsorted). Only finite input is meaningful.
pub fn symmetric_eigen_in_place(a: &mut [f64], m: usize, vectors: &mut [f64], values: &mut [f64]) {
    for c in 0..m {
        for r in 0..m {
            vectors[c * m + r] = if r == c { 1.0 } else { 0.0 };
        }
    }
    let norm_squared: f64 = a[..m * m].iter().map(|v| v * v).sum();
    let tolerance = (f64::EPSILON * f64::EPSILON) * norm_squared;
    for _ in 0..MAX_SWEEPS {
        let mut off = 0.0;
        for q in 0..m {
            for p in 0..q {
                off += a[q * m + p] * a[q * m + p];
            }
        }
        if off <= tolerance || off == 0.0 {
            break;
        }
        for q in 1..m {
            for p in 0..q {
                let apq = a[q * m + p];
                if apq == 0.0 {
                    continue;
                }
                let app = a[p * m + p];
                let aqq = a[q * m + q];
                // tan of the rotation angle, the smaller root (stable).
                let theta = (aqq - app) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                // A ← Jᵀ A J on rows/columns p, q.
                for k in 0..m {
                    let akp = a[p * m + k];
                    let akq = a[q * m + k];
                    a[p * m + k] = c * akp - s * akq;
                    a[q * m + k] = s * akp + c * akq;
                }
                for k in 0..m {
                    let apk = a[k * m + p];
                    let aqk = a[k * m + q];
                    a[k * m + p] = c * apk - s * aqk;
                    a[k * m + q] = s * apk + c * aqk;
                }
                a[q * m + p] = 0.0;
                a[p * m + q] = 0.0;
                for k in 0..m {
                    let vkp = vectors[p * m + k];
                    let vkq = vectors[q * m + k];
                    vectors[p * m + k] = c * vkp - s * vkq;
                    vectors[q * m + k] = s * vkp + c * vkq;
                }
            }
        }
    }
    for i in 0..m {
        values[i] = a[i * m + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn decomposes_like_nalgebra_and_reconstructs() {
        for m in [1, 2, 5, 9] {
            let b = DMatrix::from_fn(m, m, |r, c| ((r * 7 + c * 3) as f64).sin());
            // Rank m − 1 for m > 1: one exactly zero eigenvalue.
            let mut b = b;
            if m > 1 {
                for r in 0..m {
                    b[(r, m - 1)] = b[(r, 0)] - 2.0 * b[(r, 1 % m)];
                }
            }
            let a = &b * b.transpose();
            let mut work = a.as_slice().to_vec();
            let mut vectors = vec![0.0; m * m];
            let mut values = vec![0.0; m];
            symmetric_eigen_in_place(&mut work, m, &mut vectors, &mut values);
            let v = DMatrix::from_column_slice(m, m, &vectors);
            let d = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&values));
            let reconstructed = &v * d * v.transpose();
            assert!((&reconstructed - &a).norm() <= 1e-13 * a.norm(), "m {m}");
            assert!((v.transpose() * &v - DMatrix::identity(m, m)).norm() < 1e-13);
            let mut ours = values.clone();
            ours.sort_by(f64::total_cmp);
            let mut reference: Vec<f64> = a
                .clone()
                .symmetric_eigen()
                .eigenvalues
                .iter()
                .copied()
                .collect();
            reference.sort_by(f64::total_cmp);
            for (x, y) in ours.iter().zip(&reference) {
                assert!((x - y).abs() <= 1e-13 * a.norm(), "m {m}: {x} vs {y}");
            }
        }
    }
}
