//! Assembles the generated module: header, constants, one function per term, the
//! fused `terms`, and the `Model` type implementing `robot_model::RobotModel`.

use std::fmt::Write as _;

use robot_model::{JointLimit, JointType};
use symbolic::{Expr, Graph};

use super::chunking::split_body;
use super::float_literal::float_literal;
use super::rustfmt_layout::{array_statement, array_statement_next_line, MAX_WIDTH};
use super::straight_line::{straight_line_body, StraightLineBody};
use super::{EmitError, EmitOptions, EmittedModule, FunctionOpCount, ModuleMeta};
use crate::ModelExprs;

/// Which joint-space inputs a function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Inputs {
    /// `q` only.
    Position,
    /// `q` and `dq`.
    PositionVelocity,
    /// `q`, `dq` and `ddq` (inverse dynamics).
    PositionVelocityAcceleration,
    /// `q`, `dq` and `tau` (forward dynamics).
    PositionVelocityTorque,
}

impl Inputs {
    /// The joint-space input parameters, in order.
    fn names(self) -> &'static [&'static str] {
        match self {
            Inputs::Position => &["q"],
            Inputs::PositionVelocity => &["q", "dq"],
            Inputs::PositionVelocityAcceleration => &["q", "dq", "ddq"],
            Inputs::PositionVelocityTorque => &["q", "dq", "tau"],
        }
    }
}

/// Which trait a generated function implements a method of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Implements {
    /// `robot_model::RobotModel<DOF>` (the primary frame and the joint-space terms).
    RobotModel,
    /// `robot_model::TreeModel<DOF, FRAMES>` (every task frame).
    TreeModel,
}

/// One generated function: signature pieces, doc line and output slots.
struct FunctionPlan {
    name: &'static str,
    doc: &'static str,
    inputs: Inputs,
    implements: Implements,
    /// Output parameter, e.g. `out: &mut [[f64; 6]; DOF]`.
    output_param: &'static str,
    outputs: Vec<(String, Expr)>,
}

fn column_major<const R: usize>(target: &str, columns: &[[Expr; R]]) -> Vec<(String, Expr)> {
    let mut slots = Vec::with_capacity(columns.len() * R);
    for (col, column) in columns.iter().enumerate() {
        for (row, &expr) in column.iter().enumerate() {
            slots.push((format!("{target}[{col}][{row}]"), expr));
        }
    }
    slots
}

fn vector(target: &str, entries: &[Expr]) -> Vec<(String, Expr)> {
    entries
        .iter()
        .enumerate()
        .map(|(i, &e)| (format!("{target}[{i}]"), e))
        .collect()
}

