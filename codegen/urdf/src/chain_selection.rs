//! Chain selection: the path base → tip, its movable joints, fixed joints folded into
//! constant transforms, and every rigidly attached link lumped into its chain body.

use crate::axis_canonicalization::canonicalize_axes;
use crate::chain::{Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, Transform};
use crate::chain_report::{tree_text, ChainReport, LumpedBody, SnapReport};
use crate::error::UrdfError;
use crate::lumping::{combine_inertias, inertial_in_body_frame};
use crate::model::{JointType, Urdf};
use crate::rpy_rotation::origin_transform;
use crate::snapping::Snapper;
use crate::transform_algebra::compose;

/// Default snapping tolerance of [`ChainOptions`]: only literals within 1e-13 of an exact
/// constant snap (full-precision π/2 = `1.5707963267948966`), so a URDF rounded to 11–12
/// digits (UR5's `1.57079632679`, Kinova's `3.14159265359`) is taken as written, as
/// Pinocchio takes it. At 1e-12 Kinova's rounded π still snapped and moved its gravity
/// by 3.4e-11 relative (docs/validation.md §1).
pub const DEFAULT_SNAP_TOLERANCE: f64 = 1e-13;

/// How to cut a serial chain out of the URDF tree.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainOptions {
    /// Base link (default: the root link).
    pub base: Option<String>,
    /// Tip link (default: the single leaf below the base).
    pub tip: Option<String>,
    /// Extra constant offset on the tip frame (tool centre point).
    pub tool: Option<Transform>,
    /// Snapping tolerance for constants (0 disables snapping).
    pub snap_tolerance: f64,
    /// Rotate joint frames so every axis is ±x/±y/±z (non-coordinate axes become +z).
    pub canonicalize_axes: bool,
}

impl Default for ChainOptions {
    fn default() -> Self {
        ChainOptions {
            base: None,
            tip: None,
            tool: None,
            snap_tolerance: DEFAULT_SNAP_TOLERANCE,
            canonicalize_axes: true,
        }
    }
}

/// Which chain body a link is rigidly attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Owner {
    /// Not below the base, or rigidly attached to it: ignored.
    Base,
    /// Moves with chain body `k` (0-based movable joint index).
    Body(usize),
}

impl Urdf {
    /// The serial chain base → tip with lumped bodies, and a report of what was done.
    pub fn chain(&self, options: &ChainOptions) -> Result<(Chain, ChainReport), UrdfError> {
        validate_options(options)?;
        let base = match &options.base {
            Some(name) => *self
                .link_index
                .get(name)
                .ok_or_else(|| UrdfError::UnknownBase { name: name.clone() })?,
            None => self.root,
        };
        let tip = match &options.tip {
            Some(name) => *self
                .link_index
                .get(name)
                .ok_or_else(|| UrdfError::UnknownTip { name: name.clone() })?,
            None => self.single_leaf_below(base)?,
        };
        let path = self.path_joints(base, tip)?;
        let mut chain_index: Vec<Option<usize>> = vec![None; self.joints.len()];
        let mut movable = Vec::new();
        for &j in &path {
            let joint = &self.joints[j];
            if joint.kind == JointType::Fixed {
                continue;
            }
            if let Some(mimic) = &joint.mimic {
                return Err(UrdfError::MimicOnChain {
                    joint: joint.name.clone(),
                    mimicked: mimic.joint.clone(),
                    line: joint.line,
                });
            }
            chain_index[j] = Some(movable.len());
            movable.push(j);
        }

        let mut snapper = Snapper::new(options.snap_tolerance);
        let mut owners = vec![Owner::Base; self.links.len()];
        let mut owner_to_link = vec![Transform::IDENTITY; self.links.len()];
        let mut parent_to_joint = vec![Transform::IDENTITY; movable.len()];
        // Depth-first walk of the subtree below the base, every off-path joint locked at 0.
        let mut stack = vec![base];
        while let Some(link) = stack.pop() {
            for &j in self.child_joints[link].iter().rev() {
                let child = self.child_link(j);
                let origin = origin_transform(&self.joints[j].origin, &mut snapper);
                match chain_index[j] {
                    Some(k) => {
                        parent_to_joint[k] = compose(&owner_to_link[link], &origin);
                        owners[child] = Owner::Body(k);
                        owner_to_link[child] = Transform::IDENTITY;
                    }
                    None => {
                        owners[child] = owners[link];
                        owner_to_link[child] = compose(&owner_to_link[link], &origin);
                    }
                }
                stack.push(child);
            }
        }

        let mut parts: Vec<Vec<RigidInertia>> = vec![Vec::new(); movable.len()];
        let mut lumped: Vec<Vec<String>> = vec![Vec::new(); movable.len()];
        let mut ignored_links = Vec::new();
        for (l, link) in self.links.iter().enumerate() {
            let below_base = l == base || self.is_below(l, base);
            match owners[l] {
                Owner::Body(k) => {
                    lumped[k].push(link.name.clone());
                    if let Some(inertial) = &link.inertial {
                        parts[k].push(inertial_in_body_frame(
                            inertial,
                            &owner_to_link[l],
                            &mut snapper,
                        ));
                    }
                }
                Owner::Base if below_base => ignored_links.push(link.name.clone()),
                Owner::Base => {}
            }
        }

        let mut joints = Vec::with_capacity(movable.len());
        for (k, &j) in movable.iter().enumerate() {
            let joint = &self.joints[j];
            let (kind, bounded) = match joint.kind {
                JointType::Prismatic => (ChainJointKind::Prismatic, true),
                JointType::Revolute => (ChainJointKind::Revolute, true),
                _ => (ChainJointKind::Revolute, false),
            };
            let limit = joint.limit.map_or(
                ChainLimit {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    effort: f64::INFINITY,
                    velocity: f64::INFINITY,
                },
                |l| ChainLimit {
                    lower: if bounded { l.lower } else { f64::NEG_INFINITY },
                    upper: if bounded { l.upper } else { f64::INFINITY },
                    effort: l.effort,
                    velocity: l.velocity,
                },
            );
            joints.push(ChainJoint {
                name: joint.name.clone(),
                child_link: self.links[self.child_link(j)].name.clone(),
                kind,
                parent_to_joint: parent_to_joint[k],
                axis: joint.axis,
                limit,
                body: combine_inertias(&parts[k]),
            });
        }

        let mut tip_transform = owner_to_link[tip];
        if let Some(tool) = &options.tool {
            tip_transform = compose(&tip_transform, tool);
        }
        let canonicalized_joints = canonicalize_axes(
            &mut joints,
            &mut tip_transform,
            &mut snapper,
            options.canonicalize_axes,
        );
        for joint in &mut joints {
            snapper.transform(&mut joint.parent_to_joint);
        }
        snapper.transform(&mut tip_transform);

        check_finite(&joints, &tip_transform)?;
        let chain = Chain {
            robot_name: self.name.clone(),
            base_link: self.links[base].name.clone(),
            tip_link: self.links[tip].name.clone(),
            joints,
            tip: tip_transform,
        };
        let bodies = chain
            .joints
            .iter()
            .zip(lumped)
            .map(|(joint, links)| LumpedBody {
                joint: joint.name.clone(),
                body: joint.child_link.clone(),
                links,
                mass: joint.body.mass,
            })
            .collect();
        let tree = tree_text(self, &chain, &owners);
        let report = ChainReport {
            bodies,
            ignored_links,
            snapped: SnapReport {
                count: snapper.count,
                max_change: snapper.max_change,
            },
            canonicalized_joints,
            tree,
        };
        Ok((chain, report))
    }

