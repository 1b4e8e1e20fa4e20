//! Cholesky factorisation A = L Lᵀ of a small symmetric positive definite matrix with
//! forward/back substitution, for fixed sizes known at compile time.
//!
//! nalgebra's `Cholesky` does the same job but, being written for views of any size, it
//! costs ~4× more at 6×6 and 7×7 — which was most of the 1 µs control-step budget. The
//! factor is computed square-root free, A = U E Uᵀ with U unit lower triangular and E
//! diagonal (LDLᵀ): e_j = A_jj − Σ_k U_jk² e_k, U_ij = (A_ij − Σ_k U_ik U_jk e_k)/e_j
//! (k < j), so the chain from one column to the next holds a division but no square root;
//! L = U E^{1/2} is applied through U and the independently computed e_j^{-1/2}.

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{SMatrix, SVector};

/// Factor A = L Lᵀ kept as A = U E Uᵀ (U unit lower triangular, row-major `u[row][col]`,
/// row > col; E diagonal), so L = U E^{1/2}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CholeskyFactor<const D: usize> {
    u: [[f64; D]; D],
    /// 1/e_j (A⁻¹ = U⁻ᵀ E⁻¹ U⁻¹: the substitutions multiply instead of divide).
    inverse_pivot: [f64; D],
    /// e_j^{-1/2} = 1/L_jj.
    inverse_diagonal: [f64; D],
    /// First column of row i inside A's envelope (0 for a dense factor): U_ik = 0 for
    /// k < envelope_start[i], which the tree-aware substitutions skip.
    envelope_start: [usize; D],
    /// One past the last row k with envelope_start[k] ≤ j: U_kj = 0 for k ≥ column_end[j].
    column_end: [usize; D],
}

impl<const D: usize> CholeskyFactor<D> {
    /// Factor A = U E Uᵀ (only the lower triangle of A is read); None unless A is positive definite.
    // Always inlined: called with three fixed sizes per step, and inlining lets the
    // compiler unroll it for each (measured −8 % per control step).
    #[inline(always)]
    pub fn new(a: &SMatrix<f64, D, D>) -> Option<Self> {
        Self::factor_dense(|i, j| a[(i, j)])
    }

    /// [`Self::new`] of the matrix whose column j is `columns[j]` (the generated mass
    /// matrix's layout): the same arithmetic, with the dense factor's fixed-length loops
    /// (a serial chain's envelope is the whole lower triangle).
    #[inline(always)]
    pub fn from_columns(columns: &[[f64; D]; D]) -> Option<Self> {
        Self::factor_dense(|i, j| columns[j][i])
    }

    #[inline(always)]
    fn factor_dense(a: impl Fn(usize, usize) -> f64) -> Option<Self> {
        let mut u = [[0.0; D]; D];
        // scaled[i][k] = U_ik e_k, the products every later column reuses.
        let mut scaled = [[0.0; D]; D];
        let mut inverse_pivot = [0.0; D];
        for j in 0..D {
            let mut pivot = a(j, j);
            for k in 0..j {
                pivot -= u[j][k] * scaled[j][k];
            }
            // Rejects zero, negative and NaN pivots.
            if pivot.is_nan() || pivot <= 0.0 || pivot.is_infinite() {
                return None;
            }
            let inverse = 1.0 / pivot;
            inverse_pivot[j] = inverse;
            for i in (j + 1)..D {
                let mut value = a(i, j);
                for k in 0..j {
                    value -= u[i][k] * scaled[j][k];
                }
                scaled[i][j] = value;
                u[i][j] = value * inverse;
            }
        }
        let inverse_diagonal = inverse_pivot.map(f64::sqrt);
        Some(CholeskyFactor {
            u,
            inverse_pivot,
            inverse_diagonal,
            envelope_start: [0; D],
            column_end: [D; D],
        })
    }

    /// The same factor computed inside A's envelope (row i from its first nonzero
    /// column): the envelope of a Cholesky factor is that of A (no fill outside it), so
    /// the mass matrix of a tree whose branches meet only at the fixed base factors per
    /// branch (Baxter's two arms: two 7×7 blocks instead of one 15×15). The envelope is
    /// read from A's nonzeros; [`Self::new_in_envelope`] takes it from the tree.
    pub fn new_enveloped(a: &SMatrix<f64, D, D>) -> Option<Self> {
        let envelope_start =
            std::array::from_fn(|i| (0..i).find(|&j| a[(i, j)] != 0.0).unwrap_or(i));
        Self::new_in_envelope(a, &envelope_start)
    }

