//! Dynamically consistent prioritised operational-space control (Sentis and Khatib):
//! the torque of a strict task hierarchy, level 1 first, each level acting only in the
//! dynamically consistent nullspace of every level above it.
//!
//! With M = L Lᵀ and the whitened Jacobian Y_k = L⁻¹ J_kᵀ, the dynamically consistent
//! projector N_prec becomes an orthogonal projector P_prec in whitened coordinates,
//! L⁻¹ N_precᵀ = P_prec L⁻¹ (docs/control.md, "Task hierarchy"), so
//!
//! - J_k|prec = J_k N_prec has the whitened form Ỹ_k = L⁻¹ J_k|precᵀ = P_prec Y_k,
//! - Λ_k|prec⁻¹ = J_k|prec M⁻¹ J_k|precᵀ = Ỹ_kᵀ Ỹ_k,
//! - τ_k = J_k|precᵀ F_k = L Ỹ_k F_k, with
//!   F_k = Λ_k|prec (ẍ_k,cmd − J̇_k q̇ − J_k M⁻¹ Σ_{i<k} τ_i) and J_k M⁻¹ τ_i = Y_kᵀ Ỹ_i F_i,
//! - P_{k+1} = P_k − Ỹ_k Λ_k|prec Ỹ_kᵀ (the projector of levels 1..k), kept implicitly as
//!   P_k = I − Z_k Z_kᵀ with Z_k the orthonormal whitened directions the levels above
//!   took (Ỹ_k L_Λ⁻ᵀ per full-rank level), so applying it costs 2·N·rank, not N².
//!
//! Every level's torque lies in range(L P_k), which every higher level's whitened
//! Jacobian is orthogonal to, so J_i M⁻¹ τ_k = Y_iᵀ P_k Y_k F_k = 0 for i < k whatever
//! F_k is: strictness holds also when a level is damped. A level whose projected Jacobian
//! loses rank (an algorithmic singularity, or a task that conflicts with a higher one)
//! is damped by the smooth DLS schedule of [`crate::damped_least_squares`] on its
//! σ_min(Ỹ_k) = √λ_min(Λ_k|prec⁻¹): Λ_k|prec ← (Ỹ_kᵀỸ_k + λ²I)⁻¹.
//!
//! A level with more active rows than the d = N − rank(Z_k) joints the levels above
//! leave (a whole-body posture below hand tasks) is rank-deficient by construction
//! (σ_min = 0). It is solved in the d-dimensional free space instead of its m×m
//! mobility: with B an orthonormal basis of range(P_k) (pivoted Cholesky of P_k) and
//! A = Bᵀ Y_k = (L⁻ᵀ B)ᵀ J_kᵀ, Ỹ_k = B A, so by the push-through identity
//! Ỹ_k (Ỹ_kᵀỸ_k + λ²I)⁻¹ r = B (A Aᵀ + λ²I)⁻¹ A r, a d×d system (d = 3 for a 15-DOF
//! posture below two 6-D tasks), and direction by direction the eigen-decomposition of
//! the d×d A Aᵀ gives the same directions as that of the m×m Ỹ_kᵀỸ_k.
//!
//! Sizes: N joints (compile time), any number of levels of any row count (run time); the
//! workspace is allocated once by [`PrioritizedOperationalSpace::new`], and
//! [`PrioritizedOperationalSpace::solve`] allocates nothing.

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{SMatrix, SVector};

use crate::cholesky::CholeskyFactor;
use crate::damped_least_squares::damping_squared;
use crate::error::ControlError;
use crate::jacobi_eigen::symmetric_eigen_in_place;

/// Inverse iterations per σ_min update once warm (the first update of a level does more).
const WARM_ITERATIONS: usize = 3;
/// Inverse iterations of a level's first (cold) σ_min update.
const COLD_ITERATIONS: usize = 12;

/// σ_i of a projected direction relative to √tr(J_k M⁻¹ J_kᵀ) (the level's scale before
/// projection) below which the direction counts as lost: the level gets no force along
/// it and the projector of the levels below does not remove it.
const RANK_TOLERANCE: f64 = 1e-6;

/// The damped least-squares schedule of one level (threshold ε and λ_max, in the units
/// of σ(L⁻¹J_k|precᵀ), i.e. of √(task mobility)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelDamping {
    /// σ_min below which the level is damped.
    pub sigma_threshold: f64,
    /// Damping λ at σ_min = 0.
    pub lambda_max: f64,
}

/// What the hierarchy reports per level after [`PrioritizedOperationalSpace::solve`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LevelReport {
    /// σ_min(L⁻¹ J_k|precᵀ) = √λ_min(Λ_k|prec⁻¹) (0: rank lost).
    pub sigma_min: f64,
    /// The DLS damping λ² applied to the level (0: undamped, exact).
    pub damping_squared: f64,
}

