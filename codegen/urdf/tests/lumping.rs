//! Lumping conserves mass, centre of mass and inertia: compared with a composite worked
//! out by hand, component by component, for a body carrying a fixed link (rotated by
//! π/2 about z, its inertial frame by a further 0.3 rad), a locked prismatic link (inertial frame rotated by π/2 about x) and a
//! link beyond the tip; a link fixed to the base is ignored.

// Index loops mirror the component formulas of the hand computations.
#![allow(clippy::needless_range_loop)]

use urdf_model::{parse_urdf, ChainOptions};

const URDF: &str = r#"<?xml version="1.0"?>
<robot name="lumping">
  <link name="base_link"/>
  <link name="pedestal">
    <inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="pedestal_joint" type="fixed">
    <parent link="base_link"/><child link="pedestal"/><origin xyz="0 0 -0.2"/>
  </joint>
  <link name="body_link">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="body_link"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="attached_link">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0.3"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="mount" type="fixed">
    <parent link="body_link"/><child link="attached_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="slider_link">
    <inertial>
      <origin rpy="1.5707963267948966 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="body_link"/><child link="slider_link"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <link name="tip_link"/>
  <joint name="tip_joint" type="fixed">
    <parent link="body_link"/><child link="tip_link"/><origin xyz="0 0 0.2"/>
  </joint>
  <link name="beyond_tip">
    <inertial>
      <origin xyz="0 0.05 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="beyond_joint" type="fixed">
    <parent link="tip_link"/><child link="beyond_tip"/><origin xyz="0 0 0.1"/>
  </joint>
</robot>
"#;

#[test]
fn composite_matches_hand_computation() {
    let urdf = parse_urdf(URDF).expect("parses");
    let options = ChainOptions {
        tip: Some("tip_link".into()),
        ..ChainOptions::default()
    };
    let (chain, report) = urdf.chain(&options).expect("chain");
    assert_eq!(chain.dof(), 1);
    assert_eq!(chain.frames[0].offset.translation, [0.0, 0.0, 0.2]);
    let mut lumped = report.bodies[0].links.clone();
    lumped.sort();
    assert_eq!(
        lumped,
        [
            "attached_link",
            "beyond_tip",
            "body_link",
            "slider_link",
            "tip_link"
        ]
    );
    assert!(report.ignored_links.iter().any(|l| l == "pedestal"));

    // Parts in the body frame, by hand:
    //   body:     m 2,    c (0, 0, 0.1),   I diag(0.02, 0.03, 0.04)
    //   attached: m 1,    c (0.3, 0.1, 0), I = Rz(θ) diag(0.01, 0.02, 0.03) Rz(θ)ᵀ, θ = π/2 + 0.3:
    //             Ixx = cos²θ·0.01 + sin²θ·0.02, Iyy = sin²θ·0.01 + cos²θ·0.02,
    //             Ixy = cosθ·sinθ·(0.01 − 0.02), Izz = 0.03
    //   slider:   m 0.5,  c (0, 0, 0.5),   I = Rx(π/2) diag(0.001, 0.002, 0.003) Rx(π/2)ᵀ = diag(0.001, 0.003, 0.002)
    //   beyond:   m 0.25, c (0, 0.05, 0.3), I diag(0.004, 0.005, 0.006)
    let masses = [2.0, 1.0, 0.5, 0.25];
    let coms = [
        [0.0, 0.0, 0.1],
        [0.3, 0.1, 0.0],
        [0.0, 0.0, 0.5],
        [0.0, 0.05, 0.3],
    ];
    let (st, ct) = (std::f64::consts::FRAC_PI_2 + 0.3).sin_cos();
    let attached_xy = ct * st * (0.01 - 0.02);
    let tensors = [
        [[0.02, 0.0, 0.0], [0.0, 0.03, 0.0], [0.0, 0.0, 0.04]],
        [
            [ct * ct * 0.01 + st * st * 0.02, attached_xy, 0.0],
            [attached_xy, st * st * 0.01 + ct * ct * 0.02, 0.0],
            [0.0, 0.0, 0.03],
        ],
        [[0.001, 0.0, 0.0], [0.0, 0.003, 0.0], [0.0, 0.0, 0.002]],
        [[0.004, 0.0, 0.0], [0.0, 0.005, 0.0], [0.0, 0.0, 0.006]],
    ];
    let mass = 3.75;
    let com = [
        0.3 / mass,
        (0.1 + 0.0125) / mass,
        (0.2 + 0.25 + 0.075) / mass,
    ];
    let body = chain.joints[0].body;
    assert!((body.mass - mass).abs() < 1e-14);
    for axis in 0..3 {
        assert!(
            (body.com[axis] - com[axis]).abs() < 1e-14,
            "com {:?}",
            body.com
        );
    }
    // Steiner per component: Ixx = Σ Iᵢxx + mᵢ(dy² + dz²), Ixy = −Σ mᵢ dx dy, ...
    let d: Vec<[f64; 3]> = coms
        .iter()
        .map(|c| [c[0] - com[0], c[1] - com[1], c[2] - com[2]])
        .collect();
    let sum = |f: &dyn Fn(usize) -> f64| (0..4).map(f).sum::<f64>();
    let ixx = sum(&|i| tensors[i][0][0] + masses[i] * (d[i][1].powi(2) + d[i][2].powi(2)));
    let iyy = sum(&|i| tensors[i][1][1] + masses[i] * (d[i][0].powi(2) + d[i][2].powi(2)));
    let izz = sum(&|i| tensors[i][2][2] + masses[i] * (d[i][0].powi(2) + d[i][1].powi(2)));
    let ixy = sum(&|i| tensors[i][0][1] - masses[i] * d[i][0] * d[i][1]);
    let ixz = sum(&|i| tensors[i][0][2] - masses[i] * d[i][0] * d[i][2]);
    let iyz = sum(&|i| tensors[i][1][2] - masses[i] * d[i][1] * d[i][2]);
    let expected = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    for r in 0..3 {
        for c in 0..3 {
            assert!(
                (body.inertia[r][c] - expected[r][c]).abs() < 1e-14,
                "I[{r}][{c}] = {} vs {}",
                body.inertia[r][c],
                expected[r][c]
            );
        }
    }
}

