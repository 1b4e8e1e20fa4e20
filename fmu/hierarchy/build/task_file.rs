//! The task file of the multi-task controller FMU (JSON, read with serde at build time):
//! levels of tasks, highest priority first. Parsed and validated here, with errors that
//! name the task and the element at fault, then written out as Rust source
//! (`hierarchy_spec.rs`) that builds the `control::HierarchySpec` in the FMU.
//!
//! ```json
//! { "description": "…", "damping": { "sigma_threshold": 0.01, "lambda_max": 0.05 },
//!   "levels": [
//!     [ { "name": "left_tool", "task": "pose", "link": "left_gripper",
//!         "tool_xyz": [0, 0, 0.1], "axes": ["x", "y", "z", "rx", "ry", "rz"],
//!         "kp": 400, "kd": [40, 40, 40, 40, 40, 40], "weight": 1 } ],
//!     [ { "name": "posture", "task": "posture", "joints": "all", "kp": 25, "kd": 10 } ] ] }
//! ```
//!
//! `task` is `pose`, `position`, `orientation`, `posture` or `joint_limits`; frame tasks
//! name a `link` (optionally with `tool_xyz`/`tool_rpy`) and optionally `axes` (default:
//! all of the task's axes); joint tasks list `joints` by name or `"all"`; `joint_limits`
//! needs `margin` [rad or m]. `kp`, `kd` are one number or one per axis; `kd` defaults to
//! 2√kp (critical damping), `weight` to 1.

use serde::Deserialize;
use std::fmt::Write;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Free text, shown in the FMU's description.
    #[serde(default)]
    pub description: String,
    /// DLS schedule of every level.
    #[serde(default)]
    pub damping: Option<Damping>,
    /// Levels, highest priority first.
    pub levels: Vec<Vec<TaskEntry>>,
}

/// The DLS schedule.
#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// σ_min below which a level is damped.
    pub sigma_threshold: f64,
    /// λ at σ_min = 0.
    pub lambda_max: f64,
}

/// One number or one per axis.
#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
pub enum Gain {
    /// The same on every axis.
    Scalar(f64),
    /// One per axis.
    PerAxis(Vec<f64>),
}

/// `"all"` or a list of joint names.
#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
pub enum Joints {
    /// `"all"`.
    All(String),
    /// Joint names.
    Named(Vec<String>),
}

/// One task as written.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct TaskEntry {
    /// Task name (prefix of its FMU variables).
    pub name: String,
    /// `pose`, `position`, `orientation`, `posture`, `joint_limits`.
    pub task: String,
    /// Frame link (frame tasks).
    pub link: Option<String>,
    /// Tool offset translation [m].
    pub tool_xyz: Option<[f64; 3]>,
    /// Tool offset roll, pitch, yaw [rad].
    pub tool_rpy: Option<[f64; 3]>,
    /// Controlled axes among x, y, z, rx, ry, rz.
    pub axes: Option<Vec<String>>,
    /// Joints (joint tasks).
    pub joints: Option<Joints>,
    /// Joint-limit margin.
    pub margin: Option<f64>,
    /// Stiffness.
    pub kp: Gain,
    /// Damping (default 2√kp).
    pub kd: Option<Gain>,
    /// Weight within the level.
    pub weight: Option<f64>,
}

/// A task frame the model must provide: link and tool offset.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRequest {
    /// Link name.
    pub link: String,
    /// Tool translation.
    pub xyz: [f64; 3],
    /// Tool roll, pitch, yaw.
    pub rpy: [f64; 3],
}

/// What kind of task, resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum ResolvedSpace {
    /// Frame task: kind (`Pose`, `Position`, `Orientation`), frame index, six-axis mask.
    Frame(&'static str, usize, [bool; 6]),
    /// Posture of joint indices.
    Posture(Vec<usize>),
    /// Joint limits of joint indices, margin.
    JointLimits(Vec<usize>, f64),
}

