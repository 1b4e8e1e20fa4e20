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
//! - P_{k+1} = P_k − Ỹ_k Λ_k|prec Ỹ_kᵀ (the projector of levels 1..k).
//!
//! Every level's torque lies in range(L P_k), which every higher level's whitened
//! Jacobian is orthogonal to, so J_i M⁻¹ τ_k = Y_iᵀ P_k Y_k F_k = 0 for i < k whatever
//! F_k is: strictness holds also when a level is damped. A level whose projected Jacobian
//! loses rank (an algorithmic singularity, or a task that conflicts with a higher one)
//! is damped by the smooth DLS schedule of [`crate::damped_least_squares`] on its
//! σ_min(Ỹ_k) = √λ_min(Λ_k|prec⁻¹): Λ_k|prec ← (Ỹ_kᵀỸ_k + λ²I)⁻¹.
//!
//! Sizes: N joints (compile time), any number of levels of any row count (run time); the
//! workspace is allocated once by [`PrioritizedOperationalSpace::new`], and
//! [`PrioritizedOperationalSpace::solve`] allocates nothing.

#![allow(clippy::needless_range_loop)] // the index loops are the textbook formulas

use nalgebra::{SMatrix, SVector};

use crate::cholesky::{factor_in_place, forward_substitute, solve_in_place, CholeskyFactor};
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

/// How a level's force is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LevelMode {
    /// Full rank, σ_min above the threshold: F = Λ (…) with the Cholesky factor.
    Exact,
    /// The last level below the threshold: one λ² on every direction.
    Uniform,
    /// Below the threshold: Λ⁻¹ = V diag(μ) Vᵀ, each direction damped on its own σ_i.
    Directional,
}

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
    /// Y_k = L⁻¹ J_kᵀ of the current level, N × m column-major.
    whitened: Vec<f64>,
    /// Ỹ_k = P_k Y_k, N × m column-major.
    projected: Vec<f64>,
    /// Λ_k|prec⁻¹ (+ padding, + λ²), m × m, then its Cholesky factor.
    mobility: Vec<f64>,
    /// A copy of the undamped mobility for the σ_min iteration, m × m.
    mobility_factor: Vec<f64>,
    /// Right-hand side, then F_k (m).
    force: Vec<f64>,
    /// Scratch of length m.
    scratch: Vec<f64>,
    /// Eigenvectors V of a damped level's Λ⁻¹, m × m.
    eigen_vectors: Vec<f64>,
    /// The right-hand side kept while F is accumulated direction by direction (m).
    eigen_rhs: Vec<f64>,
    /// Scratch of length N·m: Z = Ỹ L_Λ⁻ᵀ for the projector update.
    basis: Vec<f64>,
    /// P_k, the whitened projector of the levels above (N × N).
    projector: SMatrix<f64, N, N>,
    /// Warm-start direction of each level's σ_min inverse iteration (stacked rows).
    sigma_direction: Vec<f64>,
    /// Whether each level's direction is warm.
    sigma_warm: Vec<bool>,
    /// Torque of each level τ_k (for tests and telemetry).
    level_torque: Vec<SVector<f64, N>>,
    /// σ_min and λ² of each level.
    reports: Vec<LevelReport>,
}

