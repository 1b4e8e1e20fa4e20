//! Forward dynamics q̈ = M(q)⁻¹(τ − c(q, q̇) − g(q)) by the sparse LᵀDL factorisation of
//! the mass matrix that follows the tree (Featherstone, RBDA §6.5 "LTDL"): the factor
//! has the sparsity of M itself, so branches never couple and nothing fills in.

use super::chain_model::Configuration;
use super::crba::mass_matrix;
use super::rnea::newton_euler;
use super::{check_length, AlgorithmError};
use crate::Scalar;

/// q̈ = FD(q, q̇, τ): M from CRBA, the bias c + g = RNEA(q, q̇, 0, g), then
/// [`solve_mass_matrix`].
pub fn forward_dynamics<S: Scalar>(
    config: &Configuration<'_, S>,
    dq: &[S],
    tau: &[S],
    gravity: [f64; 3],
) -> Result<Vec<S>, AlgorithmError> {
    check_length("dq", dq, config.dof())?;
    check_length("tau", tau, config.dof())?;
    let zeros = vec![S::zero(); config.dof()];
    let bias = newton_euler(config, dq, &zeros, gravity);
    let rhs: Vec<S> = tau.iter().zip(&bias).map(|(&t, &b)| t - b).collect();
    let parents: Vec<Option<usize>> = config.joints().map(|(j, _)| j.parent).collect();
    Ok(solve_mass_matrix(&parents, mass_matrix(config), rhs))
}

/// Solves M x = b for M (`m[col][row]`, symmetric positive definite, with the sparsity
/// of the tree `parents`) by M = LᵀDL, L unit lower triangular with L_ki ≠ 0 only for
/// ancestors i of k. Factorisation, for k = n−1 … 0 and each ancestor i of k:
/// a = M_ki / D_k, M_ij −= a M_kj for every ancestor-or-self j of i, L_ki = a.
/// Solve: Lᵀ: for k = n−1 … 0, b_i −= L_ki b_k over the ancestors i; D: b_k /= D_k;
/// L: for k = 0 … n−1, b_k −= L_ki b_i over the ancestors i.
pub fn solve_mass_matrix<S: Scalar>(
    parents: &[Option<usize>],
    mut m: Vec<Vec<S>>,
    mut b: Vec<S>,
) -> Vec<S> {
    let n = b.len();
    let parent = |i: usize| parents.get(i).copied().flatten();
    // The entries M[row][col] with col an ancestor of row are read as m[col][row].
    let mut inverse_diagonal = vec![S::zero(); n];
    for k in (0..n).rev() {
        S::section(|| format!("FD: LᵀDL factorisation of M, row {k}"));
        let inverse = S::constant(1.0) / m[k][k];
        inverse_diagonal[k] = inverse;
        let mut ancestor = parent(k);
        while let Some(i) = ancestor {
            let a = m[i][k] * inverse;
            let mut j = Some(i);
            while let Some(jj) = j {
                m[jj][i] = m[jj][i] - a * m[jj][k];
                j = parent(jj);
            }
            m[i][k] = a;
            ancestor = parent(i);
        }
    }
    S::section(|| "FD: solve Lᵀ y = τ − c − g, D z = y, L q̈ = z".to_owned());
    for k in (0..n).rev() {
        let mut ancestor = parent(k);
        while let Some(i) = ancestor {
            b[i] = b[i] - m[i][k] * b[k];
            ancestor = parent(i);
        }
    }
    for (value, &inverse) in b.iter_mut().zip(&inverse_diagonal) {
        *value = *value * inverse;
    }
    for k in 0..n {
        let mut ancestor = parent(k);
        while let Some(i) = ancestor {
            b[k] = b[k] - m[i][k] * b[i];
            ancestor = parent(i);
        }
    }
    b
}