/// A validated task.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedTask {
    /// Name.
    pub name: String,
    /// Space.
    pub space: ResolvedSpace,
    /// K_P per axis (six; joint tasks use element 0).
    pub kp: [f64; 6],
    /// K_D per axis.
    pub kd: [f64; 6],
    /// Weight.
    pub weight: f64,
}

const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Parse the JSON text (error: serde's message with line and column).
pub fn parse(text: &str) -> Result<TaskFile, String> {
    serde_json::from_str(text).map_err(|e| format!("not a valid task file: {e}"))
}

/// The frames the tasks need, in first-use order (frame tasks on the same link and tool
/// share one frame).
pub fn frames(file: &TaskFile) -> Result<Vec<FrameRequest>, String> {
    let mut frames: Vec<FrameRequest> = Vec::new();
    for (level, task) in tasks(file) {
        if !matches!(task.task.as_str(), "pose" | "position" | "orientation") {
            continue;
        }
        let Some(link) = &task.link else {
            return Err(at(level, task, "a frame task needs `link`"));
        };
        let request = FrameRequest {
            link: link.clone(),
            xyz: task.tool_xyz.unwrap_or([0.0; 3]),
            rpy: task.tool_rpy.unwrap_or([0.0; 3]),
        };
        if request
            .xyz
            .iter()
            .chain(&request.rpy)
            .any(|v| !v.is_finite())
        {
            return Err(at(level, task, "`tool_xyz` and `tool_rpy` must be finite"));
        }
        if !frames.contains(&request) {
            frames.push(request);
        }
    }
    Ok(frames)
}

fn tasks(file: &TaskFile) -> impl Iterator<Item = (usize, &TaskEntry)> {
    file.levels
        .iter()
        .enumerate()
        .flat_map(|(level, tasks)| tasks.iter().map(move |task| (level + 1, task)))
}

fn at(level: usize, task: &TaskEntry, what: &str) -> String {
    format!("task `{}` (level {level}): {what}", task.name)
}

fn gains(
    level: usize,
    task: &TaskEntry,
    gain: &Gain,
    axes: usize,
    what: &str,
) -> Result<[f64; 6], String> {
    let values: Vec<f64> = match gain {
        Gain::Scalar(v) => vec![*v; axes],
        Gain::PerAxis(v) if v.len() == axes => v.clone(),
        Gain::PerAxis(v) => {
            return Err(at(
                level,
                task,
                &format!(
                    "`{what}` has {} values, the task has {axes} axes (or give one number)",
                    v.len()
                ),
            ))
        }
    };
    if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
        return Err(at(
            level,
            task,
            &format!("`{what}` must be finite and non-negative"),
        ));
    }
    let mut out = [0.0; 6];
    out[..values.len()].copy_from_slice(&values);
    Ok(out)
}