    /// The factor of A when A_ij = 0 for j < envelope_start[i] (row by row, visiting
    /// only the envelope: U_ij e_j = A_ij − Σ_k U_ik U_jk e_k, e_i = A_ii − Σ_k U_ik² e_k).
    /// Entries of A outside the envelope are not read.
    pub fn new_in_envelope(a: &SMatrix<f64, D, D>, envelope_start: &[usize; D]) -> Option<Self> {
        Self::factor_in_envelope(|i, j| a[(i, j)], envelope_start)
    }

    /// [`Self::new_in_envelope`] of the matrix whose column j is `columns[j]` (the layout
    /// of the generated mass matrix), without copying it into an `SMatrix` first.
    pub fn from_columns_in_envelope(
        columns: &[[f64; D]; D],
        envelope_start: &[usize; D],
    ) -> Option<Self> {
        Self::factor_in_envelope(|i, j| columns[j][i], envelope_start)
    }

    /// The factor of the identity with a tree's envelope ([`Self::tree_envelope`]), the
    /// storage [`Self::refactor_from_columns`] rewrites in place every step.
    pub(crate) fn identity_in_envelope(envelope_start: &[usize; D]) -> Self {
        let mut identity = [[0.0; D]; D];
        for (i, column) in identity.iter_mut().enumerate() {
            column[i] = 1.0;
        }
        // Unreachable fallback: the identity is positive definite.
        Self::from_columns_in_envelope(&identity, envelope_start).unwrap_or(CholeskyFactor {
            u: [[0.0; D]; D],
            inverse_pivot: [1.0; D],
            inverse_diagonal: [1.0; D],
            envelope_start: std::array::from_fn(|i| envelope_start[i].min(i)),
            column_end: [D; D],
        })
    }

    /// Refactor in place the matrix whose column j is `columns[j]`, inside this factor's
    /// envelope (set by [`Self::identity_in_envelope`]): the same factor as
    /// [`Self::from_columns_in_tree_envelope`], without building and copying a new one
    /// per step. False unless positive definite (the factor is then unspecified).
    #[inline(always)]
    pub(crate) fn refactor_from_columns(&mut self, columns: &[[f64; D]; D]) -> bool {
        if self.envelope_start == [0; D] {
            return self.refactor_dense(columns);
        }
        let mut start = 0;
        while start < D {
            let mut end = start + 1;
            while end < D && self.envelope_start[end] == start {
                end += 1;
            }
            if end < D && self.envelope_start[end] != end {
                // Not block diagonal (or a block's row reaching before it).
                return self.refactor_by_envelope(columns);
            }
            let (u, inverse_pivot) = (&mut self.u, &mut self.inverse_pivot);
            let factored = match end - start {
                1 => factor_block::<D, 1>(columns, u, inverse_pivot, start),
                2 => factor_block::<D, 2>(columns, u, inverse_pivot, start),
                3 => factor_block::<D, 3>(columns, u, inverse_pivot, start),
                4 => factor_block::<D, 4>(columns, u, inverse_pivot, start),
                5 => factor_block::<D, 5>(columns, u, inverse_pivot, start),
                6 => factor_block::<D, 6>(columns, u, inverse_pivot, start),
                7 => factor_block::<D, 7>(columns, u, inverse_pivot, start),
                8 => factor_block::<D, 8>(columns, u, inverse_pivot, start),
                _ => return self.refactor_by_envelope(columns),
            };
            if !factored {
                return false;
            }
            start = end;
        }
        self.inverse_diagonal = self.inverse_pivot.map(f64::sqrt);
        true
    }

    /// [`Self::refactor_from_columns`] by the envelope loops.
    fn refactor_by_envelope(&mut self, columns: &[[f64; D]; D]) -> bool {
        match Self::from_columns_in_envelope(columns, &self.envelope_start) {
            Some(factor) => {
                *self = factor;
                true
            }
            None => false,
        }
    }

