//! Physical identities checked on the *compiled generated code* of the models in
//! `models/`, and its agreement with the numeric (f64) run of the same algorithms.
//!
//! Independent of Pinocchio: M symmetric positive definite, J = ∂FK/∂q, J̇ = dJ/dt along
//! q̇, J̇q̇ = J̇·q̇, c from the Lagrangian (c = Ṁq̇ − ½ ∂(q̇ᵀMq̇)/∂q), q̇ᵀ(Ṁ − 2C)q̇ = 0,
//! and the fused `terms` equal to the separate functions bit for bit.

// Index loops mirror the matrix notation of the identities being checked.
#![allow(clippy::needless_range_loop)]

mod support;

use robot_model::{Pose, RobotModel, Terms};
use support::Rng;

const STATES: usize = 100;

fn add<const N: usize>(q: &[f64; N], dq: &[f64; N], h: f64) -> [f64; N] {
    let mut out = *q;
    out.iter_mut().zip(dq).for_each(|(x, d)| *x += h * d);
    out
}

fn unit<const N: usize>(i: usize) -> [f64; N] {
    let mut e = [0.0; N];
    e[i] = 1.0;
    e
}

/// |a − b| ≤ tol·max(1, |a|, |b|).
fn assert_close(what: &str, a: f64, b: f64, tol: f64) {
    let scale = 1f64.max(a.abs()).max(b.abs());
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a:e} vs {b:e} (difference {:e}, tolerance {:e})",
        (a - b).abs(),
        tol * scale
    );
}

fn pose_at<R: RobotModel<N>, const N: usize>(model: &R, q: &[f64; N]) -> Pose {
    let mut pose = Pose::default();
    model.forward_kinematics(q, &mut pose);
    pose
}

fn jacobian_at<R: RobotModel<N>, const N: usize>(model: &R, q: &[f64; N]) -> [[f64; 6]; N] {
    let mut j = [[0.0; 6]; N];
    model.jacobian(q, &mut j);
    j
}

fn mass_at<R: RobotModel<N>, const N: usize>(model: &R, q: &[f64; N]) -> [[f64; N]; N] {
    let mut m = [[0.0; N]; N];
    model.mass_matrix(q, &mut m);
    m
}

/// Cholesky succeeds ⇔ the symmetric matrix is positive definite.
fn is_positive_definite<const N: usize>(m: &[[f64; N]; N]) -> bool {
    let mut l = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = m[i][i] - sum;
                if d <= 0.0 {
                    return false;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (m[j][i] - sum) / l[j][j];
            }
        }
    }
    true
}

