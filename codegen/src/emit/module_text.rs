//! Assembles the generated module: header, constants, one function per term, the
//! fused `terms`, and the `Model` type implementing `robot_model::RobotModel`.

use std::fmt::Write as _;

use robot_model::{JointLimit, JointType};
use symbolic::{Expr, Graph};

use super::chunking::split_body;
use super::float_literal::float_literal;
use super::functions::{checked_body, plans, validate, FunctionPlan, Implements};
use super::rustfmt_layout::{array_statement, array_statement_next_line, MAX_WIDTH};
use super::straight_line::{Dialect, StraightLineBody};
use super::{EmitError, EmitOptions, EmittedModule, FunctionOpCount, ModuleMeta};
use crate::ModelExprs;

/// The attributes of every function in the AVX2 encoding (compiled on x86-64 only).
const AVX2_ATTRIBUTES: &str =
    "#[cfg(target_arch = \"x86_64\")]\n#[inline(never)]\n#[target_feature(enable = \"avx2\")]\n";

/// Emits the function text of `plan`, checking handles and variables.
///
/// Every function is emitted in two encodings of the same body: `NAME_baseline` for
/// every x86-64 CPU (SSE2) and `NAME_avx2` (VEX three-operand forms, wider registers),
/// and the public `NAME` picks the second when the running CPU has AVX2. Both perform
/// the same IEEE operations in the same order (Rust never fuses a multiply and an add
/// by itself), so they return the same bits.
fn function_text(
    graph: &Graph,
    plan: &FunctionPlan,
    dof: usize,
    options: &EmitOptions,
) -> Result<(String, StraightLineBody), EmitError> {
    let (body, used) = checked_body(graph, plan, dof, Dialect::Rust)?;
    let name = plan.name();
    // The body's parameters mark unused inputs with `_`; the wrappers pass every input.
    let mut body_params: Vec<String> = plan
        .interface
        .inputs
        .iter()
        .zip(&used)
        .map(|(input, &used)| {
            let unused = if used { "" } else { "_" };
            format!("{unused}{input}: &[f64; DOF]")
        })
        .collect();
    body_params.push(plan.interface.rust_output_param.clone());
    let params: Vec<String> = body_params
        .iter()
        .map(|p| p.trim_start_matches('_').to_owned())
        .collect();
    let arguments: Vec<&str> = params
        .iter()
        .map(|p| p.split(':').next().unwrap_or(""))
        .collect();
    let arguments = arguments.join(", ");
    let mut text = String::new();
    let _ = writeln!(text, "/// {}", plan.interface.doc);
    let _ = writeln!(text, "///\n/// {}.", body.op_count);
    let _ = writeln!(
        text,
        "///\n/// Runs in AVX2 encoding where the CPU has it, else as\n/// [`{name}_baseline`]: the same bits either way."
    );
    text.push_str(&signature(&format!("pub fn {name}"), &params));
    text.push_str("    #[cfg(target_arch = \"x86_64\")]\n");
    text.push_str("    if std::arch::is_x86_feature_detected!(\"avx2\") {\n");
    text.push_str("        // SAFETY: the CPU supports AVX2 (checked just above).\n");
    let _ = writeln!(
        text,
        "        return unsafe {{ {name}_avx2({arguments}) }};"
    );
    text.push_str("    }\n");
    let _ = writeln!(text, "    {name}_baseline({arguments})\n}}");
    let baseline_doc = format!(
        "\n/// [`{name}`] for every x86-64 CPU (SSE2): the same operations,\n/// so the same bits.\n"
    );
    let avx2_doc = format!(
        "\n/// [`{name}`] compiled with AVX2 (no fused multiply–add):\n\
         /// the same operations, so the same bits.\n///\n/// # Safety\n/// The CPU must support AVX2.\n"
    );
    let Some(split) = split_body(&body, options.max_lets_per_function) else {
        text.push_str(&baseline_doc);
        text.push_str(&signature(&format!("pub fn {name}_baseline"), &params));
        let _ = writeln!(text, "    {name}_body({arguments})\n}}");
        text.push_str(&avx2_doc);
        text.push_str(AVX2_ATTRIBUTES);
        text.push_str(&signature(&format!("unsafe fn {name}_avx2"), &params));
        let _ = writeln!(text, "    {name}_body({arguments})\n}}");
        let _ = writeln!(
            text,
            "\n/// The body of [`{name}`], compiled into each of its encodings."
        );
        text.push_str("#[inline(always)]\n");
        text.push_str("#[allow(clippy::approx_constant, clippy::excessive_precision)]\n");
        text.push_str(&signature(&format!("fn {name}_body"), &body_params));
        for statement in body.lets.iter().chain(&body.writes) {
            let _ = writeln!(text, "    {}", statement.render(Dialect::Rust));
        }
        text.push_str("}\n");
        return Ok((text, body));
    };
    // Split: each encoding runs its parts in order on one scratch array.
    let part_arguments = format!("{arguments}, &mut w");
    text.push_str(&baseline_doc);
    text.push_str(&signature(&format!("pub fn {name}_baseline"), &params));
    let _ = writeln!(text, "    let mut w = [0.0; {}];", split.scratch_len);
    for index in 0..split.parts.len() {
        let _ = writeln!(text, "    {name}_part{index}({part_arguments});");
    }
    text.push_str("}\n");
    text.push_str(&avx2_doc);
    text.push_str(AVX2_ATTRIBUTES);
    text.push_str(&signature(&format!("unsafe fn {name}_avx2"), &params));
    let _ = writeln!(text, "    let mut w = [0.0; {}];", split.scratch_len);
    text.push_str("    // SAFETY: the CPU supports AVX2 (this function's contract).\n");
    text.push_str("    unsafe {\n");
    for index in 0..split.parts.len() {
        let _ = writeln!(text, "        {name}_part{index}_avx2({part_arguments});");
    }
    text.push_str("    }\n}\n");
    let mut part_params = params.clone();
    part_params.push(format!("w: &mut [f64; {}]", split.scratch_len));
    let part_arguments = format!("{arguments}, w");
    for (index, part) in split.parts.iter().enumerate() {
        let part_name = format!("{name}_part{index}");
        let _ = writeln!(
            text,
            "\n/// Part {index} of [`{name}_baseline`] (the compiler handles the body in pieces)."
        );
        text.push_str("#[inline(never)]\n");
        text.push_str(&signature(&format!("fn {part_name}"), &part_params));
        let _ = writeln!(text, "    {part_name}_body({part_arguments})\n}}");
        let _ = writeln!(
            text,
            "\n/// Part {index} of [`{name}_avx2`].\n///\n/// # Safety\n/// The CPU must support AVX2."
        );
        text.push_str(AVX2_ATTRIBUTES);
        text.push_str(&signature(
            &format!("unsafe fn {part_name}_avx2"),
            &part_params,
        ));
        let _ = writeln!(text, "    {part_name}_body({part_arguments})\n}}");
        let _ = writeln!(
            text,
            "\n/// The body of part {index} of [`{name}`], compiled into each of its encodings."
        );
        text.push_str("#[inline(always)]\n");
        text.push_str(
            "#[allow(unused_variables, clippy::approx_constant, clippy::excessive_precision)]\n",
        );
        text.push_str(&signature(&format!("fn {part_name}_body"), &part_params));
        for statement in &part.statements {
            let _ = writeln!(text, "    {}", statement.render(Dialect::Rust));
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
        let inputs = &plan.interface.inputs;
        let output = &plan.interface.rust_output_param;
        let mut params: Vec<String> = vec!["&self".to_owned()];
        params.extend(inputs.iter().map(|n| format!("{n}: &[f64; DOF]")));
        params.push(output.clone());
        let out_name = output.split(':').next().unwrap_or("out");
        let one_line = format!("    fn {}({}) {{", plan.name(), params.join(", "));
        text.push('\n');
        if one_line.chars().count() <= MAX_WIDTH {
            text.push_str(&one_line);
            text.push('\n');
        } else {
            let _ = writeln!(text, "    fn {}(", plan.name());
            for param in &params {
                let _ = writeln!(text, "        {param},");
            }
            text.push_str("    ) {\n");
        }
        let _ = writeln!(
            text,
            "        {}({}, {out_name});\n    }}",
            plan.name(),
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

pub(crate) fn header_text(meta: &ModuleMeta, counts: &[FunctionOpCount]) -> String {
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
            function: plan.name().to_owned(),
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
    Ok(EmittedModule {
        code,
        op_counts,
        functions: plans.into_iter().map(|plan| plan.interface).collect(),
    })
}
