//! Physical identities of the compiled generated code of a kinematic tree (the 14-DOF
//! spatial tree with three task frames), independent of Pinocchio:
//! M symmetric positive definite with structural zeros between branches,
//! M·FD(q, q̇, τ) + c + g = τ and ID(q, q̇, FD(q, q̇, τ)) = τ to 1e-12 relative,
//! q̇ᵀ(Ṁ − 2C)q̇ = 0, every frame's J = ∂FK/∂q, J̇q̇ = J̇·q̇, and `tree_terms` equal to
//! the separate functions bit for bit.

// Index loops mirror the matrix notation of the identities being checked.
#![allow(clippy::needless_range_loop)]

mod support;

use robot_model::{Pose, RobotModel, TreeModel, TreeTerms};
use robots::spatial_tree::{Model, DOF, FRAMES, JOINT_PARENTS};
use support::Rng;

const STATES: usize = 100;

/// max_i |a_i − b_i| / max(1, max_i |b_i|).
fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn supports(ancestor: usize, mut joint: usize) -> bool {
    loop {
        if joint == ancestor {
            return true;
        }
        match JOINT_PARENTS[joint] {
            Some(parent) => joint = parent,
            None => return false,
        }
    }
}

fn mass_at(q: &[f64; DOF]) -> [[f64; DOF]; DOF] {
    let mut m = [[0.0; DOF]; DOF];
    Model.mass_matrix(q, &mut m);
    m
}

fn add(q: &[f64; DOF], dq: &[f64; DOF], h: f64) -> [f64; DOF] {
    let mut out = *q;
    out.iter_mut().zip(dq).for_each(|(x, d)| *x += h * d);
    out
}

#[test]
fn mass_matrix_is_spd_with_zeros_between_branches() {
    let mut rng = Rng(0x5eed_0001);
    let (mut coupled_pairs, mut branch_pairs) = (0, 0);
    for _ in 0..STATES {
        let q = rng.vector(2.5);
        let m = mass_at(&q);
        for i in 0..DOF {
            for j in 0..DOF {
                assert_eq!(m[i][j], m[j][i], "M symmetric at ({i}, {j})");
                if !supports(i, j) && !supports(j, i) {
                    assert_eq!(m[i][j], 0.0, "joints {i}, {j} on different branches");
                    branch_pairs += 1;
                } else if i != j {
                    coupled_pairs += 1;
                }
            }
        }
        // Positive definite: Cholesky succeeds.
        let mut l = [[0.0; DOF]; DOF];
        for i in 0..DOF {
            for j in 0..=i {
                let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                if i == j {
                    let d = m[i][i] - sum;
                    assert!(d > 0.0, "M not positive definite at q = {q:?}");
                    l[i][j] = d.sqrt();
                } else {
                    l[i][j] = (m[j][i] - sum) / l[j][j];
                }
            }
        }
    }
    assert!(coupled_pairs > 0 && branch_pairs > 0);
}

#[test]
fn forward_and_inverse_dynamics_are_inverse_and_match_the_equation_of_motion() {
    let mut rng = Rng(0x5eed_0002);
    let (mut worst_eom, mut worst_round_trip) = (0.0_f64, 0.0_f64);
    for _ in 0..STATES {
        let (q, dq, tau) = (rng.vector(2.5), rng.vector(2.0), rng.vector(20.0));
        let mut ddq = [0.0; DOF];
        Model.forward_dynamics(&q, &dq, &tau, &mut ddq);
        let m = mass_at(&q);
        let (mut c, mut g) = ([0.0; DOF], [0.0; DOF]);
        Model.coriolis(&q, &dq, &mut c);
        Model.gravity(&q, &mut g);
        let eom: Vec<f64> = (0..DOF)
            .map(|r| (0..DOF).map(|k| m[k][r] * ddq[k]).sum::<f64>() + c[r] + g[r])
            .collect();
        worst_eom = worst_eom.max(relative_error(&eom, &tau));
        let mut back = [0.0; DOF];
        Model.inverse_dynamics(&q, &dq, &ddq, &mut back);
        worst_round_trip = worst_round_trip.max(relative_error(&back, &tau));
    }
    assert!(worst_eom <= 1e-12, "M·FD + c + g vs τ: {worst_eom:e}");
    assert!(
        worst_round_trip <= 1e-12,
        "ID(FD(τ)) vs τ: {worst_round_trip:e}"
    );
}

