//! The whole pipeline: URDF text + options → generated Rust module.
//!
//! parse and validate (`urdf_model`) → cut and lump the chain → derive every term on
//! symbolic scalars (`derive`) → emit straight-line Rust (`emit`).

use std::fmt::Write;
use std::time::Instant;

use robot_model::{JointLimit, JointType};
use sha2::{Digest, Sha256};
use thiserror::Error;
use urdf_model::{
    Chain, ChainJointKind, ChainOptions, ChainReport, FrameOption, LockedJoint, Transform,
    UrdfError,
};

use symbolic::{Expr, Graph};

use crate::emit::{self, EmitError, EmittedModule, ModuleMeta};
use crate::ModelExprs;

/// Options of one code generation run.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Base link (default: the URDF root link).
    pub base: Option<String>,
    /// Tip link: only the joints on the path base → tip move (the serial chain). Without
    /// it the whole tree below the base is modelled.
    pub tip: Option<String>,
    /// Task frames (after the tip, if any), each with an optional tool offset. Without a
    /// tip and without frames, the single leaf below the base (if there is one).
    pub frames: Vec<FrameOption>,
    /// Movable joints held at constant values.
    pub locked: Vec<LockedJoint>,
    /// Treat every warning (small inertia violations, mimic joints, no robot name) as an error.
    pub strict: bool,
    /// Tool frame offset on the tip: translation [m].
    pub tool_xyz: [f64; 3],
    /// Tool frame offset on the tip: roll, pitch, yaw [rad] (URDF convention).
    pub tool_rpy: [f64; 3],
    /// Gravity vector in the base frame [m/s²].
    pub gravity: [f64; 3],
    /// URDF constants within this distance of 0, ±1 or exact angles are snapped (0 disables).
    pub snap_tolerance: f64,
    /// Module name (default: derived from the robot name).
    pub name: Option<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            base: None,
            tip: None,
            frames: Vec::new(),
            locked: Vec::new(),
            strict: false,
            tool_xyz: [0.0; 3],
            tool_rpy: [0.0; 3],
            gravity: [0.0, 0.0, -9.81],
            snap_tolerance: urdf_model::DEFAULT_SNAP_TOLERANCE,
            name: None,
        }
    }
}

/// A generated module and what was learnt generating it.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The module's Rust source.
    pub code: String,
    /// The module name (a Rust identifier).
    pub module_name: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// SHA-256 of the URDF text, hex.
    pub urdf_sha256: String,
    /// The chain that was derived.
    pub chain: Chain,
    /// What chain selection did (lumping, snapping, the tree).
    pub chain_report: ChainReport,
    /// The emitted module with its operation counts.
    pub module: EmittedModule,
    /// The emitter's metadata (needed to wrap the module in a crate).
    pub meta: ModuleMeta,
    /// The expression graph the module was emitted from (for other back-ends, e.g.
    /// [`emit::emit_c`]).
    pub graph: Graph,
    /// The model's terms as nodes of `graph`.
    pub exprs: ModelExprs<Expr>,
    /// Human-readable report: chain, lumping, snapping, operation counts, timings.
    pub report: String,
}

