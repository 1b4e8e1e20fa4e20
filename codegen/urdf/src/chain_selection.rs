//! Model selection: the serial chain base → tip or the whole tree below the base, its
//! movable joints (depth-first), fixed and locked joints folded into constant
//! transforms, every rigidly attached link lumped into its body, and the task frames.

use crate::axis_canonicalization::canonicalize_axes;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::chain::{
    Chain, ChainJoint, ChainJointKind, ChainLimit, RigidInertia, TaskFrame, Transform,
};
use crate::chain_report::{tree_text, ChainReport, LumpedBody, SnapReport};
use crate::error::UrdfError;
use crate::inertia_validation::{principal_moments, validate_inertial, INERTIA_NEGATIVE_WARNING};
use crate::lumping::{combine_inertias, inertial_in_body_frame};
use crate::model::{JointType, Urdf};
use crate::rpy_rotation::origin_transform;
use crate::snapping::Snapper;
use crate::transform_algebra::{compose, from_parts};

/// Default snapping tolerance of [`ChainOptions`]: only literals within 1e-13 of an exact
/// constant snap (full-precision π/2 = `1.5707963267948966`), so a URDF rounded to 11–12
/// digits (UR5's `1.57079632679`, Kinova's `3.14159265359`) is taken as written, as
/// Pinocchio takes it. At 1e-12 Kinova's rounded π still snapped and moved its gravity
/// away from Pinocchio's (the history is in docs/validation.md §1).
pub const DEFAULT_SNAP_TOLERANCE: f64 = 1e-13;

/// A task frame to model: a link, with an optional tool offset on it.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOption {
    /// Link name.
    pub link: String,
    /// Extra constant offset on the link frame (tool centre point).
    pub tool: Option<Transform>,
}

/// A movable joint held at a constant value (it becomes a fixed joint).
#[derive(Clone, Debug, PartialEq)]
pub struct LockedJoint {
    /// Joint name.
    pub name: String,
    /// Joint position it is locked at \[rad or m\].
    pub value: f64,
}

/// How to cut the model (a serial chain or the whole tree) out of the URDF tree.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainOptions {
    /// Base link (default: the root link).
    pub base: Option<String>,
    /// Tip link. [`Urdf::chain`]: default the single leaf below the base. [`Urdf::tree`]:
    /// when given, only the joints on the path base → tip move (the serial chain).
    pub tip: Option<String>,
    /// Extra constant offset on the tip frame (tool centre point).
    pub tool: Option<Transform>,
    /// Further task frames (after the tip, if any), each with its own tool offset.
    pub frames: Vec<FrameOption>,
    /// Movable joints held at constant values (folded like fixed joints).
    pub locked: Vec<LockedJoint>,
    /// Snapping tolerance for constants (0 disables snapping).
    pub snap_tolerance: f64,
    /// Rotate joint frames so every axis is ±x/±y/±z (non-coordinate axes become +z).
    pub canonicalize_axes: bool,
    /// Every warning (small inertia violations, mimic joints, a missing robot name) is
    /// an error instead.
    pub strict: bool,
}