fn mass_matrix_slots(target: &str, columns: &[Vec<Expr>]) -> Vec<(String, Expr)> {
    let mut slots = Vec::new();
    for (col, column) in columns.iter().enumerate() {
        for (row, &expr) in column.iter().enumerate() {
            slots.push((format!("{target}[{col}][{row}]"), expr));
        }
    }
    slots
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), EmitError> {
    if expected == found {
        Ok(())
    } else {
        Err(EmitError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// Rust keywords (strict and reserved, edition 2021), unusable as module names.
const KEYWORDS: [&str; 51] = [
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "if", "impl", "in",
    "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "Self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Whether `name` is a plain Rust identifier ([A-Za-z_][A-Za-z0-9_]*, not `_`, not a
/// keyword).
pub(crate) fn is_identifier(name: &str) -> bool {
    if KEYWORDS.contains(&name) {
        return false;
    }
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name != "_"
}

/// Checks that every size matches the DOF (the joint-name count).
fn validate(exprs: &ModelExprs<Expr>, meta: &ModuleMeta) -> Result<usize, EmitError> {
    if !is_identifier(&meta.module_name) {
        return Err(EmitError::InvalidModuleName(meta.module_name.clone()));
    }
    let dof = meta.joint_names.len();
    if dof == 0 {
        return Err(EmitError::NoJoints);
    }
    check_len("joint_types", dof, meta.joint_types.len())?;
    check_len("joint_limits", dof, meta.joint_limits.len())?;
    check_len("jacobian columns", dof, exprs.jacobian.len())?;
    check_len(
        "jacobian_derivative columns",
        dof,
        exprs.jacobian_derivative.len(),
    )?;
    check_len("mass_matrix columns", dof, exprs.mass_matrix.len())?;
    for column in &exprs.mass_matrix {
        check_len("mass_matrix column", dof, column.len())?;
    }
    check_len("coriolis", dof, exprs.coriolis.len())?;
    check_len("gravity", dof, exprs.gravity.len())?;
    check_len("inverse_dynamics", dof, exprs.inverse_dynamics.len())?;
    check_len("forward_dynamics", dof, exprs.forward_dynamics.len())?;
    check_len("joint_parents", dof, meta.joint_parents.len())?;
    check_len("frames", meta.frame_names.len(), exprs.frames.len())?;
    if exprs.frames.is_empty() {
        return Err(EmitError::NoFrames);
    }
    for frame in &exprs.frames {
        check_len("frame jacobian columns", dof, frame.jacobian.len())?;
        check_len(
            "frame jacobian_derivative columns",
            dof,
            frame.jacobian_derivative.len(),
        )?;
    }
    Ok(dof)
}

fn plans(exprs: &ModelExprs<Expr>) -> Vec<FunctionPlan> {
    let mut fk = vector("pose.position", &exprs.position);
    fk.extend(column_major("pose.rotation", &exprs.rotation));
    let mut terms = vector("out.position", &exprs.position);
    terms.extend(column_major("out.rotation", &exprs.rotation));
    terms.extend(column_major("out.jacobian", &exprs.jacobian));
    terms.extend(vector("out.jacobian_dot_qdot", &exprs.jacobian_dot_qdot));
    terms.extend(mass_matrix_slots("out.mass_matrix", &exprs.mass_matrix));
    terms.extend(vector("out.coriolis", &exprs.coriolis));
    terms.extend(vector("out.gravity", &exprs.gravity));
    let mut frames_fk = Vec::new();
    let mut frames_jacobian = Vec::new();
    let mut frames_jacobian_derivative = Vec::new();
    let mut frames_jdqd = Vec::new();
    let mut tree_terms = Vec::new();
    for (f, frame) in exprs.frames.iter().enumerate() {
        frames_fk.extend(vector(&format!("poses[{f}].position"), &frame.position));
        frames_fk.extend(column_major(
            &format!("poses[{f}].rotation"),
            &frame.rotation,
        ));
        frames_jacobian.extend(column_major(&format!("out[{f}]"), &frame.jacobian));
        frames_jacobian_derivative.extend(column_major(
            &format!("out[{f}]"),
            &frame.jacobian_derivative,
        ));
        frames_jdqd.extend(vector(&format!("out[{f}]"), &frame.jacobian_dot_qdot));
        tree_terms.extend(vector(&format!("out.poses[{f}].position"), &frame.position));
        tree_terms.extend(column_major(
            &format!("out.poses[{f}].rotation"),
            &frame.rotation,
        ));
        tree_terms.extend(column_major(
            &format!("out.jacobians[{f}]"),
            &frame.jacobian,
        ));
        tree_terms.extend(vector(
            &format!("out.jacobian_dot_qdot[{f}]"),
            &frame.jacobian_dot_qdot,
        ));
    }
    tree_terms.extend(mass_matrix_slots("out.mass_matrix", &exprs.mass_matrix));
    tree_terms.extend(vector("out.coriolis", &exprs.coriolis));
    tree_terms.extend(vector("out.gravity", &exprs.gravity));
    vec![
        FunctionPlan {
            name: "forward_kinematics",
            doc: "Forward kinematics of the tip: position p(q), rotation R(q) (column-major).",
            inputs: Inputs::Position,
            implements: Implements::RobotModel,
            output_param: "pose: &mut robot_model::Pose",
            outputs: fk,
        },
        FunctionPlan {
            name: "jacobian",
            doc: "Geometric Jacobian J(q), `out[col][row]`, linear rows first, base frame.",
            inputs: Inputs::Position,
            implements: Implements::RobotModel,
            output_param: "out: &mut [[f64; 6]; DOF]",
            outputs: column_major("out", &exprs.jacobian),
        },
        FunctionPlan {
            name: "jacobian_derivative",
            doc: "Jacobian time derivative J̇(q, q̇) = Σᵢ ∂J/∂qᵢ q̇ᵢ, `out[col][row]`.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::RobotModel,
            output_param: "out: &mut [[f64; 6]; DOF]",
            outputs: column_major("out", &exprs.jacobian_derivative),
        },
        FunctionPlan {
            name: "jacobian_dot_qdot",
            doc: "J̇(q, q̇) q̇: the tip's classical acceleration at q̈ = 0 (linear, angular).",
            inputs: Inputs::PositionVelocity,
            implements: Implements::RobotModel,
            output_param: "out: &mut [f64; 6]",
            outputs: vector("out", &exprs.jacobian_dot_qdot),
        },
        FunctionPlan {
            name: "mass_matrix",
            doc: "Joint-space mass matrix M(q), `out[col][row]`.",
            inputs: Inputs::Position,
            implements: Implements::RobotModel,
            output_param: "out: &mut [[f64; DOF]; DOF]",
            outputs: mass_matrix_slots("out", &exprs.mass_matrix),
        },
        FunctionPlan {
            name: "coriolis",
            doc: "Coriolis and centrifugal torques c(q, q̇) = C(q, q̇) q̇.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::RobotModel,
            output_param: "out: &mut [f64; DOF]",
            outputs: vector("out", &exprs.coriolis),
        },
        FunctionPlan {
            name: "gravity",
            doc: "Gravity torques g(q) for `GRAVITY`.",
            inputs: Inputs::Position,
            implements: Implements::RobotModel,
            output_param: "out: &mut [f64; DOF]",
            outputs: vector("out", &exprs.gravity),
        },
        FunctionPlan {
            name: "terms",
            doc: "Every term of `robot_model::Terms` at once, sharing all common work.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::RobotModel,
            output_param: "out: &mut robot_model::Terms<DOF>",
            outputs: terms,
        },
        FunctionPlan {
            name: "inverse_dynamics",
            doc: "Inverse dynamics τ = M(q) q̈ + c(q, q̇) + g(q) (recursive Newton–Euler).",
            inputs: Inputs::PositionVelocityAcceleration,
            implements: Implements::RobotModel,
            output_param: "out: &mut [f64; DOF]",
            outputs: vector("out", &exprs.inverse_dynamics),
        },
        FunctionPlan {
            name: "forward_dynamics",
            doc: "Forward dynamics q̈ = M(q)⁻¹(τ − c − g) (sparse LᵀDL of M along the tree).",
            inputs: Inputs::PositionVelocityTorque,
            implements: Implements::RobotModel,
            output_param: "out: &mut [f64; DOF]",
            outputs: vector("out", &exprs.forward_dynamics),
        },
        FunctionPlan {
            name: "frames_forward_kinematics",
            doc: "Pose of every task frame (`FRAME_NAMES` order).",
            inputs: Inputs::Position,
            implements: Implements::TreeModel,
            output_param: "poses: &mut [robot_model::Pose; FRAMES]",
            outputs: frames_fk,
        },
        FunctionPlan {
            name: "frames_jacobian",
            doc: "Geometric Jacobian of every task frame, `out[frame][col][row]`.",
            inputs: Inputs::Position,
            implements: Implements::TreeModel,
            output_param: "out: &mut [[[f64; 6]; DOF]; FRAMES]",
            outputs: frames_jacobian,
        },
        FunctionPlan {
            name: "frames_jacobian_derivative",
            doc: "J̇(q, q̇) of every task frame, `out[frame][col][row]`.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::TreeModel,
            output_param: "out: &mut [[[f64; 6]; DOF]; FRAMES]",
            outputs: frames_jacobian_derivative,
        },
        FunctionPlan {
            name: "frames_jacobian_dot_qdot",
            doc: "J̇q̇ of every task frame: its classical acceleration at q̈ = 0.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::TreeModel,
            output_param: "out: &mut [[f64; 6]; FRAMES]",
            outputs: frames_jdqd,
        },
        FunctionPlan {
            name: "tree_terms",
            doc: "Every frame's pose, J, J̇q̇ and M, c, g at once, sharing all common work.",
            inputs: Inputs::PositionVelocity,
            implements: Implements::TreeModel,
            output_param: "out: &mut robot_model::TreeTerms<DOF, FRAMES>",
            outputs: tree_terms,
        },
    ]
}

/// Whether `name` is `{prefix}[i]` with i < dof.
fn is_indexed_input(name: &str, prefix: &str, dof: usize) -> bool {
    name.strip_prefix(prefix)
        .and_then(|rest| rest.strip_prefix('['))
        .and_then(|rest| rest.strip_suffix(']'))
        .and_then(|index| index.parse::<usize>().ok())
        .is_some_and(|index| index < dof)
}

/// Emits the function text of `plan`, checking handles and variables.
fn function_text(
    graph: &Graph,
    plan: &FunctionPlan,
    dof: usize,
    options: &EmitOptions,
) -> Result<(String, StraightLineBody), EmitError> {
    if let Some((_, foreign)) = plan.outputs.iter().find(|(_, e)| e.id() >= graph.len()) {
        return Err(EmitError::ForeignExpr {
            function: plan.name,
            id: foreign.id(),
        });
    }
    let body = straight_line_body(graph, &plan.outputs);
    let inputs = plan.inputs.names();
    let mut used = vec![false; inputs.len()];
    for variable in &body.variables {
        match inputs
            .iter()
            .position(|prefix| is_indexed_input(variable, prefix, dof))
        {
            Some(k) => used[k] = true,
            None => {
                return Err(EmitError::UnexpectedVariable {
                    function: plan.name,
                    variable: variable.clone(),
                })
            }
        }
    }
    let mut params: Vec<String> = inputs
        .iter()
        .zip(&used)
        .map(|(name, &used)| {
            let prefix = if used { "" } else { "_" };
            format!("{prefix}{name}: &[f64; DOF]")
        })
        .collect();
    params.push(plan.output_param.to_owned());
    let mut text = String::new();
    let _ = writeln!(text, "/// {}", plan.doc);
    let _ = writeln!(text, "///\n/// {}.", body.op_count);
    text.push_str("#[allow(clippy::approx_constant, clippy::excessive_precision)]\n");
    let Some(split) = split_body(&body, options.max_lets_per_function) else {
        text.push_str(&signature(&format!("pub fn {}", plan.name), &params));
        for statement in body.lets.iter().chain(&body.writes) {
            let _ = writeln!(text, "    {statement}");
        }
        text.push_str("}\n");
        return Ok((text, body));
    };
    // Split: the public function runs the parts in order on one scratch array.
    let arguments: Vec<&str> = params
        .iter()
        .map(|p| p.split(':').next().unwrap_or("").trim_start_matches('_'))
        .collect();
    let all_inputs: Vec<String> = params
        .iter()
        .map(|p| p.trim_start_matches('_').to_owned())
        .collect();
    text.push_str(&signature(&format!("pub fn {}", plan.name), &all_inputs));
    let _ = writeln!(text, "    let mut w = [0.0; {}];", split.scratch_len);
    for index in 0..split.parts.len() {
        let _ = writeln!(
            text,
            "    {}_part{index}({}, &mut w);",
            plan.name,
            arguments.join(", ")
        );
    }
    text.push_str("}\n");
    let mut part_params = all_inputs.clone();
    part_params.push(format!("w: &mut [f64; {}]", split.scratch_len));
    for (index, part) in split.parts.iter().enumerate() {
        let _ = writeln!(
            text,
            "\n/// Part {index} of [`{}`] (split so the compiler handles it in pieces).",
            plan.name
        );
        text.push_str("#[inline(never)]\n");
        text.push_str(
            "#[allow(unused_variables, clippy::approx_constant, clippy::excessive_precision)]\n",
        );
        text.push_str(&signature(
            &format!("fn {}_part{index}", plan.name),
            &part_params,
        ));
        for statement in &part.statements {
            let _ = writeln!(text, "    {statement}");
        }
        text.push_str("}\n");
    }
    Ok((text, body))
}

/// `{head}(params) {` on one line if it fits rustfmt's width, else one parameter per line.
fn signature(head: &str, params: &[String]) -> String {
    let one_line = format!("{head}({}) {{", params.join(", "));
    if one_line.chars().count() <= MAX_WIDTH {
        return one_line + "\n";
    }
    let mut text = format!("{head}(\n");
    for param in params {
        let _ = writeln!(text, "    {param},");
    }
    text.push_str(") {\n");
    text
}

fn joint_type_path(joint_type: JointType) -> &'static str {
    match joint_type {
        JointType::Revolute => "robot_model::JointType::Revolute",
        JointType::Prismatic => "robot_model::JointType::Prismatic",
    }
}

fn joint_limit_literal(limit: &JointLimit) -> String {
    format!(
        "robot_model::JointLimit {{\n    lower: {},\n    upper: {},\n    effort: {},\n    velocity: {},\n}}",
        float_literal(limit.lower),
        float_literal(limit.upper),
        float_literal(limit.effort),
        float_literal(limit.velocity)
    )
}

fn constants_text(meta: &ModuleMeta, dof: usize) -> String {
    let names: Vec<String> = meta.joint_names.iter().map(|n| format!("{n:?}")).collect();
    let types: Vec<String> = meta
        .joint_types
        .iter()
        .map(|&t| joint_type_path(t).to_owned())
        .collect();
    let limits: Vec<String> = meta.joint_limits.iter().map(joint_limit_literal).collect();
    let gravity: Vec<String> = meta.gravity.iter().map(|&g| float_literal(g)).collect();
    let mut text = String::new();
    let _ = writeln!(text, "/// Robot name (from the URDF).");
    let _ = writeln!(text, "pub const NAME: &str = {:?};", meta.robot_name);
    let _ = writeln!(text, "/// Degrees of freedom.");
    let _ = writeln!(text, "pub const DOF: usize = {dof};");
    let _ = writeln!(text, "/// Joint names, base → tip.");
    let _ = writeln!(
        text,
        "{}",
        array_statement("pub const JOINT_NAMES: [&str; DOF] = ", &names)
    );
    let parents: Vec<String> = meta
        .joint_parents
        .iter()
        .map(|p| match p {
            Some(p) => format!("Some({p})"),
            None => "None".to_owned(),
        })
        .collect();
    let frames: Vec<String> = meta.frame_names.iter().map(|n| format!("{n:?}")).collect();
    let _ = writeln!(
        text,
        "/// Parent joint of every joint (`None`: on the base); joints are depth-first."
    );
    let _ = writeln!(
        text,
        "{}",
        array_statement_next_line("pub const JOINT_PARENTS: [Option<usize>; DOF] = ", &parents)
    );
    let _ = writeln!(text, "/// Number of task frames.");
    let _ = writeln!(text, "pub const FRAMES: usize = {};", frames.len());
    let _ = writeln!(
        text,
        "/// Task frames (their URDF links); the first is the primary frame of `RobotModel`."
    );
    let _ = writeln!(
        text,
        "{}",
        array_statement("pub const FRAME_NAMES: [&str; FRAMES] = ", &frames)
    );
    let _ = writeln!(text, "/// Joint types, base → tip.");
    let _ = writeln!(
        text,
        "{}",
        array_statement(
            "pub const JOINT_TYPES: [robot_model::JointType; DOF] = ",
            &types
        )
    );
    let _ = writeln!(text, "/// Joint limits, base → tip.");
    let _ = writeln!(
        text,
        "{}",
        array_statement(
            "pub const JOINT_LIMITS: [robot_model::JointLimit; DOF] = ",
            &limits
        )
    );
    let _ = writeln!(text, "/// Gravity vector in the base frame [m/s²].");
    let _ = writeln!(
        text,
        "{}",
        array_statement("pub const GRAVITY: [f64; 3] = ", &gravity)
    );
    text
}

/// The `Model` unit struct delegating `RobotModel` to the free functions.
fn model_impl_text(plans: &[FunctionPlan]) -> String {
    let mut text = String::from(
        "/// The generated model as a `robot_model::RobotModel`.\n\
         #[derive(Clone, Copy, Debug, Default)]\n\
         pub struct Model;\n\n\
         impl robot_model::RobotModel<DOF> for Model {\n\
         \x20   const NAME: &'static str = NAME;\n\
         \x20   const JOINT_NAMES: [&'static str; DOF] = JOINT_NAMES;\n\
         \x20   const JOINT_TYPES: [robot_model::JointType; DOF] = JOINT_TYPES;\n\
         \x20   const JOINT_LIMITS: [robot_model::JointLimit; DOF] = JOINT_LIMITS;\n\
         \x20   const GRAVITY: [f64; 3] = GRAVITY;\n",
    );
    let delegate = |text: &mut String, plan: &FunctionPlan| {
        let inputs = plan.inputs.names();
        let mut params: Vec<String> = vec!["&self".to_owned()];
        params.extend(inputs.iter().map(|n| format!("{n}: &[f64; DOF]")));
        params.push(plan.output_param.to_owned());
        let out_name = plan.output_param.split(':').next().unwrap_or("out");
        let one_line = format!("    fn {}({}) {{", plan.name, params.join(", "));
        text.push('\n');
        if one_line.chars().count() <= MAX_WIDTH {
            text.push_str(&one_line);
            text.push('\n');
        } else {
            let _ = writeln!(text, "    fn {}(", plan.name);
            for param in &params {
                let _ = writeln!(text, "        {param},");
            }
            text.push_str("    ) {\n");
        }
        let _ = writeln!(
            text,
            "        {}({}, {out_name});\n    }}",
            plan.name,
            inputs.join(", ")
        );
    };
    for plan in plans
        .iter()
        .filter(|p| p.implements == Implements::RobotModel)
    {
        delegate(&mut text, plan);
    }
    text.push_str(
        "}\n\n\
         impl robot_model::TreeModel<DOF, FRAMES> for Model {\n\
         \x20   const FRAME_NAMES: [&'static str; FRAMES] = FRAME_NAMES;\n\
         \x20   const JOINT_PARENTS: [Option<usize>; DOF] = JOINT_PARENTS;\n",
    );
    for plan in plans
        .iter()
        .filter(|p| p.implements == Implements::TreeModel)
    {
        delegate(&mut text, plan);
    }
    text.push_str("}\n");
    text
}

fn header_text(meta: &ModuleMeta, counts: &[FunctionOpCount]) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "// Generated by codegen {}: do not edit, regenerate instead.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        text,
        "// Robot: {}",
        meta.robot_name.replace(['\n', '\r'], " ")
    );
    for line in meta.header_lines.iter().flat_map(|l| l.lines()) {
        let line = line.trim_end();
        if line.is_empty() {
            text.push_str("//\n");
        } else {
            let _ = writeln!(text, "// {line}");
        }
    }
    text.push_str("//\n// Operations per call (a sin/cos pair of one argument is one trig):\n");
    for count in counts {
        let _ = writeln!(text, "//   {}: {}", count.function, count.ops);
    }
    text
}

/// Emits the module text for `exprs` (nodes of `graph`) with `meta`, per the
/// "Generated module" contract: one straight-line function per term (each with only
/// the nodes it needs), the fused `terms`, and `Model: RobotModel<DOF>`.
pub fn emit_module(
    graph: &Graph,
    exprs: &ModelExprs<Expr>,
    meta: &ModuleMeta,
) -> Result<EmittedModule, EmitError> {
    emit_module_with(graph, exprs, meta, &EmitOptions::default())
}

/// [`emit_module`] with explicit [`EmitOptions`].
pub fn emit_module_with(
    graph: &Graph,
    exprs: &ModelExprs<Expr>,
    meta: &ModuleMeta,
    options: &EmitOptions,
) -> Result<EmittedModule, EmitError> {
    let dof = validate(exprs, meta)?;
    let plans = plans(exprs);
    let mut functions = Vec::with_capacity(plans.len());
    let mut op_counts = Vec::with_capacity(plans.len());
    for plan in &plans {
        let (text, body) = function_text(graph, plan, dof, options)?;
        functions.push(text);
        op_counts.push(FunctionOpCount {
            function: plan.name,
            ops: body.op_count,
        });
    }
    let mut code = header_text(meta, &op_counts);
    code.push('\n');
    code.push_str(&constants_text(meta, dof));
    for function in &functions {
        code.push('\n');
        code.push_str(function);
    }
    code.push('\n');
    code.push_str(&model_impl_text(&plans));
    Ok(EmittedModule { code, op_counts })
}