fn check_identities<R: RobotModel<N>, const N: usize>(model: R, seed: u64) {
    let mut rng = Rng(seed);
    let h = 1e-6;
    for _ in 0..STATES {
        let q = rng.vector::<N>(3.0);
        let dq = rng.vector::<N>(2.0);

        // Fused terms equal the separate functions exactly.
        let mut terms = Terms::<N>::default();
        model.terms(&q, &dq, &mut terms);
        let pose = pose_at(&model, &q);
        let j = jacobian_at(&model, &q);
        let m = mass_at(&model, &q);
        let (mut c, mut g, mut jdqd) = ([0.0; N], [0.0; N], [0.0; 6]);
        model.coriolis(&q, &dq, &mut c);
        model.gravity(&q, &mut g);
        model.jacobian_dot_qdot(&q, &dq, &mut jdqd);
        assert_eq!(terms.position, pose.position);
        assert_eq!(terms.rotation, pose.rotation);
        assert_eq!(terms.jacobian, j);
        assert_eq!(terms.mass_matrix, m);
        assert_eq!(terms.coriolis, c);
        assert_eq!(terms.gravity, g);
        assert_eq!(terms.jacobian_dot_qdot, jdqd);

        // M symmetric positive definite.
        for a in 0..N {
            for b in 0..N {
                assert_eq!(m[a][b], m[b][a], "M not symmetric at ({a}, {b})");
            }
        }
        assert!(
            is_positive_definite(&m),
            "M not positive definite at q = {q:?}"
        );

        // J = ∂FK/∂q: linear rows from ∂p/∂qᵢ, angular rows from ∂R/∂qᵢ Rᵀ = [ω]×.
        for i in 0..N {
            let plus = pose_at(&model, &add(&q, &unit(i), h));
            let minus = pose_at(&model, &add(&q, &unit(i), -h));
            for r in 0..3 {
                let dp = (plus.position[r] - minus.position[r]) / (2.0 * h);
                assert_close(&format!("J[{r}][{i}] vs FD of p"), j[i][r], dp, 1e-7);
            }
            // dR = (R+ − R−)/2h; [ω]× = dR·Rᵀ; ω = (W[2][1], W[0][2], W[1][0]).
            let r_of = |p: &Pose, row: usize, col: usize| p.rotation[col][row];
            let w = |a: usize, b: usize| -> f64 {
                (0..3)
                    .map(|k| {
                        (r_of(&plus, a, k) - r_of(&minus, a, k)) / (2.0 * h) * r_of(&pose, b, k)
                    })
                    .sum()
            };
            let omega = [w(2, 1), w(0, 2), w(1, 0)];
            for r in 0..3 {
                assert_close(
                    &format!("J[{}][{i}] vs FD of R", r + 3),
                    j[i][r + 3],
                    omega[r],
                    1e-7,
                );
            }
        }

        // J̇ = dJ/dt along q̇, and J̇q̇ = J̇·q̇.
        let mut jd = [[0.0; 6]; N];
        model.jacobian_derivative(&q, &dq, &mut jd);
        let j_plus = jacobian_at(&model, &add(&q, &dq, h));
        let j_minus = jacobian_at(&model, &add(&q, &dq, -h));
        for col in 0..N {
            for r in 0..6 {
                let fd = (j_plus[col][r] - j_minus[col][r]) / (2.0 * h);
                assert_close(&format!("J̇[{r}][{col}] vs FD of J"), jd[col][r], fd, 1e-6);
            }
        }
        for r in 0..6 {
            let product: f64 = (0..N).map(|col| jd[col][r] * dq[col]).sum();
            assert_close(&format!("J̇q̇[{r}] vs J̇·q̇"), jdqd[r], product, 1e-11);
        }

        // c = Ṁq̇ − ½ ∂(q̇ᵀMq̇)/∂q (Lagrangian), and q̇ᵀṀq̇ = 2 q̇ᵀc (Ṁ − 2C skew).
        let m_plus = mass_at(&model, &add(&q, &dq, h));
        let m_minus = mass_at(&model, &add(&q, &dq, -h));
        let mdot = |a: usize, b: usize| (m_plus[b][a] - m_minus[b][a]) / (2.0 * h);
        let kinetic = |qq: &[f64; N]| -> f64 {
            let mm = mass_at(&model, qq);
            (0..N)
                .map(|a| (0..N).map(|b| dq[a] * mm[b][a] * dq[b]).sum::<f64>())
                .sum()
        };
        let mut qdot_mdot_qdot = 0.0;
        for a in 0..N {
            let mdot_qdot: f64 = (0..N).map(|b| mdot(a, b) * dq[b]).sum();
            let grad =
                (kinetic(&add(&q, &unit(a), h)) - kinetic(&add(&q, &unit(a), -h))) / (2.0 * h);
            assert_close(
                &format!("c[{a}] vs Lagrangian"),
                c[a],
                mdot_qdot - 0.5 * grad,
                1e-6,
            );
            qdot_mdot_qdot += dq[a] * mdot_qdot;
        }
        let qdot_c: f64 = (0..N).map(|a| dq[a] * c[a]).sum();
        assert_close("q̇ᵀṀq̇ vs 2q̇ᵀc", qdot_mdot_qdot, 2.0 * qdot_c, 1e-6);
    }
}

