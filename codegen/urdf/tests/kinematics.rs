//! Chain building preserves the physical robot: forward kinematics of the chain equals
//! FK computed straight from the URDF joints (fixed joints, rpy, lumping), and axis
//! canonicalisation changes neither FK nor the base-frame body inertias (hence M, c, g).

// Index loops mirror the component formulas of the hand computations.
#![allow(clippy::needless_range_loop)]

use urdf_model::{
    parse_urdf, spatial_chain_urdf, Chain, ChainJointKind, ChainOptions, Urdf,
    DEFAULT_SNAP_TOLERANCE,
};

type Mat = [[f64; 3]; 3];

/// A small f64 rigid transform (R, p) for the test's own FK.
#[derive(Clone, Copy)]
struct Frame {
    r: Mat,
    p: [f64; 3],
}

const IDENTITY: Frame = Frame {
    r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    p: [0.0; 3],
};

fn mat_mul(a: &Mat, b: &Mat) -> Mat {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn mat_vec(a: &Mat, v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

fn transpose(a: &Mat) -> Mat {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

fn then(a: &Frame, b: &Frame) -> Frame {
    let rp = mat_vec(&a.r, &b.p);
    Frame {
        r: mat_mul(&a.r, &b.r),
        p: [rp[0] + a.p[0], rp[1] + a.p[1], rp[2] + a.p[2]],
    }
}

/// Rodrigues: rotation by `angle` about unit `axis`.
fn axis_angle(axis: &[f64; 3], angle: f64) -> Mat {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = *axis;
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

fn rpy(r: f64, p: f64, y: f64) -> Mat {
    let rx = axis_angle(&[1.0, 0.0, 0.0], r);
    let ry = axis_angle(&[0.0, 1.0, 0.0], p);
    let rz = axis_angle(&[0.0, 0.0, 1.0], y);
    mat_mul(&rz, &mat_mul(&ry, &rx))
}

fn joint_motion(kind: ChainJointKind, axis: &[f64; 3], q: f64) -> Frame {
    match kind {
        ChainJointKind::Revolute => Frame {
            r: axis_angle(axis, q),
            p: [0.0; 3],
        },
        ChainJointKind::Prismatic => Frame {
            r: IDENTITY.r,
            p: axis.map(|a| a * q),
        },
    }
}

/// Body frames (one per joint) and the tip frame of a chain at q.
fn chain_fk(chain: &Chain, q: &[f64]) -> (Vec<Frame>, Frame) {
    let mut frame = IDENTITY;
    let mut bodies = Vec::new();
    for (joint, &qi) in chain.joints.iter().zip(q) {
        let t = joint.parent_to_joint;
        frame = then(
            &frame,
            &Frame {
                r: t.rotation,
                p: t.translation,
            },
        );
        frame = then(&frame, &joint_motion(joint.kind, &joint.axis, qi));
        bodies.push(frame);
    }
    let tip = then(
        &frame,
        &Frame {
            r: chain.frames[0].offset.rotation,
            p: chain.frames[0].offset.translation,
        },
    );
    (bodies, tip)
}

/// FK straight from the URDF joints on the path base → tip (movable joints take q in order).
fn urdf_fk(urdf: &Urdf, base: &str, tip: &str, q: &[f64]) -> Frame {
    let mut path = Vec::new();
    let mut link = tip.to_owned();
    while link != base {
        let joint = urdf
            .joints()
            .iter()
            .find(|j| j.child == link)
            .expect("path to base");
        path.push(joint);
        link = joint.parent.clone();
    }
    path.reverse();
    let mut frame = IDENTITY;
    let mut qi = q.iter();
    for joint in path {
        let [r, p, y] = joint.origin.rpy;
        frame = then(
            &frame,
            &Frame {
                r: rpy(r, p, y),
                p: joint.origin.xyz,
            },
        );
        let motion = match joint.kind {
            urdf_model::JointType::Fixed => IDENTITY,
            urdf_model::JointType::Prismatic => joint_motion(
                ChainJointKind::Prismatic,
                &joint.axis,
                *qi.next().expect("q"),
            ),
            _ => joint_motion(
                ChainJointKind::Revolute,
                &joint.axis,
                *qi.next().expect("q"),
            ),
        };
        frame = then(&frame, &motion);
    }
    frame
}

/// Deterministic pseudo-random joint vector in [−1.5, 1.5].
fn sample_q(n: usize, seed: u64) -> Vec<f64> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 3.0 - 1.5
        })
        .collect()
}

fn assert_frames_close(a: &Frame, b: &Frame, tol: f64, what: &str) {
    for i in 0..3 {
        assert!(
            (a.p[i] - b.p[i]).abs() < tol,
            "{what}: p {:?} vs {:?}",
            a.p,
            b.p
        );
        for j in 0..3 {
            assert!(
                (a.r[i][j] - b.r[i][j]).abs() < tol,
                "{what}: R {:?} vs {:?}",
                a.r,
                b.r
            );
        }
    }
}

#[test]
fn chain_fk_matches_urdf_fk() {
    let arm7 = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/arm7.urdf"
    ))
    .expect("arm7.urdf");
    for text in [arm7, spatial_chain_urdf(12)] {
        let urdf = parse_urdf(&text).expect("parses");
        let (chain, _) = urdf.chain(&ChainOptions::default()).expect("chain");
        for seed in 0..20 {
            let q = sample_q(chain.dof(), seed);
            let (_, tip) = chain_fk(&chain, &q);
            let reference = urdf_fk(&urdf, &chain.base_link, chain.tip_link(), &q);
            assert_frames_close(&tip, &reference, 1e-12, urdf.name());
        }
    }
}