    /// [`Self::from_columns`] into this factor (dense envelope): the same arithmetic.
    #[inline(always)]
    fn refactor_dense(&mut self, columns: &[[f64; D]; D]) -> bool {
        let mut scaled = [[0.0; D]; D];
        for j in 0..D {
            let mut pivot = columns[j][j];
            for k in 0..j {
                pivot -= self.u[j][k] * scaled[j][k];
            }
            // Rejects zero, negative and NaN pivots.
            if pivot.is_nan() || pivot <= 0.0 || pivot.is_infinite() {
                return false;
            }
            let inverse = 1.0 / pivot;
            self.inverse_pivot[j] = inverse;
            for i in (j + 1)..D {
                let mut value = columns[j][i];
                for k in 0..j {
                    value -= self.u[i][k] * scaled[j][k];
                }
                scaled[i][j] = value;
                self.u[i][j] = value * inverse;
            }
        }
        self.inverse_diagonal = self.inverse_pivot.map(f64::sqrt);
        true
    }

    /// [`Self::from_columns_in_envelope`] for a tree's envelope
    /// ([`Self::tree_envelope`]): M is block diagonal, one dense block per subtree on the
    /// base, each factored at a compile-time size (up to 8 joints, else by the envelope
    /// loops) — the same sums in the same order as the envelope loops, without their
    /// run-time bounds. An envelope that is not block diagonal takes the envelope loops.
    /// A new factor refactored once by [`Self::refactor_from_columns`].
    pub fn from_columns_in_tree_envelope(
        columns: &[[f64; D]; D],
        envelope_start: &[usize; D],
    ) -> Option<Self> {
        let mut factor = Self::identity_in_envelope(envelope_start);
        factor.refactor_from_columns(columns).then_some(factor)
    }

    #[inline(always)]
    fn factor_in_envelope(
        a: impl Fn(usize, usize) -> f64,
        envelope_start: &[usize; D],
    ) -> Option<Self> {
        let mut u = [[0.0; D]; D];
        // scaled[i][k] = U_ik e_k.
        let mut scaled = [[0.0; D]; D];
        let mut inverse_pivot = [0.0; D];
        for i in 0..D {
            let start = envelope_start[i].min(i);
            for j in start..i {
                let mut value = a(i, j);
                for k in start.max(envelope_start[j])..j {
                    value -= u[i][k] * scaled[j][k];
                }
                scaled[i][j] = value;
                u[i][j] = value * inverse_pivot[j];
            }
            let mut pivot = a(i, i);
            for k in start..i {
                pivot -= u[i][k] * scaled[i][k];
            }
            // Rejects zero, negative and NaN pivots.
            if pivot.is_nan() || pivot <= 0.0 || pivot.is_infinite() {
                return None;
            }
            inverse_pivot[i] = 1.0 / pivot;
        }
        let inverse_diagonal = inverse_pivot.map(f64::sqrt);
        let envelope_start: [usize; D] = std::array::from_fn(|i| envelope_start[i].min(i));
        let column_end = std::array::from_fn(|j| {
            (j + 1..D)
                .rev()
                .find(|&k| envelope_start[k] <= j)
                .map_or(j + 1, |k| k + 1)
        });
        Some(CholeskyFactor {
            u,
            inverse_pivot,
            inverse_diagonal,
            envelope_start,
            column_end,
        })
    }

    /// The envelope of a tree's mass matrix from the parent of every joint (joints
    /// depth-first, parents first): M_ij = 0 unless one joint is an ancestor of the
    /// other, so row i starts at the top-most ancestor of joint i.
    pub fn tree_envelope(parents: &[Option<usize>; D]) -> [usize; D] {
        let mut start = [0; D];
        for i in 0..D {
            start[i] = match parents[i] {
                Some(parent) if parent < i => start[parent],
                _ => i,
            };
        }
        start
    }

    /// x = A⁻¹ b by U z = b (forward), then Uᵀ x = E⁻¹ z (backward substitution).
    #[inline(always)]
    pub fn solve(&self, b: &SVector<f64, D>) -> SVector<f64, D> {
        let mut x = [0.0; D];
        for i in 0..D {
            let mut value = b[i];
            for k in 0..i {
                value -= self.u[i][k] * x[k];
            }
            x[i] = value;
        }
        for i in 0..D {
            x[i] *= self.inverse_pivot[i];
        }
        for i in (0..D).rev() {
            let mut value = x[i];
            for k in (i + 1)..D {
                value -= self.u[k][i] * x[k];
            }
            x[i] = value;
        }
        SVector::from(x)
    }