/// The compiled generated code equals the numeric run of the same algorithms.
fn check_against_numeric<R: RobotModel<N>, const N: usize>(model: R, urdf_file: &str, seed: u64) {
    let path = format!("{}/../../models/{urdf_file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("models/ URDF is readable");
    let urdf = urdf_model::parse_urdf(&text).expect("models/ URDF is valid");
    let (chain, _) = urdf
        .chain(&urdf_model::ChainOptions::default())
        .expect("default chain exists");
    let mut rng = Rng(seed);
    for _ in 0..STATES {
        let q = rng.vector::<N>(3.0);
        let dq = rng.vector::<N>(2.0);
        let numeric =
            codegen::derive::derive(&chain, &q, &dq, R::GRAVITY).expect("lengths match the DOF");
        let mut terms = Terms::<N>::default();
        model.terms(&q, &dq, &mut terms);
        let mut jd = [[0.0; 6]; N];
        model.jacobian_derivative(&q, &dq, &mut jd);
        for r in 0..3 {
            assert_close("p", terms.position[r], numeric.position[r], 1e-12);
            for col in 0..3 {
                assert_close("R", terms.rotation[col][r], numeric.rotation[col][r], 1e-12);
            }
        }
        for col in 0..N {
            for r in 0..6 {
                assert_close("J", terms.jacobian[col][r], numeric.jacobian[col][r], 1e-12);
                assert_close("J̇", jd[col][r], numeric.jacobian_derivative[col][r], 1e-12);
            }
            for r in 0..N {
                assert_close(
                    "M",
                    terms.mass_matrix[col][r],
                    numeric.mass_matrix[col][r],
                    1e-12,
                );
            }
            assert_close("c", terms.coriolis[col], numeric.coriolis[col], 1e-12);
            assert_close("g", terms.gravity[col], numeric.gravity[col], 1e-12);
        }
        for r in 0..6 {
            assert_close(
                "J̇q̇",
                terms.jacobian_dot_qdot[r],
                numeric.jacobian_dot_qdot[r],
                1e-12,
            );
        }
    }
}

#[test]
fn two_link_identities() {
    check_identities(robots::two_link::Model, 1);
}

#[test]
fn planar_4dof_identities() {
    check_identities(robots::planar_4dof::Model, 2);
}

#[test]
fn arm7_identities() {
    check_identities(robots::arm7::Model, 3);
}

#[test]
fn two_link_matches_numeric_algorithms() {
    check_against_numeric(robots::two_link::Model, "two_link.urdf", 4);
}

#[test]
fn planar_4dof_matches_numeric_algorithms() {
    check_against_numeric(robots::planar_4dof::Model, "planar_4dof.urdf", 5);
}

#[test]
fn arm7_matches_numeric_algorithms() {
    check_against_numeric(robots::arm7::Model, "arm7.urdf", 6);
}

#[test]
fn constants_describe_the_urdf() {
    use robots::arm7;
    assert_eq!(arm7::DOF, 7);
    assert_eq!(arm7::JOINT_NAMES[0], "joint1");
    assert_eq!(arm7::GRAVITY, [0.0, 0.0, -9.81]);
    assert!(arm7::JOINT_LIMITS
        .iter()
        .all(|l| l.effort > 0.0 && l.lower < l.upper));
}

#[cfg(example_robot_data)]
#[test]
fn panda_identities() {
    check_identities(robots::panda::Model, 7);
}

#[cfg(example_robot_data)]
#[test]
fn ur5_identities() {
    check_identities(robots::ur5::Model, 8);
}

/// The third-party models are built only when EXAMPLE_ROBOT_DATA_DIR is set at build
/// time (the test command always sets it); their absence is a failure, not a silent
/// skip, unless `ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1` opts out explicitly.
#[cfg(not(example_robot_data))]
#[test]
fn third_party_models_are_built_unless_opted_out() {
    assert!(
        std::env::var("ALLOW_MISSING_EXAMPLE_ROBOT_DATA").is_ok_and(|v| v == "1"),
        "EXAMPLE_ROBOT_DATA_DIR was not set when the robots crate was built, so the Panda and \
         UR5 models were not generated: set it (`.venv/bin/python tests/repo_paths.py` prints \
         it) or opt out with ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1"
    );
}
