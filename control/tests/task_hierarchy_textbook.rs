//! The hierarchy solver (`PrioritizedOperationalSpace::solve`: whitened coordinates, an
//! implicit projector I − Z Zᵀ, the free-space solve of levels with more rows than joints
//! left, M factored inside its envelope) against the textbook Sentis–Khatib recursion
//! written out with dense nalgebra matrices: N_1 = I, J_k|prec = J_k N_k,
//! Λ_k|prec⁻¹ = J_k|prec M⁻¹ J_k|precᵀ, τ_k = J_k|precᵀ F_k,
//! N_{k+1} = N_k − M⁻¹ J_k|precᵀ (Λ_k|prec⁻¹)⁺ J_k|prec.
//!
//! Random SPD mass matrices with the block pattern of a tree (a lone joint and two
//! 4-joint branches on a fixed base) and random task rows on the branches: a full-rank
//! level per branch, a joint-limit level with inactive rows, a level asking for more rows
//! than joints are left (damped direction by direction, not last), and a whole posture
//! last (more rows than joints left, one λ²).

mod hierarchy_common;

use control::cholesky::CholeskyFactor;
use control::{LevelDamping, PrioritizedOperationalSpace};
use hierarchy_common::XorShift;
use nalgebra::{DMatrix, DVector, SMatrix, SymmetricEigen};

const N: usize = 9;
/// Joint 0 alone, joints 1–4 one branch, 5–8 the other (depth-first, parents first).
const PARENTS: [Option<usize>; N] = [
    None,
    None,
    Some(1),
    Some(2),
    Some(3),
    None,
    Some(5),
    Some(6),
    Some(7),
];
const BRANCH_A: std::ops::Range<usize> = 1..5;
const BRANCH_B: std::ops::Range<usize> = 5..9;

/// A random SPD matrix that is zero between joints of different branches.
fn tree_mass(rng: &mut XorShift) -> SMatrix<f64, N, N> {
    let mut factor = SMatrix::<f64, N, N>::zeros();
    for block in [0..1, BRANCH_A, BRANCH_B] {
        for i in block.clone() {
            for j in block.clone() {
                factor[(i, j)] = rng.symmetric(1.0);
            }
        }
    }
    factor * factor.transpose() + SMatrix::identity() * 0.5
}

/// One task row on `joints` (random), zero elsewhere.
fn row_on(rng: &mut XorShift, joints: std::ops::Range<usize>) -> [f64; N] {
    let mut row = [0.0; N];
    for j in joints {
        row[j] = rng.symmetric(1.0);
    }
    row
}

fn unit_row(joint: usize, scale: f64) -> [f64; N] {
    let mut row = [0.0; N];
    row[joint] = scale;
    row
}

/// λ² of the DLS schedule (the single-task formula, written out again).
fn schedule(sigma: f64, damping: &LevelDamping) -> f64 {
    if sigma >= damping.sigma_threshold {
        0.0
    } else {
        let ratio = sigma / damping.sigma_threshold;
        damping.lambda_max.powi(2) * (1.0 - ratio * ratio).powi(2)
    }
}

/// The textbook recursion: the torque of every level.
fn textbook(
    mass: &DMatrix<f64>,
    levels: &[Vec<([f64; N], f64, bool)>],
    damping: &[LevelDamping],
) -> Vec<DVector<f64>> {
    let mass_inverse = mass.clone().try_inverse().expect("SPD");
    let mut nullspace = DMatrix::<f64>::identity(N, N);
    let mut total = DVector::<f64>::zeros(N);
    let mut torques = Vec::new();
    for (k, level) in levels.iter().enumerate() {
        let rows: Vec<_> = level.iter().filter(|(_, _, active)| *active).collect();
        let m = rows.len();
        let jacobian = DMatrix::from_fn(m, N, |r, c| rows[r].0[c]);
        let commanded = DVector::from_fn(m, |r, _| rows[r].1);
        let projected = &jacobian * &nullspace;
        let mobility = &projected * &mass_inverse * projected.transpose();
        let mobility = (&mobility + mobility.transpose()) * 0.5;
        let right = &commanded - &jacobian * &mass_inverse * &total;
        let own_scale = (&jacobian * &mass_inverse * jacobian.transpose()).trace();
        let lost = 1e-12 * own_scale;
        let eigen = SymmetricEigen::new(mobility.clone());
        let sigma_min = eigen.eigenvalues.min().max(0.0).sqrt();
        let full_rank = m <= N && eigen.eigenvalues.min() > lost;
        let last = k + 1 == levels.len();
        let lambda_squared = schedule(if full_rank { sigma_min } else { 0.0 }, &damping[k]);
        let force = if full_rank && lambda_squared == 0.0 {
            mobility.clone().try_inverse().expect("full rank") * &right
        } else if last && lambda_squared > 0.0 {
            (mobility.clone() + DMatrix::identity(m, m) * lambda_squared)
                .try_inverse()
                .expect("damped")
                * &right
        } else {
            let mut force = DVector::zeros(m);
            for (i, &mu) in eigen.eigenvalues.iter().enumerate() {
                if mu > lost {
                    let v = eigen.eigenvectors.column(i);
                    force += v * (v.dot(&right) / (mu + schedule(mu.sqrt(), &damping[k])));
                }
            }
            force
        };
        let torque = projected.transpose() * force;
        total += &torque;
        torques.push(torque);
        // (Λ⁻¹)⁺ over the directions above round-off, undamped.
        let mut pseudo_inverse = DMatrix::zeros(m, m);
        for (i, &mu) in eigen.eigenvalues.iter().enumerate() {
            if mu > lost {
                let v = eigen.eigenvectors.column(i);
                pseudo_inverse += v * v.transpose() / mu;
            }
        }
        nullspace -= &mass_inverse * projected.transpose() * pseudo_inverse * &projected;
    }
    torques
}