#[test]
fn second_moment_about_the_origin_is_conserved() {
    // Σ (Iᵢ + mᵢ S(cᵢ)) = I + m S(c) with S(c) = |c|²E − ccᵀ, for the arm7 hand lumping.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/arm7.urdf"
    ))
    .expect("arm7.urdf");
    let urdf = parse_urdf(&text).expect("parses");
    let start = text
        .find("<link name=\"hand\">")
        .expect("hand link in arm7.urdf");
    let end = start + text[start..].find("</link>").expect("hand link closed") + "</link>".len();
    let no_hand = format!("{}<link name=\"hand\"/>{}", &text[..start], &text[end..]);
    assert_ne!(no_hand, text, "hand inertial not found in arm7.urdf");
    let (with_hand, _) = urdf.chain(&ChainOptions::default()).expect("chain");
    let (without, _) = parse_urdf(&no_hand)
        .expect("parses")
        .chain(&ChainOptions::default())
        .expect("chain");
    let moment = |b: &urdf_model::RigidInertia| {
        let c = b.com;
        let n2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let mut out = b.inertia;
        for r in 0..3 {
            for k in 0..3 {
                let e = if r == k { 1.0 } else { 0.0 };
                out[r][k] += b.mass * (n2 * e - c[r] * c[k]);
            }
        }
        out
    };
    let body = with_hand.joints[6].body;
    let link7 = without.joints[6].body;
    // The hand alone, expressed in the link7 frame: rotated by −π/4 about z, 0.107 up.
    let hand = urdf.link("hand").and_then(|l| l.inertial).expect("hand");
    let (s, c) = (-std::f64::consts::FRAC_PI_4).sin_cos();
    let rot = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let local = hand.origin.xyz;
    let hand_com = [
        rot[0][0] * local[0] + rot[0][1] * local[1],
        rot[1][0] * local[0] + rot[1][1] * local[1],
        local[2] + 0.107,
    ];
    let mut hand_inertia = [[0.0; 3]; 3];
    for r in 0..3 {
        for k in 0..3 {
            for a in 0..3 {
                for b in 0..3 {
                    hand_inertia[r][k] += rot[r][a] * hand.inertia[a][b] * rot[k][b];
                }
            }
        }
    }
    let hand_body = urdf_model::RigidInertia {
        mass: hand.mass,
        com: hand_com,
        inertia: hand_inertia,
    };
    let (total, part_a, part_b) = (moment(&body), moment(&link7), moment(&hand_body));
    for r in 0..3 {
        for k in 0..3 {
            let sum = part_a[r][k] + part_b[r][k];
            assert!(
                (total[r][k] - sum).abs() < 1e-14,
                "[{r}][{k}] {} vs {sum}",
                total[r][k]
            );
        }
    }
    assert!((body.mass - link7.mass - hand.mass).abs() < 1e-14);
}