    /// Whether `link` is a strict descendant of `ancestor`.
    fn is_below(&self, link: usize, ancestor: usize) -> bool {
        let mut current = link;
        while let Some(parent) = self.parent_link(current) {
            if parent == ancestor {
                return true;
            }
            current = parent;
        }
        false
    }

    /// The leaves of the subtree at `base`, in depth-first document order.
    pub(crate) fn leaves_below(&self, base: usize) -> Vec<usize> {
        let mut leaves = Vec::new();
        let mut stack = vec![base];
        while let Some(link) = stack.pop() {
            let children = &self.child_joints[link];
            if children.is_empty() {
                leaves.push(link);
            }
            stack.extend(children.iter().rev().map(|&j| self.child_link(j)));
        }
        leaves
    }

    fn single_leaf_below(&self, base: usize) -> Result<usize, UrdfError> {
        match self.leaves_below(base).as_slice() {
            [leaf] => Ok(*leaf),
            leaves => Err(UrdfError::AmbiguousTip {
                base: self.links[base].name.clone(),
                leaves: leaves.iter().map(|&l| self.links[l].name.clone()).collect(),
            }),
        }
    }

    /// Joint indices on the path base → tip, in that order.
    fn path_joints(&self, base: usize, tip: usize) -> Result<Vec<usize>, UrdfError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(j) = self.parent_joint[link] else {
                return Err(UrdfError::TipNotBelowBase {
                    base: self.links[base].name.clone(),
                    tip: self.links[tip].name.clone(),
                });
            };
            path.push(j);
            link = self.joint_links[j].0;
        }
        path.reverse();
        Ok(path)
    }
}

fn validate_options(options: &ChainOptions) -> Result<(), UrdfError> {
    if !(options.snap_tolerance >= 0.0 && options.snap_tolerance.is_finite()) {
        return Err(UrdfError::InvalidOption {
            option: "snap_tolerance",
            problem: format!("{} is not a finite number ≥ 0", options.snap_tolerance),
        });
    }
    if let Some(tool) = &options.tool {
        let finite = tool
            .rotation
            .iter()
            .flatten()
            .chain(tool.translation.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(UrdfError::InvalidOption {
                option: "tool",
                problem: "the tool transform has non-finite entries".to_owned(),
            });
        }
    }
    Ok(())
}

/// Every number of the chain must be finite (URDF numbers near f64::MAX can overflow).
fn check_finite(joints: &[ChainJoint], tip: &Transform) -> Result<(), UrdfError> {
    let transform_finite = |t: &Transform| {
        t.rotation
            .iter()
            .flatten()
            .chain(t.translation.iter())
            .all(|v| v.is_finite())
    };
    for joint in joints {
        let body = &joint.body;
        let body_finite = body.mass.is_finite()
            && body.com.iter().all(|v| v.is_finite())
            && body.inertia.iter().flatten().all(|v| v.is_finite());
        if !(body_finite && transform_finite(&joint.parent_to_joint)) {
            return Err(UrdfError::NonFiniteChain {
                joint: joint.name.clone(),
            });
        }
    }
    if !transform_finite(tip) {
        return Err(UrdfError::NonFiniteChain {
            joint: "tip".to_owned(),
        });
    }
    Ok(())
}