    /// Z = U⁻¹ B by forward substitution (U unit lower triangular) for C right-hand sides at
    /// once: the step every solve shares (the columns are independent, so the inner loop
    /// over them keeps it from being latency-bound).
    #[inline(always)]
    fn unit_forward<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> [[f64; C]; D] {
        let mut z = [[0.0; C]; D];
        for i in 0..D {
            let mut row = [0.0; C];
            for c in 0..C {
                row[c] = b[(i, c)];
            }
            for k in 0..i {
                let factor = self.u[i][k];
                for c in 0..C {
                    row[c] -= factor * z[k][c];
                }
            }
            z[i] = row;
        }
        z
    }

    /// X = A⁻¹ B for C right-hand sides at once, with the arithmetic of [`Self::solve`]
    /// per column (U z = b, z ← E⁻¹ z, Uᵀ x = z), so each column is bit-identical to a
    /// separate `solve` while the substitutions run over the columns together.
    #[inline(always)]
    pub fn solve_many<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        let mut x = self.unit_forward(b);
        for i in 0..D {
            for c in 0..C {
                x[i][c] *= self.inverse_pivot[i];
            }
        }
        for i in (0..D).rev() {
            let mut row = x[i];
            for k in (i + 1)..D {
                let factor = self.u[k][i];
                for c in 0..C {
                    row[c] -= factor * x[k][c];
                }
            }
            x[i] = row;
        }
        SMatrix::<f64, D, C>::from_fn(|r, c| x[r][c])
    }

    /// Y = L⁻¹ B = E^{-1/2} U⁻¹ B by forward substitution for C right-hand sides at once.
    #[inline]
    pub fn forward_columns<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        let y = self.unit_forward(b);
        SMatrix::<f64, D, C>::from_fn(|r, c| y[r][c] * self.inverse_diagonal[r])
    }

    /// X = L⁻ᵀ Y = U⁻ᵀ E^{-1/2} Y by backward substitution for C right-hand sides at once.
    #[inline]
    pub fn backward_columns<const C: usize>(&self, y: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        let mut x = [[0.0; C]; D];
        for i in (0..D).rev() {
            let mut row = [0.0; C];
            for c in 0..C {
                row[c] = y[(i, c)] * self.inverse_diagonal[i];
            }
            for k in (i + 1)..D {
                let factor = self.u[k][i];
                for c in 0..C {
                    row[c] -= factor * x[k][c];
                }
            }
            x[i] = row;
        }
        SMatrix::<f64, D, C>::from_fn(|r, c| x[r][c])
    }

    /// X = A⁻¹ B = U⁻ᵀ E⁻¹ U⁻¹ B for C right-hand sides at once.
    #[inline(always)]
    pub fn solve_columns<const C: usize>(&self, b: &SMatrix<f64, D, C>) -> SMatrix<f64, D, C> {
        self.backward_columns(&self.forward_columns(b))
    }

    /// W = L⁻¹ = E^{-1/2} U⁻¹ (lower triangular): (U⁻¹)_ij = −Σ_{j≤k<i} U_ik (U⁻¹)_kj, (U⁻¹)_ii = 1.
    #[inline(always)]
    pub fn inverse_factor(&self) -> [[f64; D]; D] {
        let mut w = [[0.0; D]; D];
        for i in 0..D {
            w[i][i] = 1.0;
            for j in 0..i {
                let mut value = 0.0;
                for k in j..i {
                    value -= self.u[i][k] * w[k][j];
                }
                w[i][j] = value;
            }
        }
        for i in 0..D {
            for j in 0..=i {
                w[i][j] *= self.inverse_diagonal[i];
            }
        }
        w
    }

    /// x ← L⁻¹ x in place for one column held in a slice of length D (forward substitution).
    ///
    /// Leading zeros of x stay zero and are skipped (a task row of one branch of a tree
    /// is zero on the joints before it), which changes no bit of the result.
    #[inline]
    pub fn forward_in_place(&self, x: &mut [f64]) {
        let start = x.iter().position(|&v| v != 0.0).unwrap_or(D);
        for i in start..D {
            let mut value = x[i];
            for k in start.max(self.envelope_start[i])..i {
                value -= self.u[i][k] * x[k];
            }
            x[i] = value;
        }
        for i in start..D {
            x[i] *= self.inverse_diagonal[i];
        }
    }

    /// x ← L⁻ᵀ x = U⁻ᵀ E^{-1/2} x in place for one column (backward substitution).
    #[inline(always)]
    pub fn backward_in_place(&self, x: &mut [f64; D]) {
        for i in (0..D).rev() {
            let mut value = x[i] * self.inverse_diagonal[i];
            for k in (i + 1)..self.column_end[i] {
                value -= self.u[k][i] * x[k];
            }
            x[i] = value;
        }
    }

    /// X ← L⁻¹ X for M right-hand sides held joint by joint (`x[joint][column]`) whose
    /// nonzero rows lie in `start..end`: rows before `start` stay zero, rows past the
    /// support that couple to no nonzero row (another branch of a tree) are skipped.
    /// Returns the end of the result's support.
    #[inline(always)]
    pub fn forward_block<const M: usize>(
        &self,
        x: &mut [[f64; M]; D],
        start: usize,
        end: usize,
    ) -> usize {
        let mut support_end = end;
        for i in start..D {
            let from = start.max(self.envelope_start[i]);
            if i >= support_end && from >= support_end {
                continue; // zero in, coupled only to zeros: stays zero
            }
            let mut row = x[i];
            for k in from..i {
                let factor = self.u[i][k];
                for c in 0..M {
                    row[c] -= factor * x[k][c];
                }
            }
            x[i] = row;
            support_end = support_end.max(i + 1);
        }
        for i in start..support_end {
            let scale = self.inverse_diagonal[i];
            for c in 0..M {
                x[i][c] *= scale;
            }
        }
        support_end
    }

    /// X ← L⁻ᵀ X for M right-hand sides held joint by joint (`x[joint][column]`).
    #[inline(always)]
    pub fn backward_block<const M: usize>(&self, x: &mut [[f64; M]; D]) {
        for i in (0..D).rev() {
            let scale = self.inverse_diagonal[i];
            let mut row = x[i];
            for c in 0..M {
                row[c] *= scale;
            }
            for k in (i + 1)..self.column_end[i] {
                let factor = self.u[k][i];
                for c in 0..M {
                    row[c] -= factor * x[k][c];
                }
            }
            x[i] = row;
        }
    }

    /// x ← L⁻¹ x for one vector of the factor's own size (E^{-1/2} U⁻¹ x).
    #[inline(always)]
    pub fn forward_vector(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        let mut y = [0.0; D];
        for i in 0..D {
            let mut value = x[i];
            for k in 0..i {
                value -= self.u[i][k] * y[k];
            }
            y[i] = value;
        }
        SVector::from_fn(|i, _| y[i] * self.inverse_diagonal[i])
    }

    /// L x = U (E^{1/2} x), the factor times a vector (x = L⁻¹ b back to b).
    #[inline(always)]
    pub fn factor_times(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        let scaled: [f64; D] = std::array::from_fn(|i| x[i] / self.inverse_diagonal[i]);
        SVector::from_fn(|i, _| {
            let mut value = scaled[i];
            for k in self.envelope_start[i]..i {
                value += self.u[i][k] * scaled[k];
            }
            value
        })
    }

    /// A⁻¹ (for telemetry and tests; prefer `solve`).
    pub fn inverse(&self) -> SMatrix<f64, D, D> {
        self.solve_columns(&SMatrix::<f64, D, D>::identity())
    }
}