/// The workspace and per-level state of the prioritised operational-space formulation.
#[derive(Clone, Debug)]
pub struct PrioritizedOperationalSpace<const N: usize> {
    /// First stacked row of each level, and one past the last (len = levels + 1).
    level_start: Vec<usize>,
    /// A damped level's Λ_k|prec⁻¹ for its eigen-decomposition (m × m), or, for a level
    /// solved in the free space, A Aᵀ (d × d).
    mobility: Vec<f64>,
    /// Scratch of length max(m, N).
    scratch: Vec<f64>,
    /// Eigenvectors V of a damped level's Λ⁻¹, m × m (or of A Aᵀ, d × d).
    eigen_vectors: Vec<f64>,
    /// Z: orthonormal whitened directions taken by the levels above (P_k = I − Z Zᵀ).
    taken: Vec<[f64; N]>,
    /// The joints outside which each column of `taken` is exactly zero (tree sparsity).
    taken_support: Vec<Support>,
    /// Number of columns of `taken` in use (rank of the levels above).
    taken_count: usize,
    /// B: orthonormal basis of range(P_k), for a level solved in the free space.
    free_basis: Vec<[f64; N]>,
    /// Warm-start direction of each level's σ_min inverse iteration (stacked rows).
    sigma_direction: Vec<f64>,
    /// Whether each level's direction is warm.
    sigma_warm: Vec<bool>,
    /// Whitened torque L⁻¹ τ_k of each level (τ_k on request, for tests and telemetry).
    level_whitened: Vec<[f64; N]>,
    /// The factor of M of the last solve (so τ_k = L (L⁻¹ τ_k) can be given on request).
    last_mass: Option<CholeskyFactor<N>>,
    /// σ_min and λ² of each level.
    reports: Vec<LevelReport>,
    /// Joints `lo..hi` outside which each stacked row is zero (all joints unless told).
    row_support: Vec<Support>,
}

/// Half-open range of joints `lo..hi` outside which a whitened vector is exactly zero:
/// on a tree, a task of one branch lives on that branch's joints (empty: lo ≥ hi).
type Support = (usize, usize);

/// The smallest support covering both.
#[inline]
fn union(a: Support, b: Support) -> Support {
    if a.0 >= a.1 {
        b
    } else if b.0 >= b.1 {
        a
    } else {
        (a.0.min(b.0), a.1.max(b.1))
    }
}

/// a · b, where either vector is zero outside `_support`: over every joint, as the
/// fixed-length loop (unrolled, no bounds tests) costs less than a run-time range at these
/// sizes, and the zero terms change no bit of the sum.
#[inline]
fn dot_over<const N: usize>(a: &[f64; N], b: &[f64; N], _support: Support) -> f64 {
    let mut sum = 0.0;
    for j in 0..N {
        sum += a[j] * b[j];
    }
    sum
}

/// x ← x − coefficient z, z zero outside `_support` (over every joint, as [`dot_over`]).
#[inline(always)]
fn subtract_over<const N: usize>(
    x: &mut [f64; N],
    coefficient: f64,
    z: &[f64; N],
    _support: Support,
) {
    for j in 0..N {
        x[j] -= coefficient * z[j];
    }
}

/// x ← P x = x − Z (Zᵀ x), one direction of Z after the other (modified Gram–Schmidt),
/// skipping the directions whose support does not meet x's; `support` grows with x's.
#[inline(always)]
fn project_out<const N: usize>(
    taken: &[[f64; N]],
    taken_support: &[Support],
    x: &mut [f64; N],
    support: &mut Support,
) {
    for (z, &z_support) in taken.iter().zip(taken_support) {
        let overlap = (z_support.0.max(support.0), z_support.1.min(support.1));
        if overlap.0 >= overlap.1 {
            continue;
        }
        let coefficient = dot_over(z, x, overlap);
        if coefficient != 0.0 {
            subtract_over(x, coefficient, z, z_support);
            *support = union(*support, z_support);
        }
    }
}

/// tr(Λ⁻¹)/σ_min² above which a full-rank level's new directions Ỹ_k L_Λ⁻ᵀ are
/// re-orthogonalised against Z before they are taken (their loss of orthogonality is
/// about ε κ(L_Λ) ≤ ε √(this bound), 1e-14 here).
const REORTHOGONALISE_CONDITION: f64 = 1e4;

/// Pivot of the free-space basis below which P_k has no direction left (its nonzero
/// eigenvalues are 1, so while a direction remains some diagonal entry is ≥ 1/N).
const FREE_PIVOT_TOLERANCE: f64 = 1e-6;

