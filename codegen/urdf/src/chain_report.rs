//! What chain selection did: lumped links per body, snapped constants, rotated joint
//! frames, and the URDF tree as text (for `codegen inspect`).

use std::fmt::Write;

use crate::chain::Chain;
use crate::chain_selection::Owner;
use crate::model::{JointType, Urdf};

/// The links merged into one chain body.
#[derive(Clone, Debug, PartialEq)]
pub struct LumpedBody {
    /// The chain joint moving the body.
    pub joint: String,
    /// The URDF link the body is named after (the joint's child).
    pub body: String,
    /// Every URDF link rigidly attached to the body, itself included.
    pub links: Vec<String>,
    /// Total mass \[kg\].
    pub mass: f64,
}

/// How many constants snapping changed, and the largest change.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SnapReport {
    /// Number of constants changed.
    pub count: usize,
    /// Largest absolute change.
    pub max_change: f64,
}

/// Report of [`Urdf::chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct ChainReport {
    /// One entry per chain joint, base → tip.
    pub bodies: Vec<LumpedBody>,
    /// Links below the base that are rigidly attached to it (their inertia is ignored).
    pub ignored_links: Vec<String>,
    /// Constant snapping summary.
    pub snapped: SnapReport,
    /// Joints whose frames were rotated so that the axis is +z.
    pub canonicalized_joints: Vec<String>,
    /// The whole URDF tree as indented text, annotated with the chain.
    pub tree: String,
    /// The leaf links below the base, depth-first (the candidate task frames).
    pub leaves: Vec<String>,
    /// Things accepted but worth knowing (mimic joints modelled as independent, …).
    pub warnings: Vec<String>,
}

/// Indented URDF tree, one line per link, marking the chain and where each link is lumped.
pub(crate) fn tree_text(urdf: &Urdf, chain: &Chain, owners: &[Owner]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "robot '{}': {} links, {} joints; base {}, {} DOF ({}), frames: {}",
        urdf.name,
        urdf.links.len(),
        urdf.joints.len(),
        chain.base_link,
        chain.dof(),
        if chain.is_serial() {
            "serial chain"
        } else {
            "tree"
        },
        if chain.frames.is_empty() {
            "none".to_owned()
        } else {
            chain
                .frames
                .iter()
                .map(|f| f.link.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    let mut stack = vec![(urdf.root, 0_usize)];
    while let Some((link, depth)) = stack.pop() {
        let indent = "  ".repeat(depth);
        let mass = urdf.links[link]
            .inertial
            .as_ref()
            .map_or(0.0, |inertial| inertial.mass);
        let role = if urdf.links[link].name == chain.base_link {
            " [base]".to_owned()
        } else {
            match owners[link] {
                Owner::Body(k) => format!(" [body {}: {}]", k + 1, chain.joints[k].name),
                Owner::Base => String::new(),
            }
        };
        let tip = match chain
            .frames
            .iter()
            .position(|f| f.link == urdf.links[link].name)
        {
            Some(0) => " [tip]".to_owned(),
            Some(k) => format!(" [frame {}]", k + 1),
            None => String::new(),
        };
        let via = match urdf.parent_joint[link] {
            Some(j) => {
                let joint = &urdf.joints[j];
                let axis = if joint.kind == JointType::Fixed {
                    String::new()
                } else {
                    format!(
                        " axis ({} {} {})",
                        joint.axis[0], joint.axis[1], joint.axis[2]
                    )
                };
                format!("{} {}{} → ", joint.name, joint.kind.as_str(), axis)
            }
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "{indent}{via}{} ({mass} kg){role}{tip}",
            urdf.links[link].name
        );
        for &j in urdf.child_joints[link].iter().rev() {
            stack.push((urdf.child_link(j), depth + 1));
        }
    }
    for (k, joint) in chain.joints.iter().enumerate() {
        let _ = writeln!(
            out,
            "body {} ({}, on {}): mass {} kg, com {:?}",
            k + 1,
            joint.name,
            joint
                .parent
                .map_or_else(|| "the base".to_owned(), |p| format!("body {}", p + 1)),
            joint.body.mass,
            joint.body.com
        );
    }
    out
}