/// Validate every task against the model's frames and joint names.
pub fn resolve(
    file: &TaskFile,
    frames: &[FrameRequest],
    joint_names: &[String],
) -> Result<Vec<Vec<ResolvedTask>>, String> {
    if file.levels.is_empty() {
        return Err("the task file has no level".to_owned());
    }
    if let Some(d) = file.damping {
        if !(d.sigma_threshold.is_finite()
            && d.sigma_threshold >= 0.0
            && d.lambda_max.is_finite()
            && d.lambda_max >= 0.0)
        {
            return Err(
                "`damping`: sigma_threshold and lambda_max must be finite and >= 0".to_owned(),
            );
        }
    }
    let mut names: Vec<&str> = Vec::new();
    let mut levels = Vec::new();
    for (index, level_tasks) in file.levels.iter().enumerate() {
        let level = index + 1;
        if level_tasks.is_empty() {
            return Err(format!("level {level} has no task"));
        }
        let mut resolved = Vec::new();
        for task in level_tasks {
            let valid_name = task
                .name
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic())
                && task
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !valid_name {
                return Err(at(
                    level,
                    task,
                    "names use letters, digits and underscores and start with a letter",
                ));
            }
            if names.contains(&task.name.as_str()) {
                return Err(at(level, task, "the name is used twice"));
            }
            names.push(&task.name);
            let weight = task.weight.unwrap_or(1.0);
            if !(weight.is_finite() && weight > 0.0) {
                return Err(at(level, task, "`weight` must be positive"));
            }
            let (space, axes) = match task.task.as_str() {
                kind @ ("pose" | "position" | "orientation") => {
                    if task.joints.is_some() || task.margin.is_some() {
                        return Err(at(level, task, "frame tasks take no `joints` or `margin`"));
                    }
                    let allowed: &[usize] = match kind {
                        "pose" => &[0, 1, 2, 3, 4, 5],
                        "position" => &[0, 1, 2],
                        _ => &[3, 4, 5],
                    };
                    let mut mask = [false; 6];
                    match &task.axes {
                        None => allowed.iter().for_each(|&a| mask[a] = true),
                        Some(axes) => {
                            for axis in axes {
                                match AXES.iter().position(|a| a == axis) {
                                    Some(a) if allowed.contains(&a) && !mask[a] => mask[a] = true,
                                    _ => {
                                        return Err(at(level, task, &format!(
                                            "axis `{axis}` is not one of {:?} or is listed twice",
                                            allowed.iter().map(|&a| AXES[a]).collect::<Vec<_>>()
                                        )))
                                    }
                                }
                            }
                        }
                    }
                    if !mask.iter().any(|&m| m) {
                        return Err(at(level, task, "`axes` selects no axis"));
                    }
                    let request = FrameRequest {
                        link: task.link.clone().unwrap_or_default(),
                        xyz: task.tool_xyz.unwrap_or([0.0; 3]),
                        rpy: task.tool_rpy.unwrap_or([0.0; 3]),
                    };
                    let frame = frames
                        .iter()
                        .position(|f| *f == request)
                        .ok_or_else(|| at(level, task, "frame missing from the model"))?;
                    let kind_name = match kind {
                        "pose" => "Pose",
                        "position" => "Position",
                        _ => "Orientation",
                    };
                    (ResolvedSpace::Frame(kind_name, frame, mask), allowed.len())
                }
                kind @ ("posture" | "joint_limits") => {
                    if task.link.is_some() || task.axes.is_some() || task.tool_xyz.is_some() || task.tool_rpy.is_some() {
                        return Err(at(level, task, "joint tasks take no `link`, `axes` or tool offset"));
                    }
                    let joints = match &task.joints {
                        None => return Err(at(level, task, "needs `joints` (names or \"all\")")),
                        Some(Joints::All(all)) if all == "all" => (0..joint_names.len()).collect(),
                        Some(Joints::All(other)) => {
                            return Err(at(level, task, &format!("`joints` is {other:?}: give a list of joint names or \"all\"")))
                        }
                        Some(Joints::Named(list)) => {
                            let mut indices = Vec::new();
                            for name in list {
                                match joint_names.iter().position(|j| j == name) {
                                    Some(i) if !indices.contains(&i) => indices.push(i),
                                    Some(_) => return Err(at(level, task, &format!("joint `{name}` is listed twice"))),
                                    None => {
                                        return Err(at(level, task, &format!(
                                            "joint `{name}` is not a movable joint of the model (joints: {})",
                                            joint_names.join(", ")
                                        )))
                                    }
                                }
                            }
                            indices
                        }
                    };
                    if joints.is_empty() {
                        return Err(at(level, task, "`joints` is empty"));
                    }
                    if kind == "posture" {
                        if task.margin.is_some() {
                            return Err(at(level, task, "`margin` belongs to joint_limits tasks"));
                        }
                        (ResolvedSpace::Posture(joints), 1)
                    } else {
                        let margin = task.margin.ok_or_else(|| at(level, task, "joint_limits needs `margin`"))?;
                        if !(margin.is_finite() && margin > 0.0) {
                            return Err(at(level, task, "`margin` must be positive"));
                        }
                        (ResolvedSpace::JointLimits(joints, margin), 1)
                    }
                }
                other => {
                    return Err(at(level, task, &format!(
                        "unknown task `{other}` (pose, position, orientation, posture, joint_limits)"
                    )))
                }
            };
            let kp = gains(level, task, &task.kp, axes, "kp")?;
            let kd = match &task.kd {
                Some(kd) => gains(level, task, kd, axes, "kd")?,
                None => kp.map(|k| 2.0 * k.sqrt()),
            };
            resolved.push(ResolvedTask {
                name: task.name.clone(),
                space,
                kp: widen(&kp, &space_axes(&task.task)),
                kd: widen(&kd, &space_axes(&task.task)),
                weight,
            });
        }
        levels.push(resolved);
    }
    Ok(levels)
}

