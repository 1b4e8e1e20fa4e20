//! Shared test support: a deterministic random-chain generator, an independent naive
//! forward kinematics (4×4 homogeneous matrices, Rodrigues for every axis) and
//! finite-difference helpers. Everything here is deliberately independent of
//! `codegen::algorithm` so the tests compare two implementations.

#![allow(dead_code)]

use codegen::{derive::derive, ModelExprs};
use urdf_model::{Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, Transform};

/// SplitMix64: a small deterministic generator (Steele, Lea, Flood 2014).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(lo, hi)).collect()
    }

    pub fn unit_vector(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n = norm(v);
            if n > 0.1 && n <= 1.0 {
                return v.map(|x| x / n);
            }
        }
    }
}

pub type M3 = [[f64; 3]; 3];

pub fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

pub fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

pub fn mat_vec(a: &M3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

pub fn transpose(a: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[j][i]))
}

/// Rodrigues: R = cos θ 1 + sin θ [a]× + (1 − cos θ) a aᵀ.
pub fn rodrigues(a: [f64; 3], theta: f64) -> M3 {
    let (s, c) = theta.sin_cos();
    let skew = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let id = if i == j { 1.0 } else { 0.0 };
            c * id + s * skew[i][j] + (1.0 - c) * a[i] * a[j]
        })
    })
}

/// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
pub fn rpy(r: f64, p: f64, y: f64) -> M3 {
    let rx = rodrigues([1.0, 0.0, 0.0], r);
    let ry = rodrigues([0.0, 1.0, 0.0], p);
    let rz = rodrigues([0.0, 0.0, 1.0], y);
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

fn random_transform(rng: &mut Rng, reach: f64) -> Transform {
    let rotation = match rng.below(3) {
        // Exact ±π/2 permutations, as snapped URDFs give.
        0 => {
            let quarter = std::f64::consts::FRAC_PI_2;
            let snap = |v: f64| v.round();
            let m = rpy(
                quarter * rng.below(4) as f64,
                quarter * rng.below(4) as f64,
                0.0,
            );
            m.map(|row| row.map(snap))
        }
        1 => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        _ => rpy(
            rng.range(-3.1, 3.1),
            rng.range(-1.5, 1.5),
            rng.range(-3.1, 3.1),
        ),
    };
    Transform {
        rotation,
        translation: [
            rng.range(-reach, reach),
            rng.range(-reach, reach),
            rng.range(-reach, reach),
        ],
    }
}

fn random_inertia(rng: &mut Rng) -> RigidInertia {
    let mass = rng.range(0.2, 5.0);
    // Principal moments obeying the triangle inequality, rotated to give products.
    let a = rng.range(0.01, 0.2);
    let b = rng.range(0.01, 0.2);
    let c = rng.range((a - b).abs() + 0.001, a + b);
    let d = [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]];
    // Half the bodies have principal axes along the body frame (diagonal I_c, as many
    // URDFs do), the others a full tensor with products of inertia.
    let inertia = if rng.below(2) == 0 {
        d
    } else {
        let q = rodrigues(rng.unit_vector(), rng.range(-3.0, 3.0));
        mat_mul(&q, &mat_mul(&d, &transpose(&q)))
    };
    RigidInertia {
        mass,
        com: [
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
        ],
        inertia,
    }
}

/// A random chain with `dof` joints: revolute and prismatic, coordinate (±x/±y/±z) and
/// general axes, permutation and general rotations, full inertias.
pub fn random_chain(rng: &mut Rng, dof: usize) -> Chain {
    let joints = (0..dof)
        .map(|i| {
            let kind = if rng.below(4) == 0 {
                ChainJointKind::Prismatic
            } else {
                ChainJointKind::Revolute
            };
            let axis = if rng.below(2) == 0 {
                let mut a = [0.0; 3];
                a[rng.below(3)] = if rng.below(2) == 0 { 1.0 } else { -1.0 };
                a
            } else {
                rng.unit_vector()
            };
            ChainJoint {
                parent: None,
                name: format!("joint{i}"),
                child_link: format!("link{i}"),
                kind,
                parent_to_joint: random_transform(rng, 0.4),
                axis,
                limit: ChainLimit {
                    lower: -3.0,
                    upper: 3.0,
                    effort: 100.0,
                    velocity: 2.0,
                },
                body: random_inertia(rng),
            }
        })
        .collect();
    Chain::serial("random", "base", "tip", joints, random_transform(rng, 0.2))
}

/// World frame of every body by the naive product of homogeneous transforms.
pub fn naive_body_frames(chain: &Chain, q: &[f64]) -> Vec<(M3, [f64; 3])> {
    let mut r: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut p = [0.0; 3];
    let mut frames = Vec::new();
    for (joint, &qi) in chain.joints.iter().zip(q) {
        let t = &joint.parent_to_joint;
        let offset = mat_vec(&r, t.translation);
        p = [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]];
        r = mat_mul(&r, &t.rotation);
        match joint.kind {
            ChainJointKind::Revolute => r = mat_mul(&r, &rodrigues(joint.axis, qi)),
            ChainJointKind::Prismatic => {
                let d = mat_vec(&r, joint.axis);
                p = [p[0] + d[0] * qi, p[1] + d[1] * qi, p[2] + d[2] * qi];
            }
        }
        frames.push((r, p));
    }
    frames
}

