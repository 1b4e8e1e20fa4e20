//! A deterministic n-DOF spatial serial arm, for scaling tests of the derivations.
//!
//! Joint i (0-based) cycles its axis through z, y, x and an oblique unit axis
//! (0, 0.6, 0.8); every tenth joint is prismatic; every fourth origin carries
//! rpy = (π/2, 0, 0) and every fifth (0, 0, −π/2). Links have full inertia tensors with
//! products of inertia and rotated inertial frames. Base `base_link`, tip `tip`.

use std::fmt::Write;

/// URDF text of the n-DOF spatial test arm (deterministic: same `dof`, same text).
pub fn spatial_chain_urdf(dof: usize) -> String {
    let mut urdf = String::new();
    let _ = writeln!(urdf, "<?xml version=\"1.0\"?>");
    let _ = writeln!(urdf, "<robot name=\"spatial_chain_{dof}\">");
    let _ = writeln!(urdf, "  <link name=\"base_link\"/>");
    let mut parent = "base_link".to_owned();
    for i in 0..dof {
        let link = format!("link_{}", i + 1);
        push_body(&mut urdf, i, &format!("joint_{}", i + 1), &parent, &link);
        parent = link;
    }
    let _ = writeln!(urdf, "  <link name=\"tip\"/>");
    let _ = writeln!(urdf, "  <joint name=\"tip_joint\" type=\"fixed\">");
    let _ = writeln!(urdf, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(urdf, "    <child link=\"tip\"/>");
    let _ = writeln!(urdf, "    <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>");
    let _ = writeln!(urdf, "  </joint>");
    let _ = writeln!(urdf, "</robot>");
    urdf
}

/// Appends link `link` and joint `joint` (the i-th of the pattern) moving it on `parent`.
fn push_body(urdf: &mut String, i: usize, joint: &str, parent: &str, link: &str) {
    let scale = 1.0 / (1.0 + 0.05 * i as f64);
    let mass = (2.0 - 0.04 * (i % 10) as f64) * scale;
    let (ixx, iyy, izz) = (0.02 * scale, 0.025 * scale, 0.015 * scale);
    let (ixy, ixz, iyz) = (0.001 * scale, -0.0005 * scale, 0.0008 * scale);
    let com = [0.01 * (i % 3) as f64, -0.005 * (i % 2) as f64, 0.06];
    let com_rpy = if i % 3 == 1 { "0.1 0.2 0.3" } else { "0 0 0" };
    let _ = writeln!(urdf, "  <link name=\"{link}\">");
    let _ = writeln!(urdf, "    <inertial>");
    let _ = writeln!(
        urdf,
        "      <origin xyz=\"{} {} {}\" rpy=\"{com_rpy}\"/>",
        com[0], com[1], com[2]
    );
    let _ = writeln!(urdf, "      <mass value=\"{mass}\"/>");
    let _ = writeln!(
        urdf,
        "      <inertia ixx=\"{ixx}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyy=\"{iyy}\" iyz=\"{iyz}\" izz=\"{izz}\"/>"
    );
    let _ = writeln!(urdf, "    </inertial>");
    let _ = writeln!(urdf, "  </link>");

    let prismatic = i % 10 == 9;
    let kind = if prismatic { "prismatic" } else { "revolute" };
    let axis = match i % 4 {
        0 => "0 0 1",
        1 => "0 1 0",
        2 => "1 0 0",
        _ => "0 0.6 0.8",
    };
    let rpy = if i % 4 == 3 {
        "1.5707963267948966 0 0"
    } else if i % 5 == 4 {
        "0 0 -1.5707963267948966"
    } else {
        "0 0 0"
    };
    let xyz = [
        0.05 + 0.01 * (i % 3) as f64,
        0.02 * (i % 2) as f64,
        if i == 0 { 0.1 } else { 0.12 * scale },
    ];
    let (lower, upper) = if prismatic { (0.0, 0.3) } else { (-2.9, 2.9) };
    let _ = writeln!(urdf, "  <joint name=\"{joint}\" type=\"{kind}\">");
    let _ = writeln!(urdf, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(urdf, "    <child link=\"{link}\"/>");
    let _ = writeln!(
        urdf,
        "    <origin xyz=\"{} {} {}\" rpy=\"{rpy}\"/>",
        xyz[0], xyz[1], xyz[2]
    );
    let _ = writeln!(urdf, "    <axis xyz=\"{axis}\"/>");
    let _ = writeln!(
        urdf,
        "    <limit lower=\"{lower}\" upper=\"{upper}\" effort=\"{}\" velocity=\"2\"/>",
        100.0 * scale
    );
    let _ = writeln!(urdf, "  </joint>");
}

/// URDF text of a deterministic spatial tree: a trunk of `trunk` joints from
/// `base_link`, then `branches` branches of `per_branch` joints each, on the last trunk
/// body (same link and joint pattern as [`spatial_chain_urdf`], joint `joint_<branch>_<k>`,
/// leaf frames `tip_<branch>`), for tree tests and benchmarks.
pub fn spatial_tree_urdf(trunk: usize, branches: usize, per_branch: usize) -> String {
    let mut urdf = String::new();
    let _ = writeln!(urdf, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        urdf,
        "<robot name=\"spatial_tree_{trunk}_{branches}x{per_branch}\">"
    );
    let _ = writeln!(urdf, "  <link name=\"base_link\"/>");
    let mut trunk_end = "base_link".to_owned();
    for i in 0..trunk {
        let link = format!("trunk_{}", i + 1);
        push_body(
            &mut urdf,
            i,
            &format!("joint_0_{}", i + 1),
            &trunk_end,
            &link,
        );
        trunk_end = link;
    }
    for b in 1..=branches {
        let mut parent = trunk_end.clone();
        for k in 0..per_branch {
            let link = format!("link_{b}_{}", k + 1);
            // Shift the pattern per branch so the branches differ.
            push_body(
                &mut urdf,
                k + 3 * b,
                &format!("joint_{b}_{}", k + 1),
                &parent,
                &link,
            );
            parent = link;
        }
        let _ = writeln!(urdf, "  <link name=\"tip_{b}\"/>");
        let _ = writeln!(urdf, "  <joint name=\"tip_joint_{b}\" type=\"fixed\">");
        let _ = writeln!(urdf, "    <parent link=\"{parent}\"/>");
        let _ = writeln!(urdf, "    <child link=\"tip_{b}\"/>");
        let _ = writeln!(urdf, "    <origin xyz=\"0.02 0 0.1\" rpy=\"0.3 0 0\"/>");
        let _ = writeln!(urdf, "  </joint>");
    }
    let _ = writeln!(urdf, "</robot>");
    urdf
}