/// M⁻¹ products all go through the factor L of M; this is one whitened column of N.
fn whiten_column<const N: usize>(mass: &CholeskyFactor<N>, jacobian_row: &[f64], out: &mut [f64]) {
    out.copy_from_slice(jacobian_row);
    mass.forward_in_place(out);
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
        Ok(PrioritizedOperationalSpace {
            level_start,
            whitened: vec![0.0; N * widest],
            projected: vec![0.0; N * widest],
            mobility: vec![0.0; widest * widest],
            mobility_factor: vec![0.0; widest * widest],
            force: vec![0.0; widest],
            scratch: vec![0.0; widest],
            eigen_vectors: vec![0.0; widest * widest],
            eigen_rhs: vec![0.0; widest],
            basis: vec![0.0; N * widest],
            projector: SMatrix::identity(),
            sigma_direction: level_rows
                .iter()
                .flat_map(|&rows| std::iter::repeat_n(1.0 / (rows as f64).sqrt(), rows))
                .collect(),
            sigma_warm: vec![false; level_rows.len()],
            level_torque: vec![SVector::zeros(); level_rows.len()],
            reports: vec![LevelReport::default(); level_rows.len()],
        })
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

    /// τ_k of the last solve (0-based level).
    pub fn level_torque(&self, level: usize) -> &SVector<f64, N> {
        &self.level_torque[level]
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
        let mut whitened_torque = SVector::<f64, N>::zeros();
        self.projector = SMatrix::identity();
        let levels = self.levels();
        for level in 0..levels {
            let range = self.level_range(level);
            let m = range.len();
            let first = range.start;
            // Y_k = L⁻¹ J_kᵀ, one column per task row.
            for (column, row) in range.clone().enumerate() {
                whiten_column(
                    mass,
                    &jacobian_rows[row * N..(row + 1) * N],
                    &mut self.whitened[column * N..(column + 1) * N],
                );
            }
            // tr(Y_kᵀY_k) = tr(J_k M⁻¹ J_kᵀ): the level's scale before projection, against
            // which a projected direction counts as lost.
            let own_scale: f64 = self.whitened[..N * m].iter().map(|v| v * v).sum();
            let lost = RANK_TOLERANCE * RANK_TOLERANCE * own_scale;
            // Ỹ_k = P_k Y_k (P_1 = I).
            if level == 0 {
                self.projected[..N * m].copy_from_slice(&self.whitened[..N * m]);
            } else {
                // Column by column of P (contiguous, column-major): out = Σ_j P[:, j] y_j.
                let projector = self.projector.as_slice();
                for column in 0..m {
                    let y = &self.whitened[column * N..(column + 1) * N];
                    let out = &mut self.projected[column * N..(column + 1) * N];
                    out.fill(0.0);
                    for (j, &yj) in y.iter().enumerate() {
                        if yj == 0.0 {
                            continue;
                        }
                        let p_column = &projector[j * N..(j + 1) * N];
                        for (o, &p) in out.iter_mut().zip(p_column) {
                            *o += p * yj;
                        }
                    }
                }
            }
            // Λ_k|prec⁻¹ = Ỹ_kᵀ Ỹ_k (exactly symmetric: lower triangle mirrored).
            let mut trace = 0.0;
            for c in 0..m {
                for r in c..m {
                    let mut value = 0.0;
                    let a = &self.projected[r * N..(r + 1) * N];
                    let b = &self.projected[c * N..(c + 1) * N];
                    for j in 0..N {
                        value += a[j] * b[j];
                    }
                    self.mobility[c * m + r] = value;
                    self.mobility[r * m + c] = value;
                }
                trace += self.mobility[c * m + c];
            }
            // σ_min by inverse iteration on Λ⁻¹ with the inactive rows padded to a scale
            // above every eigenvalue (so they neither count nor couple), warm-started.
            let padding = trace.abs() + 1.0;
            let factor = &mut self.mobility_factor[..m * m];
            factor.copy_from_slice(&self.mobility[..m * m]);
            for row in 0..m {
                if !active[first + row] {
                    factor[row * m + row] = padding;
                }
            }
            let factored = factor_in_place(factor, m);
            let sigma_min = if factored {
                let direction = &mut self.sigma_direction[first..first + m];
                let iterations = if self.sigma_warm[level] {
                    WARM_ITERATIONS
                } else {
                    COLD_ITERATIONS
                };
                for _ in 0..iterations {
                    solve_in_place(factor, m, direction);
                    let norm = direction.iter().map(|v| v * v).sum::<f64>().sqrt();
                    if !(norm.is_finite() && norm > 0.0) {
                        direction
                            .iter_mut()
                            .for_each(|v| *v = 1.0 / (m as f64).sqrt());
                        break;
                    }
                    direction.iter_mut().for_each(|v| *v /= norm);
                }
                self.sigma_warm[level] = true;
                // Rayleigh quotient xᵀ Λ⁻¹ x ≥ λ_min: never under-estimates σ_min.
                let mut quotient = 0.0;
                for c in 0..m {
                    let mut value = if active[first + c] {
                        0.0
                    } else {
                        (padding - self.mobility[c * m + c]) * direction[c]
                    };
                    for r in 0..m {
                        value += self.mobility[c * m + r] * direction[r];
                    }
                    quotient += direction[c] * value;
                }
                quotient.max(0.0).sqrt()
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
            // Right-hand side ẍ_cmd − J̇q̇ − J_k M⁻¹ Σ_{i<k} τ_i, J_k M⁻¹ τ_i = Y_kᵀ Ỹ_i F_i.
            for row in 0..m {
                let y = &self.whitened[row * N..(row + 1) * N];
                let mut coupling = 0.0;
                for j in 0..N {
                    coupling += y[j] * whitened_torque[j];
                }
                self.force[row] = if active[first + row] {
                    rhs[first + row] - coupling
                } else {
                    0.0
                };
            }
            let last = level + 1 == levels;
            let mode = if factored && lambda_squared == 0.0 && sigma_min * sigma_min > lost {
                LevelMode::Exact
            } else if last && lambda_squared > 0.0 {
                LevelMode::Uniform
            } else {
                LevelMode::Directional
            };
            let mode = if mode == LevelMode::Uniform {
                // The last level protects no lower one: one λ² on every direction.
                let damped = &mut self.eigen_vectors[..m * m];
                damped.copy_from_slice(&self.mobility[..m * m]);
                for row in 0..m {
                    damped[row * m + row] += if active[first + row] {
                        lambda_squared
                    } else {
                        padding
                    };
                }
                if factor_in_place(damped, m) {
                    LevelMode::Uniform
                } else {
                    LevelMode::Directional
                }
            } else {
                mode
            };
            match mode {
                LevelMode::Exact => {
                    // F_k = Λ_k|prec (…), undamped.
                    solve_in_place(&self.mobility_factor[..m * m], m, &mut self.force[..m]);
                }
                LevelMode::Uniform => {
                    solve_in_place(&self.eigen_vectors[..m * m], m, &mut self.force[..m]);
                }
                LevelMode::Directional => {
                    // Λ⁻¹ = V diag(μ) Vᵀ; each direction damped by its own σ_i = √μ_i.
                    let values = &mut self.scratch[..m];
                    symmetric_eigen_in_place(
                        &mut self.mobility[..m * m],
                        m,
                        &mut self.eigen_vectors[..m * m],
                        values,
                    );
                    let rhs_k = &mut self.eigen_rhs[..m];
                    rhs_k.copy_from_slice(&self.force[..m]);
                    self.force[..m].iter_mut().for_each(|f| *f = 0.0);
                    for i in 0..m {
                        let mu = values[i].max(0.0);
                        let sigma = mu.sqrt();
                        let v = &self.eigen_vectors[i * m..(i + 1) * m];
                        if mu <= lost {
                            continue; // a lost direction: the level cannot act along it
                        }
                        let denominator = mu
                            + damping_squared(sigma, schedule.sigma_threshold, schedule.lambda_max);
                        let projection: f64 = v.iter().zip(rhs_k.iter()).map(|(a, b)| a * b).sum();
                        let scale = projection / denominator;
                        for r in 0..m {
                            self.force[r] += v[r] * scale;
                        }
                    }
                }
            }
            // τ_k = L Ỹ_k F_k.
            let mut level_whitened = SVector::<f64, N>::zeros();
            for column in 0..m {
                let f = self.force[column];
                let y = &self.projected[column * N..(column + 1) * N];
                for j in 0..N {
                    level_whitened[j] += y[j] * f;
                }
            }
            // Re-project onto range(P_k): removes the round-off that a damped level's
            // large force along nearly lost directions would carry into higher levels.
            if level > 0 {
                level_whitened = self.projector * level_whitened;
            }
            whitened_torque += level_whitened;
            self.level_torque[level] = mass.factor_times(&level_whitened);
            if last {
                continue;
            }
            // P_{k+1} = P_k − Ỹ_k (Λ_k|prec⁻¹)⁺ Ỹ_kᵀ, always with the undamped Λ so that
            // the lower levels stay exactly out of this level's way while its own force
            // is damped: Z = Ỹ_k L_Λ⁻ᵀ (Z Zᵀ = Ỹ_k Λ_k|prec Ỹ_kᵀ) at full rank, else the
            // unit directions u_i = Ỹ_k v_i / σ_i of every σ_i above round-off.
            let basis_columns = if mode == LevelMode::Exact {
                for j in 0..N {
                    let row = &mut self.scratch[..m];
                    for c in 0..m {
                        row[c] = self.projected[c * N + j];
                    }
                    forward_substitute(&self.mobility_factor[..m * m], m, row);
                    for c in 0..m {
                        self.basis[c * N + j] = row[c];
                    }
                }
                m
            } else {
                let values = &self.scratch[..m];
                let mut kept = 0;
                for i in 0..m {
                    if values[i].is_nan() || values[i] <= lost {
                        continue;
                    }
                    let inverse_sigma = 1.0 / values[i].sqrt();
                    let v = &self.eigen_vectors[i * m..(i + 1) * m];
                    for j in 0..N {
                        let mut value = 0.0;
                        for c in 0..m {
                            value += self.projected[c * N + j] * v[c];
                        }
                        self.basis[kept * N + j] = value * inverse_sigma;
                    }
                    kept += 1;
                }
                kept
            };
            let projector = self.projector.as_mut_slice();
            for c in 0..basis_columns {
                let z = &self.basis[c * N..(c + 1) * N];
                for (col, &zc) in z.iter().enumerate() {
                    if zc == 0.0 {
                        continue;
                    }
                    let p_column = &mut projector[col * N..(col + 1) * N];
                    for (p, &zr) in p_column.iter_mut().zip(z) {
                        *p -= zr * zc;
                    }
                }
            }
        }
        let tau = mass.factor_times(&whitened_torque);
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(ControlError::NonFiniteModel("hierarchy torque"));
        }
        Ok(tau)
    }
}