/// One dense diagonal block `start..start + B` of a block-diagonal matrix (columns
/// `columns`) factored into `u` and `inverse_pivot` (U E Uᵀ, the envelope loops'
/// arithmetic at a fixed size); false unless the block is positive definite.
#[inline(always)]
fn factor_block<const D: usize, const B: usize>(
    columns: &[[f64; D]; D],
    u: &mut [[f64; D]; D],
    inverse_pivot: &mut [f64; D],
    start: usize,
) -> bool {
    let mut a = [[0.0; B]; B];
    for j in 0..B {
        for i in j..B {
            a[i][j] = columns[start + j][start + i];
        }
    }
    let mut block = [[0.0; B]; B];
    let mut scaled = [[0.0; B]; B];
    let mut inverse = [0.0; B];
    for i in 0..B {
        for j in 0..i {
            let mut value = a[i][j];
            for k in 0..j {
                value -= block[i][k] * scaled[j][k];
            }
            scaled[i][j] = value;
            block[i][j] = value * inverse[j];
        }
        let mut pivot = a[i][i];
        for k in 0..i {
            pivot -= block[i][k] * scaled[i][k];
        }
        // Rejects zero, negative and NaN pivots.
        if pivot.is_nan() || pivot <= 0.0 || pivot.is_infinite() {
            return false;
        }
        inverse[i] = 1.0 / pivot;
    }
    for i in 0..B {
        inverse_pivot[start + i] = inverse[i];
        u[start + i][start..start + i].copy_from_slice(&block[i][..i]);
    }
    true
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
        let pair = factor.solve_many(&rhs.fixed_columns::<2>(0).into_owned());
        for c in 0..2 {
            assert_eq!(pair.column(c), factor.solve(&rhs.column(c).into_owned()));
        }
        let inverse = CholeskyFactor::new(&a).expect("SPD").inverse();
        assert!((a * inverse - Matrix6::identity()).norm() < 1e-12);
        let mut column = rhs.column(0).into_owned();
        factor.forward_in_place(column.as_mut_slice());
        assert!((column - whitened.column(0)).norm() <= 1e-12 * rhs.norm());
        assert!((factor.factor_times(&column) - rhs.column(0)).norm() <= 1e-12 * rhs.norm());
        let mut back: [f64; 6] = std::array::from_fn(|i| rhs[(i, 1)]);
        factor.backward_in_place(&mut back);
        let expected = factor.backward_columns(&rhs).column(1).into_owned();
        assert!((Vector6::from(back) - expected).norm() <= 1e-12 * expected.norm());
        assert!(
            (reference_l.transpose() * Vector6::from(back) - rhs.column(1)).norm()
                <= 1e-12 * rhs.norm()
        );
        let mut leading_zeros = Vector6::new(0.0, 0.0, 1.5, -0.5, 2.0, 1.0);
        let dense = factor.forward_columns(&nalgebra::SMatrix::<f64, 6, 1>::from_column_slice(
            leading_zeros.as_slice(),
        ));
        factor.forward_in_place(leading_zeros.as_mut_slice());
        assert_eq!(leading_zeros.as_slice(), dense.as_slice());
    }

    #[test]
    fn enveloped_factor_of_a_block_tree_matrix_equals_the_dense_one() {
        // Two branches on a fixed base (rows 1–2 and 3–5) plus a lone joint 0.
        let mut a = spd();
        for (i, j) in [
            (1, 0),
            (2, 0),
            (3, 0),
            (4, 0),
            (5, 0),
            (3, 1),
            (4, 1),
            (5, 1),
            (3, 2),
        ] {
            a[(i, j)] = 0.0;
            a[(j, i)] = 0.0;
        }
        for (i, j) in [(4, 2), (5, 2)] {
            a[(i, j)] = 0.0;
            a[(j, i)] = 0.0;
        }
        let a = a + Matrix6::identity() * 10.0;
        let dense = CholeskyFactor::new(&a).expect("SPD");
        let sparse = CholeskyFactor::new_enveloped(&a).expect("SPD");
        assert_eq!(sparse.envelope_start, [0, 1, 1, 3, 3, 3]);
        // The same envelope from the tree: joint 0 alone, 1 → 2, 3 → 4 and 3 → 5.
        let parents = [None, None, Some(1), None, Some(3), Some(3)];
        assert_eq!(
            CholeskyFactor::<6>::tree_envelope(&parents),
            [0, 1, 1, 3, 3, 3]
        );
        assert_eq!(sparse.column_end, [1, 3, 3, 6, 6, 6]);
        let columns: [[f64; 6]; 6] = std::array::from_fn(|j| std::array::from_fn(|i| a[(i, j)]));
        let from_columns =
            CholeskyFactor::from_columns_in_envelope(&columns, &[0, 1, 1, 3, 3, 3]).expect("SPD");
        assert_eq!(from_columns, sparse);
        // Block by block at fixed sizes: the same factor (the same sums in the same order).
        let by_blocks =
            CholeskyFactor::from_columns_in_tree_envelope(&columns, &[0, 1, 1, 3, 3, 3]);
        assert_eq!(by_blocks, Some(sparse));
        // An envelope that is not block diagonal takes the envelope loops.
        let not_blocks = [0, 0, 1, 3, 3, 3];
        assert_eq!(
            CholeskyFactor::from_columns_in_tree_envelope(&columns, &not_blocks),
            CholeskyFactor::from_columns_in_envelope(&columns, &not_blocks)
        );
        // Refactored in place, also after a failed (indefinite) step.
        let mut indefinite = columns;
        indefinite[4][4] = -1.0;
        for envelope in [[0, 1, 1, 3, 3, 3], not_blocks] {
            let mut in_place = CholeskyFactor::identity_in_envelope(&envelope);
            assert!(!in_place.refactor_from_columns(&indefinite));
            assert!(in_place.refactor_from_columns(&columns));
            assert_eq!(
                Some(in_place),
                CholeskyFactor::from_columns_in_envelope(&columns, &envelope)
            );
        }
        // One dense block (a chain), and the dense factor read from columns.
        let dense_columns: [[f64; 6]; 6] =
            std::array::from_fn(|j| std::array::from_fn(|i| spd()[(i, j)]));
        let chain = CholeskyFactor::new(&spd());
        assert_eq!(CholeskyFactor::from_columns(&dense_columns), chain);
        assert_eq!(
            CholeskyFactor::from_columns_in_tree_envelope(&dense_columns, &[0; 6]),
            chain
        );
        let mut in_place = CholeskyFactor::identity_in_envelope(&[0; 6]);
        assert!(in_place.refactor_from_columns(&dense_columns));
        assert_eq!(Some(in_place), chain);
        let b = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 0.25);
        let mut x_dense = b;
        let mut x_sparse = b;
        dense.forward_in_place(x_dense.as_mut_slice());
        sparse.forward_in_place(x_sparse.as_mut_slice());
        assert!((x_dense - x_sparse).norm() <= 1e-14 * x_dense.norm());
        assert!((sparse.factor_times(&x_sparse) - b).norm() <= 1e-13 * b.norm());
        assert!((a * sparse.solve(&b) - b).norm() <= 1e-12 * b.norm());
        let mut columns = [[0.0; 2]; 6];
        for (i, row) in columns.iter_mut().enumerate() {
            *row = [b[i], (i as f64).cos()];
        }
        let mut second: [f64; 6] = std::array::from_fn(|i| columns[i][1]);
        sparse.backward_block(&mut columns);
        dense.backward_in_place(&mut second);
        assert!(
            (Vector6::from_fn(|i, _| columns[i][1]) - Vector6::from(second)).norm()
                <= 1e-14 * Vector6::from(second).norm()
        );
        let mut back_dense: [f64; 6] = b.into();
        let mut back_sparse = back_dense;
        dense.backward_in_place(&mut back_dense);
        sparse.backward_in_place(&mut back_sparse);
        assert!((Vector6::from(back_dense) - Vector6::from(back_sparse)).norm() <= 1e-14);
        // Two right-hand sides on the second branch only (rows 3–5): the result keeps
        // that support and equals the dense substitution.
        let mut block = [[0.0; 2]; 6];
        for (i, row) in block.iter_mut().enumerate().skip(3) {
            *row = [i as f64 - 2.5, 1.0 / (i as f64)];
        }
        let expected: Vec<Vector6<f64>> = (0..2)
            .map(|c| {
                let mut column = Vector6::from_fn(|i, _| block[i][c]);
                dense.forward_in_place(column.as_mut_slice());
                column
            })
            .collect();
        let end = sparse.forward_block(&mut block, 3, 6);
        assert_eq!(end, 6);
        for (c, column) in expected.iter().enumerate() {
            assert!(
                (Vector6::from_fn(|i, _| block[i][c]) - column).norm() <= 1e-14 * column.norm()
            );
        }
        // One on the first branch (rows 1–2): rows 3–5 couple to it through nothing.
        let mut first_branch = [[0.0; 1]; 6];
        first_branch[1] = [2.0];
        first_branch[2] = [-1.0];
        assert_eq!(sparse.forward_block(&mut first_branch, 1, 3), 3);
        assert!(first_branch[3..].iter().all(|row| row[0] == 0.0));
        let vector = Vector6::new(0.5, 1.0, -1.0, 2.0, 0.25, -0.75);
        let mut in_place = vector;
        dense.forward_in_place(in_place.as_mut_slice());
        assert!((dense.forward_vector(&vector) - in_place).norm() <= 1e-14 * in_place.norm());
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