impl Default for ChainOptions {
    fn default() -> Self {
        ChainOptions {
            base: None,
            tip: None,
            tool: None,
            frames: Vec::new(),
            locked: Vec::new(),
            snap_tolerance: DEFAULT_SNAP_TOLERANCE,
            canonicalize_axes: true,
            strict: false,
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

/// Which joints of the subtree below the base become coordinates.
enum Selection {
    /// Only the joints on the path base → tip (mimic joints on it are an error).
    Path(usize),
    /// Every movable joint below the base (mimic joints are independent coordinates).
    WholeTree,
}

impl Urdf {
    /// The serial chain base → tip with lumped bodies, and a report of what was done.
    /// Extra task frames (`options.frames`) may be on any link below the base.
    pub fn chain(&self, options: &ChainOptions) -> Result<(Chain, ChainReport), UrdfError> {
        validate_options(options)?;
        let base = self.base_index(options)?;
        let tip = match &options.tip {
            Some(name) => self.tip_index(name)?,
            None => self.single_leaf_below(base)?,
        };
        self.select(options, base, Selection::Path(tip))
    }

    /// The whole kinematic tree below the base: every movable joint except the locked
    /// ones, numbered depth-first in URDF document order (parents before children).
    /// With `options.tip` this is [`Urdf::chain`]. The task frames are `options.frames`;
    /// without any, the single leaf below the base when there is exactly one (with
    /// `options.tool`), else none.
    pub fn tree(&self, options: &ChainOptions) -> Result<(Chain, ChainReport), UrdfError> {
        if options.tip.is_some() {
            return self.chain(options);
        }
        validate_options(options)?;
        if options.tool.is_some() && !options.frames.is_empty() {
            return Err(UrdfError::ToolWithoutTip);
        }
        let base = self.base_index(options)?;
        self.select(options, base, Selection::WholeTree)
    }

    fn base_index(&self, options: &ChainOptions) -> Result<usize, UrdfError> {
        match &options.base {
            Some(name) => self
                .link_index
                .get(name)
                .copied()
                .ok_or_else(|| UrdfError::UnknownBase { name: name.clone() }),
            None => Ok(self.root),
        }
    }

    fn tip_index(&self, name: &str) -> Result<usize, UrdfError> {
        self.link_index
            .get(name)
            .copied()
            .ok_or_else(|| UrdfError::UnknownTip {
                name: name.to_owned(),
            })
    }

    /// Locked joints by joint index, validated (exists, movable, once, finite).
    fn locked_values(&self, options: &ChainOptions) -> Result<Vec<Option<f64>>, UrdfError> {
        let mut locked = vec![None; self.joints.len()];
        for lock in &options.locked {
            let Some(j) = self.joints.iter().position(|j| j.name == lock.name) else {
                return Err(UrdfError::UnknownLockedJoint {
                    name: lock.name.clone(),
                });
            };
            let joint = &self.joints[j];
            if joint.kind == JointType::Fixed {
                return Err(UrdfError::LockedFixedJoint {
                    name: joint.name.clone(),
                    line: joint.line,
                });
            }
            if locked[j].is_some() {
                return Err(UrdfError::DuplicateLock {
                    name: joint.name.clone(),
                    line: joint.line,
                });
            }
            if !lock.value.is_finite() {
                return Err(UrdfError::NonFiniteLock {
                    name: joint.name.clone(),
                    value: lock.value,
                    line: joint.line,
                });
            }
            locked[j] = Some(lock.value);
        }
        Ok(locked)
    }

    /// The task frames as (link index, tool offset), validated (exist, once, below base).
    fn frame_links(
        &self,
        options: &ChainOptions,
        base: usize,
        selection: &Selection,
    ) -> Result<Vec<(usize, Option<Transform>)>, UrdfError> {
        let mut frames = Vec::new();
        match selection {
            Selection::Path(tip) => frames.push((*tip, options.tool)),
            Selection::WholeTree if options.frames.is_empty() => {
                if let [leaf] = self.leaves_below(base).as_slice() {
                    frames.push((*leaf, options.tool));
                } else if options.tool.is_some() {
                    return Err(UrdfError::ToolWithoutTip);
                }
            }
            Selection::WholeTree => {}
        }
        for frame in &options.frames {
            let Some(&link) = self.link_index.get(&frame.link) else {
                return Err(UrdfError::UnknownFrame {
                    name: frame.link.clone(),
                });
            };
            if frames.iter().any(|&(l, _)| l == link) {
                return Err(UrdfError::DuplicateFrame {
                    name: frame.link.clone(),
                });
            }
            frames.push((link, frame.tool));
        }
        let first_requested = usize::from(matches!(selection, Selection::Path(_)));
        for &(link, _) in &frames[first_requested.min(frames.len())..] {
            if link != base && !self.is_below(link, base) {
                return Err(UrdfError::FrameNotBelowBase {
                    base: self.links[base].name.clone(),
                    frame: self.links[link].name.clone(),
                    line: self.links[link].line,
                });
            }
        }
        Ok(frames)
    }

    /// Cuts the model: the selected movable joints (depth-first), fixed and locked joints
    /// folded into constant transforms, every link lumped into the body it moves with.
    fn select(
        &self,
        options: &ChainOptions,
        base: usize,
        selection: Selection,
    ) -> Result<(Chain, ChainReport), UrdfError> {
        let locked = self.locked_values(options)?;
        let frame_links = self.frame_links(options, base, &selection)?;
        let mut warnings: Vec<UrdfError> = self.warnings.clone();
        let mut is_coordinate = vec![false; self.joints.len()];
        match selection {
            Selection::Path(tip) => {
                for j in self.path_joints(base, tip)? {
                    let joint = &self.joints[j];
                    if joint.kind == JointType::Fixed || locked[j].is_some() {
                        continue;
                    }
                    if let Some(mimic) = &joint.mimic {
                        return Err(UrdfError::MimicOnChain {
                            joint: joint.name.clone(),
                            mimicked: mimic.joint.clone(),
                            line: joint.line,
                        });
                    }
                    is_coordinate[j] = true;
                }
            }
            Selection::WholeTree => {
                for (j, joint) in self.joints.iter().enumerate() {
                    let (parent, _) = self.joint_links[j];
                    let below = parent == base || self.is_below(parent, base);
                    is_coordinate[j] =
                        below && joint.kind != JointType::Fixed && locked[j].is_none();
                    if is_coordinate[j] {
                        if let Some(mimic) = &joint.mimic {
                            warnings.push(UrdfError::MimicJoint {
                                joint: joint.name.clone(),
                                mimicked: mimic.joint.clone(),
                                line: joint.line,
                            });
                        }
                    }
                }
            }
        }

        let mut snapper = Snapper::new(options.snap_tolerance);
        let mut owners = vec![Owner::Base; self.links.len()];
        let mut owner_to_link = vec![Transform::IDENTITY; self.links.len()];
        let mut movable: Vec<usize> = Vec::new();
        let mut parents: Vec<Option<usize>> = Vec::new();
        let mut parent_to_joint: Vec<Transform> = Vec::new();
        // Depth-first walk below the base, children in document order: a joint's index is
        // assigned when it is visited, so parents come before their children.
        let mut stack: Vec<usize> = self.child_joints[base].iter().rev().copied().collect();
        while let Some(j) = stack.pop() {
            let (link, child) = self.joint_links[j];
            let joint = &self.joints[j];
            let origin = origin_transform(&joint.origin, &mut snapper);
            if is_coordinate[j] {
                let k = movable.len();
                movable.push(j);
                parents.push(match owners[link] {
                    Owner::Body(p) => Some(p),
                    Owner::Base => None,
                });
                parent_to_joint.push(compose(&owner_to_link[link], &origin));
                owners[child] = Owner::Body(k);
                owner_to_link[child] = Transform::IDENTITY;
            } else {
                let motion = match locked[j] {
                    Some(value) => joint_motion(joint.kind, &joint.axis, value),
                    None => Transform::IDENTITY,
                };
                owners[child] = owners[link];
                owner_to_link[child] = compose(&compose(&owner_to_link[link], &origin), &motion);
            }
            stack.extend(self.child_joints[child].iter().rev().copied());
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
                        // Only inertias that enter the model are validated.
                        warnings.extend(validate_inertial(&link.name, link.line, inertial)?);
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

        let bodies: Vec<RigidInertia> = parts.iter().map(|p| combine_inertias(p)).collect();
        // The lumped body (what enters M) must itself be positive semi-definite about its
        // centre of mass: a sum of parts that pass is, up to the warned slivers.
        for (k, body) in bodies.iter().enumerate() {
            let moments = principal_moments(&body.inertia);
            if moments[0].is_nan() || moments[0] < INERTIA_NEGATIVE_WARNING {
                let joint = movable[k];
                let link = self.child_link(joint);
                return Err(UrdfError::InertiaNotPositiveDefinite {
                    link: self.links[link].name.clone(),
                    moments,
                    line: self.links[link].line,
                });
            }
        }

        // A joint moving only massless, inertia-free bodies has a zero row and column in M
        // (the subtree's total mass and rotational inertia, children first).
        let mut subtree_empty: Vec<bool> = bodies
            .iter()
            .map(|b| b.mass <= 0.0 && b.inertia.iter().flatten().all(|&x| x == 0.0))
            .collect();
        for k in (0..movable.len()).rev() {
            if let Some(p) = parents[k] {
                subtree_empty[p] &= subtree_empty[k];
            }
        }
        for (k, &j) in movable.iter().enumerate() {
            if subtree_empty[k] && !parents[k].is_some_and(|p| subtree_empty[p]) {
                warnings.push(UrdfError::MasslessSubtree {
                    joint: self.joints[j].name.clone(),
                    line: self.joints[j].line,
                });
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
                parent: parents[k],
                child_link: self.links[self.child_link(j)].name.clone(),
                kind,
                parent_to_joint: parent_to_joint[k],
                axis: joint.axis,
                limit,
                body: bodies[k],
            });
        }

        let mut frames: Vec<TaskFrame> = frame_links
            .iter()
            .map(|&(link, tool)| {
                let offset = match &tool {
                    Some(tool) => compose(&owner_to_link[link], tool),
                    None => owner_to_link[link],
                };
                TaskFrame {
                    link: self.links[link].name.clone(),
                    body: match owners[link] {
                        Owner::Body(k) => Some(k),
                        Owner::Base => None,
                    },
                    offset,
                }
            })
            .collect();
        let canonicalized_joints = canonicalize_axes(
            &mut joints,
            &mut frames,
            &mut snapper,
            options.canonicalize_axes,
        );
        for joint in &mut joints {
            snapper.transform(&mut joint.parent_to_joint);
        }
        for frame in &mut frames {
            snapper.transform(&mut frame.offset);
        }

        check_finite(&joints, &frames)?;
        if options.strict {
            if let Some(first) = warnings.first() {
                return Err(first.clone());
            }
        }
        let chain = Chain {
            robot_name: self.name.clone(),
            base_link: self.links[base].name.clone(),
            joints,
            frames,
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
            leaves: self
                .leaves_below(base)
                .iter()
                .map(|&l| self.links[l].name.clone())
                .collect(),
            warnings: warnings.iter().map(ToString::to_string).collect(),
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
fn check_finite(joints: &[ChainJoint], frames: &[TaskFrame]) -> Result<(), UrdfError> {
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
    if frames.iter().any(|f| !transform_finite(&f.offset)) {
        return Err(UrdfError::NonFiniteChain {
            joint: "tip".to_owned(),
        });
    }
    Ok(())
}

/// The joint's own motion at position `value`: a rotation by `value` about the (unit)
/// axis, or a translation by `value` along it.
fn joint_motion(kind: JointType, axis: &[f64; 3], value: f64) -> Transform {
    let axis = Vector3::from(*axis);
    let norm = axis.norm();
    if norm == 0.0 {
        return Transform::IDENTITY;
    }
    let unit = axis / norm;
    match kind {
        JointType::Prismatic => from_parts(&Matrix3::identity(), &(unit * value)),
        JointType::Fixed => Transform::IDENTITY,
        JointType::Revolute | JointType::Continuous => {
            let rotation = Rotation3::from_axis_angle(&Unit::new_unchecked(unit), value);
            from_parts(rotation.matrix(), &Vector3::zeros())
        }
    }
}