/// Tip pose by the naive product.
pub fn naive_tip(chain: &Chain, q: &[f64]) -> (M3, [f64; 3]) {
    let (r, p) = naive_body_frames(chain, q).last().copied().unwrap_or((
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [0.0; 3],
    ));
    let offset = mat_vec(&r, chain.frames[0].offset.translation);
    (
        mat_mul(&r, &chain.frames[0].offset.rotation),
        [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]],
    )
}

/// World centres of mass of the bodies by the naive product.
pub fn naive_centres_of_mass(chain: &Chain, q: &[f64]) -> Vec<[f64; 3]> {
    naive_body_frames(chain, q)
        .iter()
        .zip(&chain.joints)
        .map(|((r, p), joint)| {
            let c = mat_vec(r, joint.body.com);
            [p[0] + c[0], p[1] + c[1], p[2] + c[2]]
        })
        .collect()
}

/// All terms by `codegen::derive::derive` on f64.
pub fn terms(chain: &Chain, q: &[f64], dq: &[f64], gravity: [f64; 3]) -> ModelExprs<f64> {
    match derive(chain, q, dq, gravity) {
        Ok(t) => t,
        Err(e) => panic!("derive failed on a consistent state: {e}"),
    }
}

/// q + s·d.
pub fn offset(q: &[f64], d: &[f64], s: f64) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + s * b).collect()
}

/// q with entry i moved by s.
pub fn nudge(q: &[f64], i: usize, s: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    out[i] += s;
    out
}

/// Asserts |a − b| ≤ tol · (1 + |b|) entry-wise, naming the quantity.
pub fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * (1.0 + y.abs()),
            "{what}[{k}]: {x} vs {y} (diff {:e})",
            (x - y).abs()
        );
    }
}

/// Angular velocity ω from Ṙ = [ω]× R: [ω]× = Ṙ Rᵀ.
pub fn omega_from(r_dot: &M3, r: &M3) -> [f64; 3] {
    let w = mat_mul(r_dot, &transpose(r));
    [
        0.5 * (w[2][1] - w[1][2]),
        0.5 * (w[0][2] - w[2][0]),
        0.5 * (w[1][0] - w[0][1]),
    ]
}

/// Central difference of a matrix-valued function: (A(+h) − A(−h)) / 2h.
pub fn mat_diff(plus: &M3, minus: &M3, h: f64) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| (plus[i][j] - minus[i][j]) / (2.0 * h)))
}

/// Flattens a column-major matrix.
pub fn flat<const R: usize>(m: &[[f64; R]]) -> Vec<f64> {
    m.iter().flat_map(|c| c.iter().copied()).collect()
}

/// Flattens a Vec<Vec> matrix.
pub fn flat_vec(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flat_map(|c| c.iter().copied()).collect()
}

/// A Panda-like 7-DOF arm (modified-DH frames with exact ±π/2 rotations, all axes z,
/// full inertias with products), the shape of the project's default robot.
pub fn panda_like_chain() -> Chain {
    let x_rotation = |sign: f64| [[1.0, 0.0, 0.0], [0.0, 0.0, -sign], [0.0, sign, 0.0]];
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let frames: [(M3, [f64; 3]); 7] = [
        (identity, [0.0, 0.0, 0.333]),
        (x_rotation(-1.0), [0.0, 0.0, 0.0]),
        (x_rotation(1.0), [0.0, -0.316, 0.0]),
        (x_rotation(1.0), [0.0825, 0.0, 0.0]),
        (x_rotation(-1.0), [-0.0825, 0.384, 0.0]),
        (x_rotation(1.0), [0.0, 0.0, 0.0]),
        (x_rotation(1.0), [0.088, 0.0, 0.0]),
    ];
    let mut rng = Rng::new(7_777);
    let joints = frames
        .iter()
        .enumerate()
        .map(|(i, &(rotation, translation))| ChainJoint {
            parent: None,
            name: format!("panda_joint{}", i + 1),
            child_link: format!("panda_link{}", i + 1),
            kind: ChainJointKind::Revolute,
            parent_to_joint: Transform {
                rotation,
                translation,
            },
            axis: [0.0, 0.0, 1.0],
            limit: ChainLimit {
                lower: -2.8,
                upper: 2.8,
                effort: 87.0,
                velocity: 2.1,
            },
            body: random_inertia(&mut rng),
        })
        .collect();
    let (s, c) = (-std::f64::consts::FRAC_PI_4).sin_cos();
    Chain::serial(
        "panda_like",
        "base_link",
        "tcp",
        joints,
        Transform {
            rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.0, 0.0, 0.2104],
        },
    )
}

/// [`random_chain`] re-parented into a tree: every joint on a random earlier one or on
/// the base.
pub fn random_tree(rng: &mut Rng, dof: usize) -> Chain {
    let mut chain = random_chain(rng, dof);
    for i in 0..dof {
        let choice = rng.below(i + 1);
        chain.joints[i].parent = if choice == i { None } else { Some(choice) };
    }
    chain
}

/// max |a − b| / max(1, max |b|).
pub fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}
