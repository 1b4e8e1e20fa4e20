//! Dynamics on random chains: M symmetric positive definite and equal to the kinetic
//! energy's Hessian in q̇ (energy from an independent naive FK), g the gradient of the
//! potential energy, c consistent with the Lagrangian, RNEA = M q̈ + c + g, and
//! Ṁ − 2C skew-symmetric with C from Christoffel symbols of finite-difference ∂M/∂q.

mod algorithm_support;

use algorithm_support::*;
use codegen::algorithm::{inverse_dynamics, ChainModel, Configuration};
use urdf_model::Chain;

const CHAINS: u64 = 25;
const STATES: usize = 8;

/// Runs `check(chain, q, dq, gravity)` on CHAINS · STATES random states (200).
fn for_random_states(seed: u64, mut check: impl FnMut(&Chain, &[f64], &[f64], [f64; 3])) {
    let mut rng = Rng::new(seed);
    for c in 0..CHAINS {
        let dof = 1 + (c as usize % 7);
        let chain = random_chain(&mut rng, dof);
        for _ in 0..STATES {
            let q = rng.vec(dof, -3.0, 3.0);
            let dq = rng.vec(dof, -2.0, 2.0);
            let gravity = [
                rng.range(-10.0, 10.0),
                rng.range(-10.0, 10.0),
                rng.range(-10.0, 10.0),
            ];
            check(&chain, &q, &dq, gravity);
        }
    }
}

/// M as entry (row, col).
fn m_at(m: &[Vec<f64>], row: usize, col: usize) -> f64 {
    m[col][row]
}

fn quadratic_form(m: &[Vec<f64>], v: &[f64]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| (0..n).map(|j| v[i] * m_at(m, i, j) * v[j]).sum::<f64>())
        .sum()
}

/// Cholesky factorisation succeeds (all pivots > 0) iff M is positive definite.
fn is_positive_definite(m: &[Vec<f64>]) -> bool {
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let pivot = m_at(m, i, i) - s;
                if pivot <= 0.0 {
                    return false;
                }
                l[i][i] = pivot.sqrt();
            } else {
                l[i][j] = (m_at(m, i, j) - s) / l[j][j];
            }
        }
    }
    true
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for_random_states(11, |chain, q, dq, g| {
        let m = terms(chain, q, dq, g).mass_matrix;
        let n = q.len();
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (m_at(&m, i, j), m_at(&m, j, i));
                assert!(
                    (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
                    "M[{i}][{j}] {a} vs {b}"
                );
            }
        }
        assert!(is_positive_definite(&m), "M not positive definite: {m:?}");
    });
}

#[test]
fn mass_matrix_gives_the_kinetic_energy_of_an_independent_forward_kinematics() {
    // T = Σ ½ m |ċ|² + ½ ωᵀ (R I_c Rᵀ) ω with ċ and ω from finite differences of the
    // naive body frames along q̇; must equal ½ q̇ᵀ M q̇.
    let h = 1e-6;
    for_random_states(12, |chain, q, dq, g| {
        let m = terms(chain, q, dq, g).mass_matrix;
        let frames = naive_body_frames(chain, q);
        let (plus, minus) = (offset(q, dq, h), offset(q, dq, -h));
        let (f_plus, f_minus) = (
            naive_body_frames(chain, &plus),
            naive_body_frames(chain, &minus),
        );
        let (c_plus, c_minus) = (
            naive_centres_of_mass(chain, &plus),
            naive_centres_of_mass(chain, &minus),
        );
        let mut energy = 0.0;
        for (i, joint) in chain.joints.iter().enumerate() {
            let body = &joint.body;
            let v: Vec<f64> = (0..3)
                .map(|k| (c_plus[i][k] - c_minus[i][k]) / (2.0 * h))
                .collect();
            let r = frames[i].0;
            let w = omega_from(&mat_diff(&f_plus[i].0, &f_minus[i].0, h), &r);
            let inertia_world = mat_mul(&r, &mat_mul(&body.inertia, &transpose(&r)));
            let iw = mat_vec(&inertia_world, w);
            let rotational: f64 = (0..3).map(|k| w[k] * iw[k]).sum();
            let translational: f64 = v.iter().map(|x| x * x).sum();
            energy += 0.5 * (body.mass * translational + rotational);
        }
        assert_close(
            "kinetic energy",
            &[0.5 * quadratic_form(&m, dq)],
            &[energy],
            1e-8,
        );
    });
}