#[test]
fn the_solver_equals_the_textbook_recursion_on_random_tree_states() {
    let mut rng = XorShift(41);
    let damping = [LevelDamping {
        sigma_threshold: 1e-3,
        lambda_max: 0.05,
    }; 5];
    let level_rows = [4, 2, 4, 3, N];
    let mut solver = PrioritizedOperationalSpace::<N>::new(&level_rows).expect("valid");
    let envelope = CholeskyFactor::<N>::tree_envelope(&PARENTS);
    assert_eq!(envelope, [0, 1, 1, 1, 1, 5, 5, 5, 5]);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let mass = tree_mass(&mut rng);
        let r = &mut rng;
        let levels: Vec<Vec<([f64; N], f64, bool)>> = vec![
            // Level 1: three rows on branch A and one on joint 0 (one joint of A left).
            vec![
                (row_on(r, BRANCH_A), r.symmetric(5.0), true),
                (row_on(r, BRANCH_A), r.symmetric(5.0), true),
                (row_on(r, BRANCH_A), r.symmetric(5.0), true),
                (row_on(r, 0..1), r.symmetric(5.0), true),
            ],
            // Level 2: two rows on branch B (two of its joints left).
            vec![
                (row_on(r, BRANCH_B), r.symmetric(5.0), true),
                (row_on(r, BRANCH_B), r.symmetric(5.0), true),
            ],
            // Level 3: joint-limit rows, one of four active (row space, padded).
            vec![
                (unit_row(6, 1.0), r.symmetric(5.0), true),
                (unit_row(3, 0.0), 0.0, false),
                (unit_row(7, 0.0), 0.0, false),
                (unit_row(8, 0.0), 0.0, false),
            ],
            // Level 4: three rows on branch A, with one joint left on A and one on B:
            // more active rows than free joints, not last; it reaches only A's direction.
            (0..3)
                .map(|_| (row_on(r, BRANCH_A), r.symmetric(5.0), true))
                .collect(),
            // Level 5: the whole posture, last, on the one joint of B still free.
            (0..N)
                .map(|j| (unit_row(j, 0.7), r.symmetric(5.0), true))
                .collect(),
        ];
        let jacobian_rows: Vec<f64> = levels
            .iter()
            .flatten()
            .flat_map(|(row, _, _)| row.iter().copied())
            .collect();
        let rhs: Vec<f64> = levels.iter().flatten().map(|(_, r, _)| *r).collect();
        let active: Vec<bool> = levels.iter().flatten().map(|(_, _, a)| *a).collect();
        let expected = textbook(
            &DMatrix::from_column_slice(N, N, mass.as_slice()),
            &levels,
            &damping,
        );
        for factor in [
            CholeskyFactor::new(&mass).expect("SPD"),
            CholeskyFactor::new_in_envelope(&mass, &envelope).expect("SPD"),
        ] {
            let tau = solver
                .solve(&factor, &jacobian_rows, &rhs, &active, &damping)
                .expect("finite");
            let total: DVector<f64> = expected.iter().sum();
            let error = (DVector::from_column_slice(tau.as_slice()) - &total).norm() / total.norm();
            worst = worst.max(error);
            for (k, torque) in expected.iter().enumerate() {
                let ours = DVector::from_column_slice(solver.level_torque(k).as_slice());
                let level_error = (ours - torque).norm() / total.norm();
                assert!(
                    level_error <= 4.4e-10,
                    "level {} off by {level_error:e}",
                    k + 1
                );
            }
            let reports = solver.reports();
            assert_eq!(
                reports[3].sigma_min, 0.0,
                "level 4 has more rows than joints left"
            );
            assert_eq!(reports[4].damping_squared, 0.05f64.powi(2));
        }
    }
    println!("hierarchy vs textbook recursion: worst |tau - tau_textbook| / |tau| = {worst:.2e}");
    // docs/control.md: 4.4e-11.
    assert!(worst <= 4.4e-10, "worst relative error {worst:e}");
}
