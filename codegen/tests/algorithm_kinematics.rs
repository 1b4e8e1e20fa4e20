//! Kinematics on random chains: FK against a naive product of homogeneous transforms,
//! J against finite differences of FK, J̇ against finite differences of J along q̇,
//! J̇q̇ against J̇·q̇ and the second derivative of the tip path at q̈ = 0.

mod algorithm_support;

use algorithm_support::*;
use codegen::algorithm::{AlgorithmError, ChainModel, Configuration};
use codegen::derive::derive;

const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
const CHAINS: u64 = 25;
const STATES: usize = 8;

/// Runs `check(chain, q, dq)` on CHAINS · STATES random states (200).
fn for_random_states(seed: u64, mut check: impl FnMut(&urdf_model::Chain, &[f64], &[f64])) {
    let mut rng = Rng::new(seed);
    for c in 0..CHAINS {
        let dof = 1 + (c as usize % 7);
        let chain = random_chain(&mut rng, dof);
        for _ in 0..STATES {
            let q = rng.vec(dof, -3.0, 3.0);
            let dq = rng.vec(dof, -2.0, 2.0);
            check(&chain, &q, &dq);
        }
    }
}

#[test]
fn forward_kinematics_matches_naive_homogeneous_product() {
    for_random_states(1, |chain, q, dq| {
        let t = terms(chain, q, dq, GRAVITY);
        let (r, p) = naive_tip(chain, q);
        assert_close("position", &t.position, &p, 1e-12);
        let naive_columns: Vec<f64> = (0..3)
            .flat_map(|c| (0..3).map(move |row| r[row][c]))
            .collect();
        assert_close("rotation", &flat(&t.rotation), &naive_columns, 1e-12);
    });
}

#[test]
fn jacobian_matches_finite_differences_of_forward_kinematics() {
    let h = 1e-6;
    for_random_states(2, |chain, q, dq| {
        let t = terms(chain, q, dq, GRAVITY);
        for (i, column) in t.jacobian.iter().enumerate() {
            let (r_plus, p_plus) = naive_tip(chain, &nudge(q, i, h));
            let (r_minus, p_minus) = naive_tip(chain, &nudge(q, i, -h));
            let (r, _) = naive_tip(chain, q);
            let linear: Vec<f64> = (0..3)
                .map(|k| (p_plus[k] - p_minus[k]) / (2.0 * h))
                .collect();
            let angular = omega_from(&mat_diff(&r_plus, &r_minus, h), &r);
            assert_close("J linear", &column[..3], &linear, 1e-8);
            assert_close("J angular", &column[3..], &angular, 1e-8);
        }
    });
}

#[test]
fn jacobian_derivative_matches_finite_differences_along_velocity() {
    let h = 1e-6;
    for_random_states(3, |chain, q, dq| {
        let t = terms(chain, q, dq, GRAVITY);
        let plus = terms(chain, &offset(q, dq, h), dq, GRAVITY);
        let minus = terms(chain, &offset(q, dq, -h), dq, GRAVITY);
        let fd: Vec<f64> = flat(&plus.jacobian)
            .iter()
            .zip(flat(&minus.jacobian))
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        assert_close("J̇", &flat(&t.jacobian_derivative), &fd, 1e-7);
    });
}

#[test]
fn jacobian_dot_qdot_equals_jacobian_derivative_times_velocity() {
    for_random_states(4, |chain, q, dq| {
        let t = terms(chain, q, dq, GRAVITY);
        let product: Vec<f64> = (0..6)
            .map(|row| {
                t.jacobian_derivative
                    .iter()
                    .zip(dq)
                    .map(|(col, v)| col[row] * v)
                    .sum()
            })
            .collect();
        assert_close("J̇q̇", &t.jacobian_dot_qdot, &product, 1e-12);
    });
}