#[test]
fn canonicalisation_preserves_kinematics_and_inertia() {
    let text = spatial_chain_urdf(12);
    assert_canonicalisation_is_invisible(&text, ChainOptions::default().snap_tolerance);
    // Oblique axes pointing down, and one a hair off −z, without snapping.
    let downward = text.replace("0 0.6 0.8", "0.3 -0.4 -0.5").replacen(
        "<axis xyz=\"0 0 1\"/>",
        "<axis xyz=\"0 1e-13 -1\"/>",
        1,
    );
    assert_ne!(downward, text);
    assert_canonicalisation_is_invisible(&downward, 0.0);
}

fn assert_canonicalisation_is_invisible(text: &str, snap_tolerance: f64) {
    let urdf = parse_urdf(text).expect("parses");
    let raw_options = ChainOptions {
        canonicalize_axes: false,
        snap_tolerance,
        ..ChainOptions::default()
    };
    let canonical_options = ChainOptions {
        snap_tolerance,
        ..ChainOptions::default()
    };
    let (raw, raw_report) = urdf.chain(&raw_options).expect("raw chain");
    let (canonical, report) = urdf.chain(&canonical_options).expect("canonical chain");
    assert!(raw_report.canonicalized_joints.is_empty());
    let mut expected = vec!["joint_4", "joint_8", "joint_12"];
    if snap_tolerance == 0.0 {
        expected.insert(0, "joint_1");
    }
    assert_eq!(report.canonicalized_joints, expected);
    assert!(raw
        .joints
        .iter()
        .any(|j| j.axis.iter().filter(|v| **v == 0.0).count() < 2));
    for joint in &canonical.joints {
        assert_eq!(
            joint.axis.iter().filter(|v| **v == 0.0).count(),
            2,
            "{}",
            joint.name
        );
    }
    for seed in 0..20 {
        let q = sample_q(raw.dof(), seed);
        let (raw_bodies, raw_tip) = chain_fk(&raw, &q);
        let (bodies, tip) = chain_fk(&canonical, &q);
        assert_frames_close(&raw_tip, &tip, 1e-12, "tip");
        for (k, (a, b)) in raw_bodies.iter().zip(&bodies).enumerate() {
            // Body frames may differ by a rotation; the body's COM and inertia in the base
            // frame must not.
            let (ja, jb) = (&raw.joints[k].body, &canonical.joints[k].body);
            let ca = then(
                a,
                &Frame {
                    r: IDENTITY.r,
                    p: ja.com,
                },
            )
            .p;
            let cb = then(
                b,
                &Frame {
                    r: IDENTITY.r,
                    p: jb.com,
                },
            )
            .p;
            let ia = mat_mul(&mat_mul(&a.r, &ja.inertia), &transpose(&a.r));
            let ib = mat_mul(&mat_mul(&b.r, &jb.inertia), &transpose(&b.r));
            assert!((ja.mass - jb.mass).abs() < 1e-15);
            for i in 0..3 {
                assert!(
                    (ca[i] - cb[i]).abs() < 1e-12,
                    "body {k} com {ca:?} vs {cb:?}"
                );
                for j in 0..3 {
                    assert!((ia[i][j] - ib[i][j]).abs() < 1e-12, "body {k} inertia");
                }
            }
        }
    }
}

/// One joint and a fixed tip frame whose origins use the literals `angle_a`, `angle_b`,
/// `angle_pi` and the x offset `offset`.
fn right_angle_urdf(angle_a: &str, angle_b: &str, angle_pi: &str, offset: &str) -> String {
    format!(
        r#"<robot name="snap">
  <link name="base_link"/><link name="a"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="a"/>
    <origin xyz="{offset} 0 0.5" rpy="0 {angle_a} 0"/><axis xyz="0 1 0"/></joint>
  <joint name="t" type="fixed"><parent link="a"/><child link="tip"/>
    <origin rpy="-{angle_b} 0 {angle_pi}"/></joint>
</robot>"#
    )
}

const EXACT_JOINT_ROTATION: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
const EXACT_TIP_ROTATION: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]];

#[test]
fn default_snapping_makes_full_precision_right_angles_exact() {
    let text = right_angle_urdf(
        "1.5707963267948966",
        "1.5707963267948966",
        "3.141592653589793",
        "1e-16",
    );
    let urdf = parse_urdf(&text).expect("parses");
    let (chain, report) = urdf.chain(&ChainOptions::default()).expect("chain");
    let t = chain.joints[0].parent_to_joint;
    assert_eq!(t.rotation, EXACT_JOINT_ROTATION);
    assert_eq!(t.translation, [0.0, 0.0, 0.5]);
    assert_eq!(chain.frames[0].offset.rotation, EXACT_TIP_ROTATION);
    assert!(report.snapped.count >= 4, "{:?}", report.snapped);
    assert!(report.snapped.max_change < 1e-15, "{:?}", report.snapped);
}