#[test]
fn generated_forward_dynamics_matches_the_dense_default() {
    // The trait's default FD (dense Cholesky of M) against the generated sparse LᵀDL.
    struct Dense;
    impl RobotModel<DOF> for Dense {
        const NAME: &'static str = "dense";
        const JOINT_NAMES: [&'static str; DOF] = robots::spatial_tree::JOINT_NAMES;
        const JOINT_TYPES: [robot_model::JointType; DOF] = robots::spatial_tree::JOINT_TYPES;
        const JOINT_LIMITS: [robot_model::JointLimit; DOF] = robots::spatial_tree::JOINT_LIMITS;
        const GRAVITY: [f64; 3] = robots::spatial_tree::GRAVITY;
        fn forward_kinematics(&self, q: &[f64; DOF], pose: &mut Pose) {
            Model.forward_kinematics(q, pose)
        }
        fn jacobian(&self, q: &[f64; DOF], j: &mut [[f64; 6]; DOF]) {
            Model.jacobian(q, j)
        }
        fn jacobian_derivative(&self, q: &[f64; DOF], dq: &[f64; DOF], j: &mut [[f64; 6]; DOF]) {
            Model.jacobian_derivative(q, dq, j)
        }
        fn jacobian_dot_qdot(&self, q: &[f64; DOF], dq: &[f64; DOF], out: &mut [f64; 6]) {
            Model.jacobian_dot_qdot(q, dq, out)
        }
        fn mass_matrix(&self, q: &[f64; DOF], m: &mut [[f64; DOF]; DOF]) {
            Model.mass_matrix(q, m)
        }
        fn coriolis(&self, q: &[f64; DOF], dq: &[f64; DOF], c: &mut [f64; DOF]) {
            Model.coriolis(q, dq, c)
        }
        fn gravity(&self, q: &[f64; DOF], g: &mut [f64; DOF]) {
            Model.gravity(q, g)
        }
        fn terms(&self, q: &[f64; DOF], dq: &[f64; DOF], t: &mut robot_model::Terms<DOF>) {
            Model.terms(q, dq, t)
        }
    }
    let mut rng = Rng(0x5eed_0003);
    for _ in 0..STATES {
        let (q, dq, tau) = (rng.vector(2.5), rng.vector(2.0), rng.vector(20.0));
        let (mut sparse, mut dense) = ([0.0; DOF], [0.0; DOF]);
        Model.forward_dynamics(&q, &dq, &tau, &mut sparse);
        Dense.forward_dynamics(&q, &dq, &tau, &mut dense);
        let error = relative_error(&sparse, &dense);
        assert!(error <= 1e-10, "sparse vs dense FD: {error:e}");
    }
}

#[test]
fn coriolis_is_consistent_with_the_mass_matrix_rate() {
    // q̇ᵀ(Ṁ − 2C)q̇ = 0 with Cq̇ = c: q̇ᵀṀq̇ = 2 q̇ᵀc, Ṁ by central differences along q̇.
    let mut rng = Rng(0x5eed_0004);
    let h = 1e-6;
    for _ in 0..STATES {
        let (q, dq) = (rng.vector(2.5), rng.vector(2.0));
        let (plus, minus) = (mass_at(&add(&q, &dq, h)), mass_at(&add(&q, &dq, -h)));
        let mut quadratic = 0.0;
        for i in 0..DOF {
            for j in 0..DOF {
                quadratic += dq[i] * (plus[j][i] - minus[j][i]) / (2.0 * h) * dq[j];
            }
        }
        let mut c = [0.0; DOF];
        Model.coriolis(&q, &dq, &mut c);
        let twice_power: f64 = 2.0 * (0..DOF).map(|i| dq[i] * c[i]).sum::<f64>();
        let scale = 1f64.max(quadratic.abs());
        assert!(
            (quadratic - twice_power).abs() <= 1e-6 * scale,
            "q̇ᵀṀq̇ = {quadratic:e} vs 2q̇ᵀc = {twice_power:e}"
        );
    }
}

#[test]
fn every_frame_jacobian_is_the_derivative_of_its_pose() {
    let mut rng = Rng(0x5eed_0005);
    let h = 1e-6;
    for _ in 0..20 {
        let q = rng.vector(2.5);
        let mut jacobians = [[[0.0; 6]; DOF]; FRAMES];
        Model.frames_jacobian(&q, &mut jacobians);
        for col in 0..DOF {
            let mut e = [0.0; DOF];
            e[col] = 1.0;
            let (mut plus, mut minus) = ([Pose::default(); FRAMES], [Pose::default(); FRAMES]);
            Model.frames_forward_kinematics(&add(&q, &e, h), &mut plus);
            Model.frames_forward_kinematics(&add(&q, &e, -h), &mut minus);
            for f in 0..FRAMES {
                for row in 0..3 {
                    let fd = (plus[f].position[row] - minus[f].position[row]) / (2.0 * h);
                    let j = jacobians[f][col][row];
                    assert!(
                        (j - fd).abs() <= 1e-7,
                        "frame {f} J[{col}][{row}] {j} vs {fd}"
                    );
                }
            }
        }
    }
}

#[test]
fn every_frame_jacobian_dot_qdot_is_jdot_times_qdot() {
    let mut rng = Rng(0x5eed_0006);
    for _ in 0..STATES {
        let (q, dq) = (rng.vector(2.5), rng.vector(2.0));
        let mut jdot = [[[0.0; 6]; DOF]; FRAMES];
        let mut jdqd = [[0.0; 6]; FRAMES];
        Model.frames_jacobian_derivative(&q, &dq, &mut jdot);
        Model.frames_jacobian_dot_qdot(&q, &dq, &mut jdqd);
        for f in 0..FRAMES {
            // v = J q̇ ⇒ a = J̇ q̇ + J q̈: at q̈ = 0 the classical acceleration is J̇·q̇.
            let mut product = [0.0; 6];
            for col in 0..DOF {
                for row in 0..6 {
                    product[row] += jdot[f][col][row] * dq[col];
                }
            }
            let error = relative_error(&product, &jdqd[f]);
            assert!(error <= 1e-10, "frame {f}: J̇·q̇ vs J̇q̇ {error:e}");
        }
    }
}

#[test]
fn tree_terms_equal_the_separate_functions() {
    let mut rng = Rng(0x5eed_0007);
    for _ in 0..10 {
        let (q, dq) = (rng.vector(2.5), rng.vector(2.0));
        let mut terms = TreeTerms::<DOF, FRAMES>::default();
        Model.tree_terms(&q, &dq, &mut terms);
        let mut poses = [Pose::default(); FRAMES];
        Model.frames_forward_kinematics(&q, &mut poses);
        assert_eq!(terms.poses, poses);
        let mut jacobians = [[[0.0; 6]; DOF]; FRAMES];
        Model.frames_jacobian(&q, &mut jacobians);
        assert_eq!(terms.jacobians, jacobians);
        assert_eq!(terms.mass_matrix, mass_at(&q));
        // The primary frame of RobotModel is frame 0.
        let mut pose = Pose::default();
        Model.forward_kinematics(&q, &mut pose);
        assert_eq!(pose, poses[0]);
    }
}