/// B with B Bᵀ = P = I − Z Zᵀ by pivoted Cholesky of P (at most N − rank(Z) columns):
/// for a projector the columns come out orthonormal. Returns their number.
#[inline(always)]
fn free_space_basis<const N: usize>(
    taken: &[[f64; N]],
    taken_support: &[Support],
    basis: &mut [[f64; N]],
) -> usize {
    let mut diagonal = [1.0; N];
    for (z, &support) in taken.iter().zip(taken_support) {
        subtract_over(&mut diagonal, 1.0, &z.map(|v| v * v), support);
    }
    let mut count = 0;
    while count + taken.len() < N {
        let mut pivot = 0;
        for j in 1..N {
            if diagonal[j] > diagonal[pivot] {
                pivot = j;
            }
        }
        let largest = diagonal[pivot];
        if largest.is_nan() || largest <= FREE_PIVOT_TOLERANCE {
            break;
        }
        // Column `pivot` of P minus what the basis already spans, scaled to unit length.
        let mut column = [0.0; N];
        column[pivot] = 1.0;
        for (z, &support) in taken.iter().zip(taken_support) {
            let coefficient = z[pivot];
            if coefficient != 0.0 {
                subtract_over(&mut column, coefficient, z, support);
            }
        }
        for b in &basis[..count] {
            let coefficient = b[pivot];
            if coefficient != 0.0 {
                for j in 0..N {
                    column[j] -= coefficient * b[j];
                }
            }
        }
        let inverse = 1.0 / largest.sqrt();
        for j in 0..N {
            column[j] *= inverse;
            diagonal[j] -= column[j] * column[j];
        }
        diagonal[pivot] = 0.0;
        basis[count] = column;
        count += 1;
    }
    count
}

impl<const N: usize> PrioritizedOperationalSpace<N> {
    /// Workspace for levels of `level_rows[k]` stacked rows each (level 1 first).
    pub fn new(level_rows: &[usize]) -> Result<Self, ControlError> {
        if level_rows.is_empty() {
            return Err(ControlError::InvalidParameter {
                name: "hierarchy",
                reason: "needs at least one level",
            });
        }
        if level_rows.contains(&0) {
            return Err(ControlError::InvalidParameter {
                name: "hierarchy",
                reason: "every level needs at least one task row",
            });
        }
        let mut level_start = Vec::with_capacity(level_rows.len() + 1);
        let mut total = 0;
        level_start.push(0);
        for rows in level_rows {
            total += rows;
            level_start.push(total);
        }
        let widest = level_rows.iter().copied().max().unwrap_or(1);
        let square = widest.max(N);
        Ok(PrioritizedOperationalSpace {
            level_start,
            mobility: vec![0.0; square * square],
            scratch: vec![0.0; square],
            eigen_vectors: vec![0.0; square * square],
            taken: vec![[0.0; N]; N],
            taken_support: vec![(0, 0); N],
            taken_count: 0,
            free_basis: vec![[0.0; N]; N],
            sigma_direction: level_rows
                .iter()
                .flat_map(|&rows| std::iter::repeat_n(1.0 / (rows as f64).sqrt(), rows))
                .collect(),
            sigma_warm: vec![false; level_rows.len()],
            level_whitened: vec![[0.0; N]; level_rows.len()],
            last_mass: None,
            reports: vec![LevelReport::default(); level_rows.len()],
            row_support: vec![(0, N); total],
        })
    }

    /// Declare that stacked row r is zero outside joints `supports[r].0..supports[r].1`
    /// (a joint task's row at its joint), so the solve skips the rest. One range per
    /// row, within 0..N; a row nonzero outside its range would be solved wrongly.
    pub(crate) fn set_row_supports(
        &mut self,
        supports: &[(usize, usize)],
    ) -> Result<(), ControlError> {
        if supports.len() != self.row_support.len()
            || supports.iter().any(|&(lo, hi)| lo > hi || hi > N)
        {
            return Err(ControlError::InvalidParameter {
                name: "hierarchy",
                reason: "one joint range within the joints per stacked row",
            });
        }
        self.row_support.copy_from_slice(supports);
        Ok(())
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.reports.len()
    }

    /// Total number of stacked task rows.
    pub fn rows(&self) -> usize {
        self.level_start[self.levels()]
    }

    /// Stacked rows of level `k` (0-based) as a range.
    pub fn level_range(&self, level: usize) -> std::ops::Range<usize> {
        self.level_start[level]..self.level_start[level + 1]
    }

    /// τ_k of the last solve (0-based level; zero before the first).
    pub fn level_torque(&self, level: usize) -> SVector<f64, N> {
        match &self.last_mass {
            Some(mass) => mass.factor_times(&SVector::from(self.level_whitened[level])),
            None => SVector::zeros(),
        }
    }

    /// σ_min and damping of every level of the last solve.
    pub fn reports(&self) -> &[LevelReport] {
        &self.reports
    }