#[test]
fn gravity_is_the_gradient_of_the_potential_energy() {
    let h = 1e-6;
    for_random_states(13, |chain, q, dq, g| {
        let potential = |qq: &[f64]| -> f64 {
            naive_centres_of_mass(chain, qq)
                .iter()
                .zip(&chain.joints)
                .map(|(c, joint)| -joint.body.mass * (g[0] * c[0] + g[1] * c[1] + g[2] * c[2]))
                .sum()
        };
        let gradient: Vec<f64> = (0..q.len())
            .map(|i| (potential(&nudge(q, i, h)) - potential(&nudge(q, i, -h))) / (2.0 * h))
            .collect();
        assert_close("g", &terms(chain, q, dq, g).gravity, &gradient, 1e-7);
    });
}

#[test]
fn coriolis_is_consistent_with_the_lagrangian() {
    // c = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, both derivatives by central differences of M.
    let h = 1e-6;
    for_random_states(14, |chain, q, dq, g| {
        let n = q.len();
        let t = terms(chain, q, dq, g);
        let m_of = |qq: &[f64]| terms(chain, qq, dq, g).mass_matrix;
        let (m_plus, m_minus) = (m_of(&offset(q, dq, h)), m_of(&offset(q, dq, -h)));
        let expected: Vec<f64> = (0..n)
            .map(|i| {
                let m_dot_dq: f64 = (0..n)
                    .map(|j| (m_at(&m_plus, i, j) - m_at(&m_minus, i, j)) / (2.0 * h) * dq[j])
                    .sum();
                let energy_gradient = (quadratic_form(&m_of(&nudge(q, i, h)), dq)
                    - quadratic_form(&m_of(&nudge(q, i, -h)), dq))
                    / (2.0 * h);
                m_dot_dq - 0.5 * energy_gradient
            })
            .collect();
        assert_close("c", &t.coriolis, &expected, 1e-7);
    });
}

#[test]
fn inverse_dynamics_equals_mass_matrix_times_acceleration_plus_bias() {
    let mut rng = Rng::new(15);
    for_random_states(16, |chain, q, dq, g| {
        let n = q.len();
        let ddq = rng.vec(n, -5.0, 5.0);
        let t = terms(chain, q, dq, g);
        let model = ChainModel::<f64>::new(chain);
        let tau = match Configuration::new(&model, q).map(|c| inverse_dynamics(&c, dq, &ddq, g)) {
            Ok(Ok(tau)) => tau,
            other => panic!("inverse dynamics failed: {other:?}"),
        };
        let expected: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| m_at(&t.mass_matrix, i, j) * ddq[j])
                    .sum::<f64>()
                    + t.coriolis[i]
                    + t.gravity[i]
            })
            .collect();
        assert_close("τ", &tau, &expected, 1e-10);
    });
}

#[test]
fn mass_matrix_derivative_minus_twice_christoffel_coriolis_is_skew() {
    // C_ij = Σ_k Γ_ijk q̇_k, Γ_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i); also C q̇ = c.
    let h = 1e-6;
    for_random_states(17, |chain, q, dq, g| {
        let n = q.len();
        let t = terms(chain, q, dq, g);
        let m_of = |qq: &[f64]| terms(chain, qq, dq, g).mass_matrix;
        let partial: Vec<Vec<Vec<f64>>> = (0..n)
            .map(|k| {
                let (p, m) = (m_of(&nudge(q, k, h)), m_of(&nudge(q, k, -h)));
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| (m_at(&p, i, j) - m_at(&m, i, j)) / (2.0 * h))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let c_matrix: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        (0..n)
                            .map(|k| {
                                0.5 * (partial[k][i][j] + partial[j][i][k] - partial[i][j][k])
                                    * dq[k]
                            })
                            .sum()
                    })
                    .collect()
            })
            .collect();
        let m_dot: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| (0..n).map(|k| partial[k][i][j] * dq[k]).sum())
                    .collect()
            })
            .collect();
        for i in 0..n {
            for j in 0..n {
                let a = m_dot[i][j] - 2.0 * c_matrix[i][j];
                let b = m_dot[j][i] - 2.0 * c_matrix[j][i];
                assert!(
                    (a + b).abs() <= 1e-6 * (1.0 + a.abs()),
                    "N[{i}][{j}] {a} + N[{j}][{i}] {b} ≠ 0"
                );
            }
        }
        let c_dq: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| c_matrix[i][j] * dq[j]).sum())
            .collect();
        assert_close("C q̇", &c_dq, &t.coriolis, 1e-7);
    });
}