/// Why generation failed.
#[derive(Debug, Error)]
pub enum GenerateError {
    /// The URDF is malformed or the chain cannot be cut from it.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// An option is not usable.
    #[error("invalid option {option}: {problem}")]
    InvalidOption {
        /// The option's name.
        option: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// No task frame was chosen (several leaves, no `--tip` or `--frame`).
    #[error("no task frame: the tree below '{base}' has several leaves ({}); choose them with --frame LINK (or --tip LINK for a serial chain)", leaves.join(", "))]
    NoFrame {
        /// Base link.
        base: String,
        /// The leaf links below the base.
        leaves: Vec<String>,
    },
    /// The chain has no movable joint between base and tip.
    #[error("the chain {base} → {tip} has no movable joint")]
    NoJoints {
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// Emission failed.
    #[error(transparent)]
    Emit(#[from] EmitError),
}

/// Generates the Rust module for `urdf_text` with `options`.
pub fn generate_module(urdf_text: &str, options: &Options) -> Result<Generated, GenerateError> {
    generate_module_with_progress(urdf_text, options, &mut |_| {})
}

/// [`generate_module`], reporting each stage (with its duration) to `progress`.
pub fn generate_module_with_progress(
    urdf_text: &str,
    options: &Options,
    progress: &mut dyn FnMut(&str),
) -> Result<Generated, GenerateError> {
    validate_options(options)?;
    let started = Instant::now();
    let urdf = urdf_model::parse_urdf(urdf_text)?;
    let (chain, chain_report) = urdf.tree(&chain_options(options))?;
    if chain.frames.is_empty() {
        return Err(GenerateError::NoFrame {
            base: chain.base_link.clone(),
            leaves: chain_report.leaves.clone(),
        });
    }
    if chain.dof() == 0 {
        return Err(GenerateError::NoJoints {
            base: chain.base_link.clone(),
            tip: chain.tip_link().to_owned(),
        });
    }
    progress(&format!(
        "parsed '{}': {} from {}, {} DOF, {} frames ({:.0} ms)",
        chain.robot_name,
        if chain.is_serial() { "chain" } else { "tree" },
        chain.base_link,
        chain.dof(),
        chain.frames.len(),
        started.elapsed().as_secs_f64() * 1e3
    ));

    let derive_started = Instant::now();
    let (graph, exprs) = crate::derive::derive_symbolic(&chain, options.gravity);
    progress(&format!(
        "derived FK, J, J̇, J̇q̇ per frame, M, c, g, ID, FD: {} graph nodes ({:.0} ms)",
        graph.len(),
        derive_started.elapsed().as_secs_f64() * 1e3
    ));

    let urdf_sha256 = sha256_hex(urdf_text);
    let module_name = match &options.name {
        Some(name) => name.clone(),
        None => module_name_from(&chain.robot_name),
    };
    let meta = module_meta(&chain, &chain_report, options, &module_name, &urdf_sha256);
    let emit_started = Instant::now();
    let module = emit::emit_module(&graph, &exprs, &meta)?;
    progress(&format!(
        "emitted {} bytes of Rust ({:.0} ms)",
        module.code.len(),
        emit_started.elapsed().as_secs_f64() * 1e3
    ));

    let report = report_text(
        &chain,
        &chain_report,
        &module,
        started.elapsed().as_secs_f64(),
    );
    Ok(Generated {
        code: module.code.clone(),
        module_name,
        dof: chain.dof(),
        urdf_sha256,
        chain,
        chain_report,
        module,
        meta,
        graph,
        exprs,
        report,
    })
}

/// Parses and cuts the chain only (for `codegen inspect`), without deriving.
pub fn inspect_chain(
    urdf_text: &str,
    options: &Options,
) -> Result<(Chain, ChainReport), GenerateError> {
    validate_options(options)?;
    let urdf = urdf_model::parse_urdf(urdf_text)?;
    Ok(urdf.tree(&chain_options(options))?)
}

fn validate_options(options: &Options) -> Result<(), GenerateError> {
    let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
    if !finite(&options.tool_xyz) {
        return Err(invalid("tool_xyz", "must be finite"));
    }
    if !finite(&options.tool_rpy) {
        return Err(invalid("tool_rpy", "must be finite"));
    }
    if !finite(&options.gravity) {
        return Err(invalid("gravity", "must be finite"));
    }
    if !(options.snap_tolerance.is_finite() && options.snap_tolerance >= 0.0) {
        return Err(invalid("snap_tolerance", "must be finite and ≥ 0"));
    }
    if options.snap_tolerance > 1e-3 {
        return Err(invalid(
            "snap_tolerance",
            "must be at most 1e-3 (larger values would change the robot)",
        ));
    }
    if let Some(name) = &options.name {
        if !is_identifier(name) {
            return Err(invalid(
                "name",
                &format!("`{name}` is not a Rust identifier ([A-Za-z_][A-Za-z0-9_]*)"),
            ));
        }
    }
    Ok(())
}

fn invalid(option: &'static str, problem: &str) -> GenerateError {
    GenerateError::InvalidOption {
        option,
        problem: problem.to_owned(),
    }
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn chain_options(options: &Options) -> ChainOptions {
    let has_tool = options.tool_xyz != [0.0; 3] || options.tool_rpy != [0.0; 3];
    ChainOptions {
        base: options.base.clone(),
        tip: options.tip.clone(),
        tool: has_tool.then(|| Transform::from_xyz_rpy(options.tool_xyz, options.tool_rpy)),
        frames: options.frames.clone(),
        locked: options.locked.clone(),
        strict: options.strict,
        snap_tolerance: options.snap_tolerance,
        canonicalize_axes: true,
    }
}

/// A Rust identifier from a robot name: lower case, non-alphanumerics become `_`.
pub fn module_name_from(robot_name: &str) -> String {
    let mut name: String = robot_name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
        name.insert_str(0, "robot_");
    }
    name
}

fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .fold(String::with_capacity(64), |mut hex, byte| {
            let _ = write!(hex, "{byte:02x}");
            hex
        })
}

fn module_meta(
    chain: &Chain,
    report: &ChainReport,
    options: &Options,
    module_name: &str,
    urdf_sha256: &str,
) -> ModuleMeta {
    let header_lines = vec![
        format!("Source URDF SHA-256: {urdf_sha256}"),
        format!(
            "Robot '{}', {} from {}, {} DOF, frames: {}",
            chain.robot_name,
            if chain.is_serial() { "chain" } else { "tree" },
            chain.base_link,
            chain.dof(),
            chain
                .frames
                .iter()
                .map(|f| f.link.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        format!(
            "Locked joints: {}",
            if options.locked.is_empty() {
                "none".to_owned()
            } else {
                options
                    .locked
                    .iter()
                    .map(|l| format!("{} = {}", l.name, l.value))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        ),
        format!(
            "Options: tool_xyz = {:?}, tool_rpy = {:?}, gravity = {:?}, snap_tolerance = {:e}",
            options.tool_xyz, options.tool_rpy, options.gravity, options.snap_tolerance
        ),
        format!(
            "Snapping: {} constants snapped, largest change {:e}",
            report.snapped.count, report.snapped.max_change
        ),
        format!(
            "Axis canonicalisation: {} joint frames rotated{}",
            report.canonicalized_joints.len(),
            if report.canonicalized_joints.is_empty() {
                String::new()
            } else {
                format!(" ({})", report.canonicalized_joints.join(", "))
            }
        ),
        {
            let reduced = urdf_model::reduce_body_frames(chain);
            format!(
                "Body-frame reduction: {} body frames turned about and {} slid along their joint axes, \
                 {} joint angle offsets (docs/codegen.md)",
                reduced.turned_frames,
                reduced.slid_frames,
                reduced.angle_offsets.iter().flatten().count()
            )
        },
    ];
    chain_module_meta(chain, module_name, options.gravity, header_lines)
}

/// The emitter's metadata for `chain`: joint names, types and limits from the chain.
pub fn chain_module_meta(
    chain: &Chain,
    module_name: &str,
    gravity: [f64; 3],
    header_lines: Vec<String>,
) -> ModuleMeta {
    ModuleMeta {
        module_name: module_name.to_owned(),
        robot_name: chain.robot_name.clone(),
        joint_names: chain.joints.iter().map(|j| j.name.clone()).collect(),
        joint_parents: chain.joints.iter().map(|j| j.parent).collect(),
        frame_names: chain.frames.iter().map(|f| f.link.clone()).collect(),
        joint_types: chain
            .joints
            .iter()
            .map(|j| match j.kind {
                ChainJointKind::Revolute => JointType::Revolute,
                ChainJointKind::Prismatic => JointType::Prismatic,
            })
            .collect(),
        joint_limits: chain
            .joints
            .iter()
            .map(|j| JointLimit {
                lower: j.limit.lower,
                upper: j.limit.upper,
                effort: j.limit.effort,
                velocity: j.limit.velocity,
            })
            .collect(),
        gravity,
        header_lines,
    }
}

fn report_text(
    chain: &Chain,
    report: &ChainReport,
    module: &EmittedModule,
    seconds: f64,
) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} from {} ({} DOF), frames: {}",
        if chain.is_serial() { "chain" } else { "tree" },
        chain.base_link,
        chain.dof(),
        chain
            .frames
            .iter()
            .map(|f| f.link.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for warning in &report.warnings {
        let _ = writeln!(text, "warning: {warning}");
    }
    for body in &report.bodies {
        let _ = writeln!(
            text,
            "  {:<28} body {:<24} mass {:>9.4} kg  lumped: {}",
            body.joint,
            body.body,
            body.mass,
            body.links.join(", ")
        );
    }
    if !report.ignored_links.is_empty() {
        let _ = writeln!(
            text,
            "  fixed to the base (ignored): {}",
            report.ignored_links.join(", ")
        );
    }
    let _ = writeln!(
        text,
        "snapping: {} constants, largest change {:e}; axis canonicalisation: {} joints",
        report.snapped.count,
        report.snapped.max_change,
        report.canonicalized_joints.len()
    );
    let _ = writeln!(text, "operation counts:");
    for count in &module.op_counts {
        let _ = writeln!(text, "  {:<22} {}", count.function, count.ops);
    }
    let _ = writeln!(text, "generated in {:.3} s", seconds);
    text
}