    /// Forget the σ_min warm starts (after a controller reset).
    pub fn reset(&mut self) {
        self.sigma_warm.iter_mut().for_each(|warm| *warm = false);
        let starts = self.level_start.clone();
        for level in 0..self.levels() {
            let rows = starts[level + 1] - starts[level];
            for value in &mut self.sigma_direction[starts[level]..starts[level + 1]] {
                *value = 1.0 / (rows as f64).sqrt();
            }
        }
    }

    /// The σ_min warm starts, for controller snapshots: the inverse-iteration direction of
    /// every stacked row and whether each level's direction is warm.
    pub fn warm_start(&self) -> (&[f64], &[bool]) {
        (&self.sigma_direction, &self.sigma_warm)
    }

    /// Put back what [`PrioritizedOperationalSpace::warm_start`] returned. Lengths must
    /// match this hierarchy (one direction value per stacked row, one flag per level) and
    /// every direction value be finite; on error nothing changes.
    pub fn restore_warm_start(
        &mut self,
        directions: &[f64],
        warm: &[bool],
    ) -> Result<(), ControlError> {
        if directions.len() != self.sigma_direction.len() {
            return Err(ControlError::StateLength {
                field: "sigma_direction",
                expected: self.sigma_direction.len(),
                found: directions.len(),
            });
        }
        if warm.len() != self.sigma_warm.len() {
            return Err(ControlError::StateLength {
                field: "sigma_warm",
                expected: self.sigma_warm.len(),
                found: warm.len(),
            });
        }
        if directions.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteState("sigma_direction"));
        }
        self.sigma_direction.copy_from_slice(directions);
        self.sigma_warm.copy_from_slice(warm);
        Ok(())
    }

    /// The task torque Σ_k τ_k of the hierarchy (without gravity and Coriolis terms).
    ///
    /// `jacobian_rows[r * N..(r + 1) * N]` is stacked task row r (a row of J, or zero if
    /// the row is inactive), `rhs[r]` its ẍ_cmd − J̇q̇ (zero if inactive), `active[r]`
    /// whether the row takes part; `damping[k]` is level k's DLS schedule. Rows are level
    /// by level, as given to [`PrioritizedOperationalSpace::new`].
    #[inline(always)]
    pub fn solve(
        &mut self,
        mass: &CholeskyFactor<N>,
        jacobian_rows: &[f64],
        rhs: &[f64],
        active: &[bool],
        damping: &[LevelDamping],
    ) -> Result<SVector<f64, N>, ControlError> {
        let total = self.rows();
        if jacobian_rows.len() != total * N
            || rhs.len() != total
            || active.len() != total
            || damping.len() != self.levels()
        {
            return Err(ControlError::InvalidParameter {
                name: "hierarchy",
                reason: "task rows do not match the hierarchy's shape",
            });
        }
        // w = Σ_{i<k} Ỹ_i F_i = L⁻¹ Σ_{i<k} τ_i: the whitened torque of the levels above.
        let mut whitened_torque = [0.0; N];
        self.taken_count = 0;
        let levels = self.levels();
        for level in 0..levels {
            let range = self.level_range(level);
            let active_rows = active[range.clone()].iter().filter(|&&a| a).count();
            let free = N - self.taken_count;
            let rows = range.len();
            let level_whitened = if active_rows > free {
                // B, the free space's orthonormal basis; the level is computed at a fixed
                // size D ≥ d (padded with zero directions, which carry no force).
                let d = free_space_basis(
                    &self.taken[..self.taken_count],
                    &self.taken_support[..self.taken_count],
                    &mut self.free_basis,
                );
                let args = (level, mass, jacobian_rows, rhs, active, damping);
                let w = &whitened_torque;
                match d {
                    0 => {
                        self.report_free_space_level(level, damping);
                        [0.0; N]
                    }
                    1 => self.free_space_level::<1>(args, w, d),
                    2 => self.free_space_level::<2>(args, w, d),
                    3 => self.free_space_level::<3>(args, w, d),
                    4..=6 => self.free_space_level::<6>(args, w, d),
                    _ => self.free_space_level::<N>(args, w, d),
                }
            } else {
                // Computed at a fixed size: exact for 1–3 rows (positions, orientations,
                // small postures), padded to 6 for up to a pose, to N beyond (rows ≤ N here).
                let args = (
                    level,
                    mass,
                    jacobian_rows,
                    rhs,
                    active,
                    damping,
                    &whitened_torque,
                );
                match rows {
                    1 => self.row_space_level::<1>(
                        args.0, args.1, args.2, args.3, args.4, args.5, args.6,
                    ),
                    2 => self.row_space_level::<2>(
                        args.0, args.1, args.2, args.3, args.4, args.5, args.6,
                    ),
                    3 => self.row_space_level::<3>(
                        args.0, args.1, args.2, args.3, args.4, args.5, args.6,
                    ),
                    4..=6 => self.row_space_level::<6>(
                        args.0, args.1, args.2, args.3, args.4, args.5, args.6,
                    ),
                    _ => self.row_space_level::<N>(
                        args.0, args.1, args.2, args.3, args.4, args.5, args.6,
                    ),
                }
            };
            for j in 0..N {
                whitened_torque[j] += level_whitened[j];
            }
            self.level_whitened[level] = level_whitened;
        }
        self.last_mass = Some(*mass);
        let tau = mass.factor_times(&SVector::from(whitened_torque));
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteModel("hierarchy torque"));
        }
        Ok(tau)
    }

    /// Append a unit whitened direction (zero outside `support`) to Z: the levels below
    /// stay out of its way.
    #[inline(always)]
    fn take(&mut self, direction: [f64; N], support: Support) {
        if self.taken_count < N {
            self.taken[self.taken_count] = direction;
            self.taken_support[self.taken_count] = support;
            self.taken_count += 1;
        }
    }

    /// Append a direction after re-orthogonalising it against Z: the round-off of a new
    /// direction grows with the conditioning of its level, and Z must stay orthonormal
    /// for P_k = I − Z Zᵀ to be a projector. A direction Z already spans (norm ≤ ½ after
    /// projection) is not taken.
    fn take_orthogonalised(&mut self, mut direction: [f64; N], mut support: Support) {
        project_out(
            &self.taken[..self.taken_count],
            &self.taken_support[..self.taken_count],
            &mut direction,
            &mut support,
        );
        let norm = dot_over(&direction, &direction, support).sqrt();
        if norm > 0.5 {
            direction.iter_mut().for_each(|v| *v /= norm);
            self.take(direction, support);
        }
    }

    /// One level with no more active rows than free joints, in its m × m mobility
    /// Λ_k|prec⁻¹ = Ỹ_kᵀỸ_k: returns its whitened torque Ỹ_k F_k and extends Z.
    ///
    /// `M ≥ m` is the compile-time size the level is computed at (rows m..M are padded
    /// as inactive rows), so the small per-level matrices live on the stack and their
    /// loops have fixed lengths; Y_k and Ỹ_k are held joint by joint (`y[joint][row]`)
    /// so that every inner loop runs over the level's rows, and only over the joints of
    /// the level's support.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn row_space_level<const M: usize>(
        &mut self,
        level: usize,
        mass: &CholeskyFactor<N>,
        jacobian_rows: &[f64],
        rhs: &[f64],
        active: &[bool],
        damping: &[LevelDamping],
        whitened_torque: &[f64; N],
    ) -> [f64; N] {
        let range = self.level_range(level);
        let m = range.len();
        let first = range.start;
        let last = level + 1 == self.levels();
        // J_kᵀ joint by joint, and the joints its active rows touch.
        let mut is_active = [false; M];
        let mut projected = [[0.0; M]; N];
        let (mut lo, mut hi) = (N, 0);
        for c in 0..m {
            let row = first + c;
            if !active[row] {
                continue; // an inactive row is zero
            }
            is_active[c] = true;
            let jacobian_row = &jacobian_rows[row * N..(row + 1) * N];
            for j in 0..N {
                let value = jacobian_row[j];
                if value != 0.0 {
                    projected[j][c] = value;
                    lo = lo.min(j);
                    hi = hi.max(j + 1);
                }
            }
        }
        // Y_k = L⁻¹ J_kᵀ, all rows at once, inside M's envelope.
        let mut support = if lo < hi {
            (lo, mass.forward_block(&mut projected, lo, hi))
        } else {
            (0, 0)
        };
        // Right-hand side ẍ_cmd − J̇q̇ − J_k M⁻¹ Σ_{i<k} τ_i, J_k M⁻¹ τ_i = Y_kᵀ Ỹ_i F_i,
        // and tr(Y_kᵀY_k) = tr(J_k M⁻¹ J_kᵀ): the level's scale before projection,
        // against which a projected direction counts as lost.
        let mut force = SVector::<f64, M>::zeros();
        // One partial sum per row: a single chain of N·M dependent additions would wait
        // on each other.
        let mut own_scale_rows = [0.0; M];
        for j in support.0..support.1 {
            let w = whitened_torque[j];
            for c in 0..M {
                let y = projected[j][c];
                force[c] -= y * w;
                own_scale_rows[c] += y * y;
            }
        }
        let own_scale: f64 = own_scale_rows.iter().sum();
        for c in 0..m {
            if is_active[c] {
                force[c] += rhs[first + c];
            }
        }
        let lost = RANK_TOLERANCE * RANK_TOLERANCE * own_scale;
        // Ỹ_k = P_k Y_k = Y_k − Z (Zᵀ Y_k) (P_1 = I), direction by direction.
        for t in 0..self.taken_count {
            let z = &self.taken[t];
            let z_support = self.taken_support[t];
            let overlap = (z_support.0.max(support.0), z_support.1.min(support.1));
            if overlap.0 >= overlap.1 {
                continue; // another branch: already orthogonal
            }
            let mut coefficients = [0.0; M];
            for j in overlap.0..overlap.1 {
                let zj = z[j];
                for c in 0..M {
                    coefficients[c] += zj * projected[j][c];
                }
            }
            for j in z_support.0..z_support.1 {
                let zj = z[j];
                for c in 0..M {
                    projected[j][c] -= zj * coefficients[c];
                }
            }
            support = union(support, z_support);
        }
        // Λ_k|prec⁻¹ = Ỹ_kᵀ Ỹ_k (exactly symmetric), and the same with the inactive rows
        // padded to a scale above every eigenvalue (so they neither count nor couple).
        let mut mobility = SMatrix::<f64, M, M>::zeros();
        for j in support.0..support.1 {
            let p = &projected[j];
            for c in 0..M {
                for r in c..M {
                    mobility[(r, c)] += p[r] * p[c];
                }
            }
        }
        let mut trace: f64 = 0.0;
        for c in 0..M {
            for r in (c + 1)..M {
                mobility[(c, r)] = mobility[(r, c)];
            }
            trace += mobility[(c, c)];
        }
        let padding = trace.abs() + 1.0;
        let mut padded = mobility;
        for c in 0..M {
            if !is_active[c] {
                padded[(c, c)] = padding;
            }
        }
        let factor = CholeskyFactor::<M>::new(&padded);
        // σ_min by inverse iteration on the padded Λ⁻¹, warm-started.
        let sigma_min = if let Some(factor) = &factor {
            let mut direction = SVector::<f64, M>::zeros();
            direction.as_mut_slice()[..m].copy_from_slice(&self.sigma_direction[first..first + m]);
            let iterations = if self.sigma_warm[level] {
                WARM_ITERATIONS
            } else {
                COLD_ITERATIONS
            };
            // Scaling does not change the direction, so normalise once after all
            // iterations (Λ⁻ᵏx grows at most like σ_min^{-2k}); only if that over- or
            // underflows, repeat with a normalisation after every iteration.
            let start = direction;
            for _ in 0..iterations {
                direction = factor.solve(&direction);
            }
            let norm = direction.norm();
            if norm.is_finite() && norm > f64::MIN_POSITIVE {
                direction /= norm;
            } else {
                direction = start;
                for _ in 0..iterations {
                    direction = factor.solve(&direction);
                    let norm = direction.norm();
                    if !(norm.is_finite() && norm > 0.0) {
                        direction =
                            SVector::from_fn(
                                |r, _| {
                                    if r < m {
                                        1.0 / (m as f64).sqrt()
                                    } else {
                                        0.0
                                    }
                                },
                            );
                        break;
                    }
                    direction /= norm;
                }
            }
            self.sigma_warm[level] = true;
            self.sigma_direction[first..first + m].copy_from_slice(&direction.as_slice()[..m]);
            // Rayleigh quotient xᵀ Λ⁻¹ x ≥ λ_min: never under-estimates σ_min.
            direction.dot(&(padded * direction)).max(0.0).sqrt()
        } else {
            0.0
        };
        let schedule = damping[level];
        let lambda_squared =
            damping_squared(sigma_min, schedule.sigma_threshold, schedule.lambda_max);
        self.reports[level] = LevelReport {
            sigma_min,
            damping_squared: lambda_squared,
        };
        let exact = match &factor {
            Some(factor) if lambda_squared == 0.0 && sigma_min * sigma_min > lost => Some(factor),
            _ => None,
        };
        // The last level protects no lower one: one λ² on every direction.
        let uniform = if exact.is_none() && last && lambda_squared > 0.0 {
            let mut damped = padded;
            for c in 0..M {
                if is_active[c] {
                    damped[(c, c)] += lambda_squared;
                }
            }
            CholeskyFactor::<M>::new(&damped)
        } else {
            None
        };
        // Eigenvalues μ_i of a directionally damped level (in `self.scratch`).
        let directional = exact.is_none() && uniform.is_none();
        if let Some(factor) = exact {
            // F_k = Λ_k|prec (…), undamped.
            force = factor.solve(&force);
        } else if let Some(damped) = &uniform {
            force = damped.solve(&force);
        } else {
            // Λ⁻¹ = V diag(μ) Vᵀ; each direction damped by its own σ_i = √μ_i.
            let matrix = &mut self.mobility[..M * M];
            matrix.copy_from_slice(mobility.as_slice());
            let values = &mut self.scratch[..M];
            symmetric_eigen_in_place(matrix, M, &mut self.eigen_vectors[..M * M], values);
            let right = force;
            force = SVector::zeros();
            for i in 0..M {
                let mu = values[i].max(0.0);
                if mu <= lost {
                    continue; // a lost direction: the level cannot act along it
                }
                let v = &self.eigen_vectors[i * M..(i + 1) * M];
                let denominator =
                    mu + damping_squared(mu.sqrt(), schedule.sigma_threshold, schedule.lambda_max);
                let projection: f64 = v.iter().zip(right.iter()).map(|(a, b)| a * b).sum();
                let scale = projection / denominator;
                for r in 0..M {
                    force[r] += v[r] * scale;
                }
            }
        }
        // Ỹ_k F_k.
        let mut level_whitened = [0.0; N];
        for j in support.0..support.1 {
            let p = &projected[j];
            let mut value = 0.0;
            for c in 0..M {
                value += p[c] * force[c];
            }
            level_whitened[j] = value;
        }
        // Re-project onto range(P_k): removes the round-off that a damped level's
        // large force along nearly lost directions would carry into higher levels.
        let mut level_support = support;
        project_out(
            &self.taken[..self.taken_count],
            &self.taken_support[..self.taken_count],
            &mut level_whitened,
            &mut level_support,
        );
        if last {
            return level_whitened;
        }
        // P_{k+1} = P_k − Ỹ_k (Λ_k|prec⁻¹)⁺ Ỹ_kᵀ, always with the undamped Λ so that
        // the lower levels stay exactly out of this level's way while its own force
        // is damped: Z gains the columns of Ỹ_k L_Λ⁻ᵀ at full rank (orthonormal, as
        // L_Λ⁻¹ Ỹ_kᵀỸ_k L_Λ⁻ᵀ = I), else the unit directions u_i = Ỹ_k v_i / σ_i of
        // every σ_i above round-off.
        if let Some(factor) = exact {
            // Row j of Ỹ_k L_Λ⁻ᵀ is L_Λ⁻¹ (row j of Ỹ_k); an inactive row's column is zero
            // (its padded pivot decouples it) and is not taken.
            let mut columns = [[0.0; N]; M];
            for j in support.0..support.1 {
                let row = factor.forward_vector(&SVector::from(projected[j]));
                for c in 0..M {
                    columns[c][j] = row[c];
                }
            }
            let well_conditioned = sigma_min * sigma_min * REORTHOGONALISE_CONDITION >= trace;
            for c in 0..M {
                if !is_active[c] {
                    continue;
                }
                if well_conditioned {
                    // κ(Λ⁻¹) below the bound: orthonormal to round-off.
                    self.take(columns[c], support);
                } else {
                    self.take_orthogonalised(columns[c], support);
                }
            }
        } else if directional {
            for i in 0..M {
                let mu = self.scratch[i];
                if mu.is_nan() || mu <= lost {
                    continue;
                }
                let inverse_sigma = 1.0 / mu.sqrt();
                let v = &self.eigen_vectors[i * M..(i + 1) * M];
                let mut direction = [0.0; N];
                for j in support.0..support.1 {
                    let p = &projected[j];
                    let mut value = 0.0;
                    for c in 0..M {
                        value += p[c] * v[c];
                    }
                    direction[j] = value * inverse_sigma;
                }
                self.take_orthogonalised(direction, support);
            }
        }
        level_whitened
    }

    /// σ_min = 0 and the schedule's λ² of a level with more active rows than free
    /// joints (rank-deficient by construction); returns λ².
    fn report_free_space_level(&mut self, level: usize, damping: &[LevelDamping]) -> f64 {
        let schedule = damping[level];
        let lambda_squared = damping_squared(0.0, schedule.sigma_threshold, schedule.lambda_max);
        self.reports[level] = LevelReport {
            sigma_min: 0.0,
            damping_squared: lambda_squared,
        };
        lambda_squared
    }

    /// One level with more active rows than the d free joints (rank-deficient by
    /// construction, σ_min = 0), solved in the free space spanned by the d columns of
    /// `self.free_basis`: B (A Aᵀ + λ²I)⁻¹ A r with A = (L⁻ᵀ B)ᵀ J_kᵀ, a D × D system
    /// (D ≥ d, padded with zero directions) instead of m × m. Returns its whitened torque.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn free_space_level<const D: usize>(
        &mut self,
        (level, mass, jacobian_rows, rhs, active, damping): (
            usize,
            &CholeskyFactor<N>,
            &[f64],
            &[f64],
            &[bool],
            &[LevelDamping],
        ),
        whitened_torque: &[f64; N],
        d: usize,
    ) -> [f64; N] {
        let range = self.level_range(level);
        let last = level + 1 == self.levels();
        let schedule = damping[level];
        let lambda_squared = self.report_free_space_level(level, damping);
        let taken_before = self.taken_count;
        // B and X = L⁻ᵀ B joint by joint (`basis[joint][t]`).
        let mut basis = [[0.0; D]; N];
        for t in 0..d {
            let column = &self.free_basis[t];
            for j in 0..N {
                basis[j][t] = column[j];
            }
        }
        let mut whitened_basis = basis;
        mass.backward_block(&mut whitened_basis);
        // v = L⁻ᵀ w, so J_k M⁻¹ Σ_{i<k} τ_i = Y_kᵀ w = J_k v.
        let mut coupling = *whitened_torque;
        mass.backward_in_place(&mut coupling);
        // A Aᵀ and A r, row by row of the level: a = Σ_j J_kj X[j].
        let mut gram = SMatrix::<f64, D, D>::zeros();
        let mut projected_rhs = SVector::<f64, D>::zeros();
        for row in range {
            if !active[row] {
                continue; // an inactive row is zero: it adds nothing
            }
            let jacobian_row = &jacobian_rows[row * N..(row + 1) * N];
            let mut right = rhs[row];
            let mut reduced = SVector::<f64, D>::zeros();
            let (row_lo, row_hi) = self.row_support[row];
            for j in row_lo..row_hi {
                let value = jacobian_row[j];
                if value != 0.0 {
                    right -= value * coupling[j];
                    for t in 0..D {
                        reduced[t] += value * whitened_basis[j][t];
                    }
                }
            }
            for c in 0..D {
                for r in c..D {
                    gram[(r, c)] += reduced[r] * reduced[c];
                }
            }
            projected_rhs += reduced * right;
        }
        for c in 0..D {
            for r in (c + 1)..D {
                gram[(c, r)] = gram[(r, c)];
            }
        }
        let uniform = if last && lambda_squared > 0.0 {
            CholeskyFactor::<D>::new(&(gram + SMatrix::<f64, D, D>::identity() * lambda_squared))
        } else {
            None
        };
        let coefficients = if let Some(damped) = uniform {
            // u = (A Aᵀ + λ²I)⁻¹ A r: the last level protects no lower one.
            damped.solve(&projected_rhs)
        } else {
            // A Aᵀ = U diag(μ) Uᵀ: u = Σ_i U_i (U_iᵀ A r) / (μ_i + λ²(σ_i)), and the
            // directions B U_i of every σ_i above round-off go to Z.
            let own_scale = range_scale(mass, jacobian_rows, active, self.level_range(level));
            let lost = RANK_TOLERANCE * RANK_TOLERANCE * own_scale;
            let matrix = &mut self.mobility[..D * D];
            matrix.copy_from_slice(gram.as_slice());
            let values = &mut self.scratch[..D];
            symmetric_eigen_in_place(matrix, D, &mut self.eigen_vectors[..D * D], values);
            let mut coefficients = SVector::<f64, D>::zeros();
            for i in 0..D {
                let mu = values[i];
                if mu.is_nan() || mu <= lost {
                    continue; // lost, or a padding direction
                }
                let u = &self.eigen_vectors[i * D..(i + 1) * D];
                let denominator =
                    mu + damping_squared(mu.sqrt(), schedule.sigma_threshold, schedule.lambda_max);
                let projection: f64 = u.iter().zip(projected_rhs.iter()).map(|(a, b)| a * b).sum();
                let scale = projection / denominator;
                for t in 0..D {
                    coefficients[t] += u[t] * scale;
                }
            }
            if !last {
                for i in 0..D {
                    let mu = self.scratch[i];
                    if mu.is_nan() || mu <= lost {
                        continue;
                    }
                    let u = &self.eigen_vectors[i * D..(i + 1) * D];
                    let direction: [f64; N] =
                        std::array::from_fn(|j| (0..D).map(|t| basis[j][t] * u[t]).sum::<f64>());
                    self.take_orthogonalised(direction, (0, N));
                }
            }
            coefficients
        };
        // B u, re-projected onto range(P_k): B ⊥ Z only to the round-off of the pivoted
        // Cholesky, which the levels above would otherwise feel.
        let mut level_whitened = [0.0; N];
        for j in 0..N {
            let mut value = 0.0;
            for t in 0..D {
                value += basis[j][t] * coefficients[t];
            }
            level_whitened[j] = value;
        }
        let mut support = (0, N);
        project_out(
            &self.taken[..taken_before],
            &self.taken_support[..taken_before],
            &mut level_whitened,
            &mut support,
        );
        level_whitened
    }
}

/// tr(J_k M⁻¹ J_kᵀ) over the active rows of `rows`: a level's scale before projection.
fn range_scale<const N: usize>(
    mass: &CholeskyFactor<N>,
    jacobian_rows: &[f64],
    active: &[bool],
    rows: std::ops::Range<usize>,
) -> f64 {
    let mut scale = 0.0;
    for row in rows {
        if active[row] {
            let mut y = [0.0; N];
            y.copy_from_slice(&jacobian_rows[row * N..(row + 1) * N]);
            mass.forward_in_place(&mut y);
            scale += y.iter().map(|v| v * v).sum::<f64>();
        }
    }
    scale
}