#[test]
fn jacobian_dot_qdot_is_the_tip_acceleration_along_a_path_with_zero_joint_acceleration() {
    // q(t) = q + t q̇: p̈ by a second difference of the naive FK, ω̇ by a first
    // difference of ω(t) = J_ω(q(t)) q̇ (itself checked against FK above).
    let h = 1e-4;
    for_random_states(5, |chain, q, dq| {
        let t = terms(chain, q, dq, GRAVITY);
        let (_, p_plus) = naive_tip(chain, &offset(q, dq, h));
        let (_, p_mid) = naive_tip(chain, q);
        let (_, p_minus) = naive_tip(chain, &offset(q, dq, -h));
        let p_ddot: Vec<f64> = (0..3)
            .map(|k| (p_plus[k] - 2.0 * p_mid[k] + p_minus[k]) / (h * h))
            .collect();
        assert_close("p̈", &t.jacobian_dot_qdot[..3], &p_ddot, 1e-5);
        let omega = |qq: &[f64]| -> Vec<f64> {
            let tt = terms(chain, qq, dq, GRAVITY);
            (3..6)
                .map(|row| tt.jacobian.iter().zip(dq).map(|(c, v)| c[row] * v).sum())
                .collect()
        };
        let k = 1e-6;
        let (w_plus, w_minus) = (omega(&offset(q, dq, k)), omega(&offset(q, dq, -k)));
        let omega_dot: Vec<f64> = (0..3)
            .map(|r| (w_plus[r] - w_minus[r]) / (2.0 * k))
            .collect();
        assert_close("ω̇", &t.jacobian_dot_qdot[3..], &omega_dot, 1e-7);
    });
}

#[test]
fn prismatic_only_chain_has_constant_orientation_and_axis_columns() {
    let mut rng = Rng::new(6);
    let mut chain = random_chain(&mut rng, 4);
    for joint in &mut chain.joints {
        joint.kind = urdf_model::ChainJointKind::Prismatic;
    }
    for _ in 0..100 {
        let q = rng.vec(4, -1.0, 1.0);
        let dq = rng.vec(4, -1.0, 1.0);
        let t = terms(&chain, &q, &dq, GRAVITY);
        let t0 = terms(&chain, &[0.0; 4], &dq, GRAVITY);
        assert_close("rotation", &flat(&t.rotation), &flat(&t0.rotation), 1e-14);
        for column in &t.jacobian {
            assert_close("angular", &column[3..], &[0.0; 3], 0.0);
            assert!((norm([column[0], column[1], column[2]]) - 1.0).abs() < 1e-12);
        }
        assert_close("J̇", &flat(&t.jacobian_derivative), &[0.0; 24], 0.0);
        assert_close("J̇q̇", &t.jacobian_dot_qdot, &[0.0; 6], 0.0);
    }
}

#[test]
fn chain_without_joints_gives_the_tip_transform() {
    let mut rng = Rng::new(7);
    let chain = random_chain(&mut rng, 0);
    let t = terms(&chain, &[], &[], GRAVITY);
    assert_close(
        "position",
        &t.position,
        &chain.frames[0].offset.translation,
        0.0,
    );
    assert!(t.jacobian.is_empty() && t.mass_matrix.is_empty() && t.gravity.is_empty());
}

#[test]
fn wrong_state_lengths_are_typed_errors() {
    let mut rng = Rng::new(8);
    let chain = random_chain(&mut rng, 3);
    assert_eq!(
        derive(&chain, &[0.0; 2], &[0.0; 3], GRAVITY).err(),
        Some(AlgorithmError::Length {
            what: "q",
            expected: 3,
            found: 2
        })
    );
    assert_eq!(
        derive(&chain, &[0.0; 3], &[0.0; 4], GRAVITY).err(),
        Some(AlgorithmError::Length {
            what: "dq",
            expected: 3,
            found: 4
        })
    );
    let model = ChainModel::<f64>::new(&chain);
    let config = match Configuration::new(&model, &[0.0; 3]) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    assert!(codegen::algorithm::inverse_dynamics(&config, &[0.0; 3], &[0.0; 1], GRAVITY).is_err());
}
