//! The f64 derivation against the textbook closed form of a planar two-link arm
//! (Spong, Hutchinson, Vidyasagar, Robot Modeling and Control, §7.4.2).

mod algorithm_support;

use algorithm_support::*;
use urdf_model::{Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, Transform};

const L1: f64 = 1.0;
const L2: f64 = 0.8;
const LC1: f64 = 0.45;
const LC2: f64 = 0.35;
const M1: f64 = 2.5;
const M2: f64 = 1.7;
const I1: f64 = 0.21;
const I2: f64 = 0.09;
const G0: f64 = 9.81;

fn link(name: &str, x: f64, mass: f64, lc: f64, izz: f64) -> ChainJoint {
    ChainJoint {
        parent: None,
        name: name.into(),
        child_link: format!("{name}_link"),
        kind: ChainJointKind::Revolute,
        parent_to_joint: Transform {
            translation: [x, 0.0, 0.0],
            ..Transform::IDENTITY
        },
        axis: [0.0, 0.0, 1.0],
        limit: ChainLimit {
            lower: -3.0,
            upper: 3.0,
            effort: 10.0,
            velocity: 2.0,
        },
        // Out-of-plane moments and products do not enter planar motion about z.
        body: RigidInertia {
            mass,
            com: [lc, 0.0, 0.0],
            inertia: [[0.05, 0.01, 0.0], [0.01, 0.07, 0.0], [0.0, 0.0, izz]],
        },
    }
}

fn two_link() -> Chain {
    Chain::serial(
        "two_link",
        "base",
        "tip",
        vec![link("j1", 0.0, M1, LC1, I1), link("j2", L1, M2, LC2, I2)],
        Transform {
            translation: [L2, 0.0, 0.0],
            ..Transform::IDENTITY
        },
    )
}

#[test]
fn derive_matches_the_closed_form_two_link_arm() {
    let chain = two_link();
    let mut rng = Rng::new(21);
    for _ in 0..200 {
        let q = rng.vec(2, -3.0, 3.0);
        let dq = rng.vec(2, -2.0, 2.0);
        let t = terms(&chain, &q, &dq, [0.0, -G0, 0.0]);
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s12, c12) = (q[0] + q[1]).sin_cos();
        let w = dq[0] + dq[1];

        assert_close(
            "p",
            &t.position,
            &[L1 * c1 + L2 * c12, L1 * s1 + L2 * s12, 0.0],
            1e-14,
        );
        let r = [[c12, s12, 0.0], [-s12, c12, 0.0], [0.0, 0.0, 1.0]];
        assert_close("R", &flat(&t.rotation), &flat(&r), 1e-14);

        let j = [
            [-L1 * s1 - L2 * s12, L1 * c1 + L2 * c12, 0.0, 0.0, 0.0, 1.0],
            [-L2 * s12, L2 * c12, 0.0, 0.0, 0.0, 1.0],
        ];
        assert_close("J", &flat(&t.jacobian), &flat(&j), 1e-14);
        let jd = [
            [
                -L1 * c1 * dq[0] - L2 * c12 * w,
                -L1 * s1 * dq[0] - L2 * s12 * w,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [-L2 * c12 * w, -L2 * s12 * w, 0.0, 0.0, 0.0, 0.0],
        ];
        assert_close("J̇", &flat(&t.jacobian_derivative), &flat(&jd), 1e-13);
        let acc = [
            -L1 * c1 * dq[0] * dq[0] - L2 * c12 * w * w,
            -L1 * s1 * dq[0] * dq[0] - L2 * s12 * w * w,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        assert_close("J̇q̇", &t.jacobian_dot_qdot, &acc, 1e-13);

        let m11 = M1 * LC1 * LC1 + I1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I2;
        let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
        let m22 = M2 * LC2 * LC2 + I2;
        assert_close("M", &flat_vec(&t.mass_matrix), &[m11, m12, m12, m22], 1e-13);

        let h = -M2 * L1 * LC2 * s2;
        let c = [
            h * (2.0 * dq[0] * dq[1] + dq[1] * dq[1]),
            -h * dq[0] * dq[0],
        ];
        assert_close("c", &t.coriolis, &c, 1e-13);

        let g = [
            (M1 * LC1 + M2 * L1) * G0 * c1 + M2 * LC2 * G0 * c12,
            M2 * LC2 * G0 * c12,
        ];
        assert_close("g", &t.gravity, &g, 1e-13);
    }
}

#[test]
fn prismatic_cart_carries_the_whole_mass_and_no_bias() {
    // A prismatic joint along x carrying a pendulum about +y hanging along −z at q1 = 0:
    // COM x = q0 − lc sin q1, z = −lc cos q1, so M_00 = m1 + m2, M_01 = −m2 lc cos q1,
    // M_11 = m2 lc² + I_yy, c_0 = m2 lc sin q1 q̇1², g_1 = m2 g lc sin q1.
    let (m1, m2, lc, iyy) = (3.0, 1.2, 0.6, 0.04);
    let cart = ChainJoint {
        parent: None,
        name: "slide".into(),
        child_link: "cart".into(),
        kind: ChainJointKind::Prismatic,
        parent_to_joint: Transform::IDENTITY,
        axis: [1.0, 0.0, 0.0],
        limit: ChainLimit {
            lower: -1.0,
            upper: 1.0,
            effort: 10.0,
            velocity: 1.0,
        },
        body: RigidInertia {
            mass: m1,
            com: [0.1, 0.0, 0.05],
            inertia: [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
        },
    };
    let pendulum = ChainJoint {
        parent: None,
        name: "swing".into(),
        child_link: "pole".into(),
        kind: ChainJointKind::Revolute,
        parent_to_joint: Transform::IDENTITY,
        axis: [0.0, 1.0, 0.0],
        limit: ChainLimit {
            lower: -3.0,
            upper: 3.0,
            effort: 10.0,
            velocity: 1.0,
        },
        body: RigidInertia {
            mass: m2,
            com: [0.0, 0.0, -lc],
            inertia: [[0.05, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, 0.02]],
        },
    };
    let chain = Chain::serial(
        "cart_pole",
        "base",
        "pole",
        vec![cart, pendulum],
        Transform::IDENTITY,
    );
    let mut rng = Rng::new(22);
    for _ in 0..200 {
        let q = rng.vec(2, -3.0, 3.0);
        let dq = rng.vec(2, -2.0, 2.0);
        let t = terms(&chain, &q, &dq, [0.0, 0.0, -G0]);
        let (s, c) = q[1].sin_cos();
        // Pole COM: x = q0 − lc sin q1, z = −lc cos q1 (rotation about +y).
        let m01 = -m2 * lc * c;
        let expected_m = [m1 + m2, m01, m01, m2 * lc * lc + iyy];
        assert_close("M", &flat_vec(&t.mass_matrix), &expected_m, 1e-13);
        assert_close("c", &t.coriolis, &[m2 * lc * s * dq[1] * dq[1], 0.0], 1e-13);
        assert_close("g", &t.gravity, &[0.0, m2 * G0 * lc * s], 1e-13);
    }
}