#[test]
// The rounded π/2 literal is the subject of the test, not an approximation of FRAC_PI_2.
#[allow(clippy::approx_constant)]
fn default_snapping_keeps_rounded_literals_as_written() {
    // UR5's `1.57079632679` (4.9e-12 off π/2), Kinova's `3.14159265359` (2.1e-13 off π),
    // `1.570796327` (2.1e-10 off) and a 1e-12 offset: Pinocchio uses them as written, so
    // the default must too (snapping them cost UR5 all but 1.3× of its 1e-9 margin).
    let text = right_angle_urdf("1.57079632679", "1.570796327", "3.14159265359", "1e-12");
    let urdf = parse_urdf(&text).expect("parses");
    let (chain, report) = urdf.chain(&ChainOptions::default()).expect("chain");
    assert!(
        report.snapped.max_change <= DEFAULT_SNAP_TOLERANCE,
        "{:?}",
        report.snapped
    );
    let t = chain.joints[0].parent_to_joint;
    assert_ne!(t.rotation, EXACT_JOINT_ROTATION);
    assert_eq!(t.rotation[0][0], 1.57079632679_f64.cos());
    assert_eq!(t.translation[0], 1e-12);
    assert!(chain.frames[0]
        .offset
        .rotation
        .iter()
        .flatten()
        .any(|v| v.abs() > 0.0 && v.abs() < 1e-9));
    assert_ne!(chain.frames[0].offset.rotation, EXACT_TIP_ROTATION);
    // An explicit, looser tolerance still snaps them, and says by how much.
    let loose = ChainOptions {
        snap_tolerance: 1e-9,
        ..ChainOptions::default()
    };
    let (chain, report) = urdf.chain(&loose).expect("chain");
    assert_eq!(
        chain.joints[0].parent_to_joint.rotation,
        EXACT_JOINT_ROTATION
    );
    assert_eq!(chain.frames[0].offset.rotation, EXACT_TIP_ROTATION);
    assert!(report.snapped.max_change > 1e-10 && report.snapped.max_change < 1e-9);
    // Tolerance 0 disables snapping altogether.
    let exact = ChainOptions {
        snap_tolerance: 0.0,
        ..ChainOptions::default()
    };
    let (_, report) = urdf.chain(&exact).expect("chain");
    assert_eq!(report.snapped.count, 0);
}

#[test]
fn spatial_chain_scales_to_thirty_dof() {
    let text = spatial_chain_urdf(30);
    assert_eq!(text, spatial_chain_urdf(30), "deterministic");
    let urdf = parse_urdf(&text).expect("parses");
    let (chain, _) = urdf.chain(&ChainOptions::default()).expect("chain");
    assert_eq!(chain.dof(), 30);
    assert_eq!(
        (chain.base_link.as_str(), chain.tip_link()),
        ("base_link", "tip")
    );
    let prismatic = chain
        .joints
        .iter()
        .filter(|j| j.kind == ChainJointKind::Prismatic)
        .count();
    assert_eq!(prismatic, 3);
    assert!(chain.joints.iter().all(|j| j.body.mass > 0.0));
    let with_products = chain
        .joints
        .iter()
        .filter(|j| j.body.inertia[0][1] != 0.0 && j.body.inertia[1][2] != 0.0)
        .count();
    assert!(with_products > 20);
    let q = sample_q(30, 7);
    let (_, tip) = chain_fk(&chain, &q);
    let reference = urdf_fk(&urdf, "base_link", "tip", &q);
    assert_frames_close(&tip, &reference, 1e-12, "30-DOF");
}

#[test]
fn tool_offset_is_appended_to_the_tip() {
    let urdf = parse_urdf(&spatial_chain_urdf(6)).expect("parses");
    let tool = urdf_model::Transform::from_xyz_rpy([0.01, -0.02, 0.15], [0.3, -0.2, 0.1]);
    let options = ChainOptions {
        tool: Some(tool),
        ..ChainOptions::default()
    };
    let (with_tool, _) = urdf.chain(&options).expect("chain");
    let (plain, _) = urdf.chain(&ChainOptions::default()).expect("chain");
    let r = rpy(0.3, -0.2, 0.1);
    for (row, expected_row) in tool.rotation.iter().zip(&r) {
        for (a, b) in row.iter().zip(expected_row) {
            assert!((a - b).abs() < 1e-15);
        }
    }
    for seed in 0..5 {
        let q = sample_q(6, seed);
        let (_, tip) = chain_fk(&with_tool, &q);
        let (_, plain_tip) = chain_fk(&plain, &q);
        let expected = then(
            &plain_tip,
            &Frame {
                r,
                p: [0.01, -0.02, 0.15],
            },
        );
        assert_frames_close(&tip, &expected, 1e-12, "tool");
    }
}