/// The six-axis slots a task's per-axis gains go to (orientation tasks: 3..6).
fn space_axes(task: &str) -> Vec<usize> {
    match task {
        "orientation" => vec![3, 4, 5],
        "position" => vec![0, 1, 2],
        "pose" => vec![0, 1, 2, 3, 4, 5],
        _ => vec![0],
    }
}

fn widen(values: &[f64; 6], slots: &[usize]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (i, &slot) in slots.iter().enumerate() {
        out[slot] = values[i];
    }
    out
}

/// Rust source building the `control::HierarchySpec` and the damping (for `hierarchy_spec.rs`).
pub fn rust_source(
    file: &TaskFile,
    levels: &[Vec<ResolvedTask>],
    frames: &[FrameRequest],
) -> String {
    let mut out = String::new();
    let damping = file.damping.unwrap_or(Damping {
        sigma_threshold: 0.01,
        lambda_max: 0.05,
    });
    let _ = writeln!(
        out,
        "/// Links of the task frames (with their tool offsets xyz, rpy)."
    );
    let _ = writeln!(
        out,
        "pub const FRAME_LINKS: [(&str, [f64; 3], [f64; 3]); {}] = [",
        frames.len()
    );
    for f in frames {
        let _ = writeln!(out, "    ({:?}, {:?}, {:?}),", f.link, f.xyz, f.rpy);
    }
    let _ = writeln!(
        out,
        "];\n/// The task file's description.\npub const DESCRIPTION: &str = {:?};",
        file.description
    );
    let _ = writeln!(
        out,
        "/// DLS schedule of every level.\npub const DAMPING: control::LevelDamping = control::LevelDamping {{ sigma_threshold: {:?}, lambda_max: {:?} }};",
        damping.sigma_threshold, damping.lambda_max
    );
    let _ = writeln!(out, "/// The hierarchy of the task file.\npub fn hierarchy_spec() -> control::HierarchySpec {{\n    use control::{{TaskGains, TaskSpace, TaskSpec}};\n    control::HierarchySpec {{ levels: vec![");
    for level in levels {
        let _ = writeln!(out, "        vec![");
        for task in level {
            let space = match &task.space {
                ResolvedSpace::Frame("Pose", frame, mask) => {
                    format!("TaskSpace::Pose {{ frame: {frame}, mask: {mask:?} }}")
                }
                ResolvedSpace::Frame(kind, frame, mask) => {
                    let three: Vec<bool> = if *kind == "Position" {
                        mask[..3].to_vec()
                    } else {
                        mask[3..].to_vec()
                    };
                    format!(
                        "TaskSpace::{kind} {{ frame: {frame}, mask: [{}, {}, {}] }}",
                        three[0], three[1], three[2]
                    )
                }
                ResolvedSpace::Posture(joints) => {
                    format!("TaskSpace::JointPosture {{ joints: vec!{joints:?} }}")
                }
                ResolvedSpace::JointLimits(joints, margin) => {
                    format!("TaskSpace::JointLimitAvoidance {{ joints: vec!{joints:?}, margin: {margin:?} }}")
                }
            };
            let _ = writeln!(
                out,
                "            TaskSpec {{ name: {:?}.to_owned(), space: {space}, gains: TaskGains {{ kp: {:?}, kd: {:?} }}, weight: {:?} }},",
                task.name, task.kp, task.kd, task.weight
            );
        }
        let _ = writeln!(out, "        ],");
    }
    let _ = writeln!(out, "    ] }}\n}}");
    out
}
