//! Typed errors of URDF parsing, validation and chain selection.
//!
//! Every variant names the element it concerns (link or joint name, or the XML element)
//! and, where the position is known, the 1-based line in the URDF text.

use thiserror::Error;

/// Everything that can go wrong reading a URDF or selecting a chain from it.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum UrdfError {
    /// The text is not well-formed XML (includes truncated documents).
    #[error("line {line}: malformed XML: {message}")]
    Xml {
        /// 1-based line of the error.
        line: usize,
        /// What the XML reader reported.
        message: String,
    },
    /// The document element is not `<robot>`.
    #[error("line {line}: the document element is <{found}>, expected <robot>")]
    NotARobot {
        /// 1-based line of the document element.
        line: usize,
        /// The element found instead.
        found: String,
    },
    /// The robot has no links.
    #[error("robot '{robot}' has no links")]
    NoLinks {
        /// Robot name.
        robot: String,
    },
    /// A required attribute is missing.
    #[error("line {line}: {element}: missing attribute '{attribute}'")]
    MissingAttribute {
        /// The element, e.g. `joint 'j1' <origin>`.
        element: String,
        /// Attribute name.
        attribute: String,
        /// 1-based line.
        line: usize,
    },
    /// A required child element is missing.
    #[error("line {line}: {element}: missing <{child}> element")]
    MissingElement {
        /// The element, e.g. `joint 'j1'`.
        element: String,
        /// Name of the missing child element.
        child: String,
        /// 1-based line.
        line: usize,
    },
    /// An attribute that should hold numbers holds something else.
    #[error("line {line}: {element}: attribute '{attribute}' = \"{value}\" is not a number")]
    InvalidNumber {
        /// The element.
        element: String,
        /// Attribute name.
        attribute: String,
        /// The offending text.
        value: String,
        /// 1-based line.
        line: usize,
    },
    /// An attribute holds the wrong number of numbers (e.g. "1 2" for xyz).
    #[error("line {line}: {element}: attribute '{attribute}' = \"{value}\" has {found} numbers, expected {expected}")]
    WrongNumberCount {
        /// The element.
        element: String,
        /// Attribute name.
        attribute: String,
        /// The offending text.
        value: String,
        /// Numbers expected.
        expected: usize,
        /// Numbers found.
        found: usize,
        /// 1-based line.
        line: usize,
    },
    /// An attribute holds NaN or an infinity.
    #[error("line {line}: {element}: attribute '{attribute}' = \"{value}\" is not finite")]
    NonFinite {
        /// The element.
        element: String,
        /// Attribute name.
        attribute: String,
        /// The offending text.
        value: String,
        /// 1-based line.
        line: usize,
    },
    /// `floating` or `planar` joints, which a serial chain cannot represent.
    #[error("line {line}: joint '{joint}': joint type '{kind}' is not supported")]
    UnsupportedJointType {
        /// Joint name.
        joint: String,
        /// The type attribute.
        kind: String,
        /// 1-based line.
        line: usize,
    },
    /// A joint type that URDF does not define.
    #[error("line {line}: joint '{joint}': unknown joint type '{kind}'")]
    UnknownJointType {
        /// Joint name.
        joint: String,
        /// The type attribute.
        kind: String,
        /// 1-based line.
        line: usize,
    },
    /// Two links share a name.
    #[error("line {line}: link '{name}' is defined twice (first on line {first_line})")]
    DuplicateLink {
        /// Link name.
        name: String,
        /// Line of the second definition.
        line: usize,
        /// Line of the first definition.
        first_line: usize,
    },
    /// Two joints share a name.
    #[error("line {line}: joint '{name}' is defined twice (first on line {first_line})")]
    DuplicateJoint {
        /// Joint name.
        name: String,
        /// Line of the second definition.
        line: usize,
        /// Line of the first definition.
        first_line: usize,
    },
    /// A joint refers to a link that does not exist.
    #[error("line {line}: joint '{joint}': {role} link '{link}' does not exist")]
    UnknownLink {
        /// Joint name.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link name.
        link: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A mimic element refers to a joint that does not exist.
    #[error("line {line}: joint '{joint}': mimicked joint '{mimicked}' does not exist")]
    UnknownMimicJoint {
        /// Joint name.
        joint: String,
        /// The missing joint name.
        mimicked: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A link is the child of two joints.
    #[error(
        "line {line}: link '{link}' has two parent joints, '{first_joint}' and '{second_joint}'"
    )]
    MultipleParents {
        /// Link name.
        link: String,
        /// The first joint naming it as child.
        first_joint: String,
        /// The second joint naming it as child.
        second_joint: String,
        /// 1-based line of the second joint.
        line: usize,
    },
    /// The joints form a cycle.
    #[error(
        "line {line}: the kinematic tree has a cycle through link '{link}' (joints: {joints})"
    )]
    Cycle {
        /// A link on the cycle.
        link: String,
        /// The joints on the cycle, comma-separated.
        joints: String,
        /// 1-based line of the joint that closes the cycle (whose child is `link`).
        line: usize,
    },
    /// More than one link has no parent joint.
    #[error("line {line}: the robot has several root links: {}", roots.join(", "))]
    MultipleRoots {
        /// The links without parent joint.
        roots: Vec<String>,
        /// 1-based line of the second root link (the first that cannot be the root).
        line: usize,
    },
    /// A link with negative mass.
    #[error("line {line}: link '{link}': negative mass {mass}")]
    NegativeMass {
        /// Link name.
        link: String,
        /// The mass value.
        mass: f64,
        /// 1-based line of the link.
        line: usize,
    },
    /// An inertia tensor with a negative principal moment.
    #[error("line {line}: link '{link}': inertia is not positive semi-definite (principal moments {moments:?})")]
    InertiaNotPositiveDefinite {
        /// Link name.
        link: String,
        /// Principal moments, ascending.
        moments: [f64; 3],
        /// 1-based line of the link.
        line: usize,
    },
    /// An inertia tensor whose principal moments break the triangle inequality (a warning
    /// unless `--strict`: not realisable, but positive definite).
    #[error(
        "line {line}: link '{link}': principal moments {moments:?} break the triangle inequality (λ₃ − λ₁ − λ₂ = {relative_excess:.3e}·λ₃): not realisable by a mass distribution, but positive semi-definite, so it keeps M positive definite"
    )]
    InertiaTriangleInequality {
        /// Link name.
        link: String,
        /// Principal moments, ascending.
        moments: [f64; 3],
        /// (λ₃ − λ₁ − λ₂) / λ₃.
        relative_excess: f64,
        /// 1-based line of the link.
        line: usize,
    },
    /// A movable joint with a zero axis.
    #[error("line {line}: joint '{joint}': axis is zero")]
    ZeroAxis {
        /// Joint name.
        joint: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// Inconsistent limits (lower > upper, negative effort or velocity).
    #[error("line {line}: joint '{joint}': invalid limit: {problem}")]
    InvalidLimit {
        /// Joint name.
        joint: String,
        /// What is wrong.
        problem: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// The requested base link does not exist.
    #[error("base link '{name}' does not exist")]
    UnknownBase {
        /// The requested name.
        name: String,
    },
    /// The requested tip link does not exist.
    #[error("tip link '{name}' does not exist")]
    UnknownTip {
        /// The requested name.
        name: String,
    },
    /// The tip link is not a descendant of the base link.
    #[error("tip link '{tip}' is not below base link '{base}'")]
    TipNotBelowBase {
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// No tip given and the base has several leaves below it.
    #[error("base link '{base}' has several leaves, choose a tip: {}", leaves.join(", "))]
    AmbiguousTip {
        /// Base link.
        base: String,
        /// The leaf links below the base.
        leaves: Vec<String>,
    },
    /// A mimic joint lies on the chain (mimic coupling is not supported).
    #[error("line {line}: joint '{joint}' on the chain mimics joint '{mimicked}' (unsupported)")]
    MimicOnChain {
        /// Joint name.
        joint: String,
        /// The mimicked joint.
        mimicked: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A requested task frame link does not exist.
    #[error("task frame '{name}': no link of that name")]
    UnknownFrame {
        /// The requested link name.
        name: String,
    },
    /// The same task frame was requested twice.
    #[error("task frame '{name}' is requested twice")]
    DuplicateFrame {
        /// The link name.
        name: String,
    },
    /// A task frame link is not below the base link.
    #[error("line {line}: task frame link '{frame}' is not below base link '{base}'")]
    FrameNotBelowBase {
        /// Base link.
        base: String,
        /// The frame's link.
        frame: String,
        /// 1-based line of the frame's `<link>`.
        line: usize,
    },
    /// A joint to lock does not exist.
    #[error("locked joint '{name}': no joint of that name")]
    UnknownLockedJoint {
        /// The requested joint name.
        name: String,
    },
    /// A joint to lock is fixed already.
    #[error("line {line}: locked joint '{name}' is a fixed joint (nothing to lock)")]
    LockedFixedJoint {
        /// Joint name.
        name: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// The same joint was locked twice.
    #[error("line {line}: joint '{name}' is locked twice")]
    DuplicateLock {
        /// Joint name.
        name: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A locked joint's value is not finite.
    #[error("line {line}: locked joint '{name}': value {value} is not a finite number")]
    NonFiniteLock {
        /// Joint name.
        name: String,
        /// The value given.
        value: f64,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A mimic joint in the whole tree (a warning: it is an independent coordinate).
    #[error("line {line}: joint '{joint}' mimics '{mimicked}': modelled as an independent coordinate (as Pinocchio's default)")]
    MimicJoint {
        /// Joint name.
        joint: String,
        /// The mimicked joint.
        mimicked: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A movable joint whose whole subtree has neither mass nor inertia (a warning: the
    /// kinematics are fine, but M is singular, so forward dynamics is undefined).
    #[error("line {line}: joint '{joint}' moves only massless, inertia-free links: M is singular (forward dynamics undefined); lock it with --lock {joint} for dynamics")]
    MasslessSubtree {
        /// Joint name (the top-most joint of the massless subtree).
        joint: String,
        /// 1-based line of the joint.
        line: usize,
    },
    /// A tool offset was given without a tip (each task frame carries its own offset).
    #[error("a tool offset needs a tip link (--tip); give the offset to a task frame instead")]
    ToolWithoutTip,
    /// Composing the chain overflowed (URDF numbers near the f64 range).
    #[error(
        "chain body of joint '{joint}': transform or inertia overflowed to a non-finite value"
    )]
    NonFiniteChain {
        /// The chain joint (or `tip`) whose data overflowed.
        joint: String,
    },
    /// A chain option is invalid (negative or NaN tolerance, non-finite tool offset).
    #[error("invalid chain option {option}: {problem}")]
    InvalidOption {
        /// Option name.
        option: &'static str,
        /// What is wrong.
        problem: String,
    },
}
