//! Assembles the generated module: header, constants, one function per term, the
//! fused `terms`, and the `Model` type implementing `robot_model::RobotModel`.

use std::fmt::Write as _;

use robot_model::{JointLimit, JointType};
use symbolic::{Expr, Graph};

use super::chunking::split_body;
use super::float_literal::float_literal;
use super::functions::{checked_body, plans, validate, FunctionPlan};
use super::rustfmt_layout::{array_statement, MAX_WIDTH};
use super::straight_line::{Dialect, StraightLineBody};
use super::{EmitError, EmitOptions, EmittedModule, FunctionOpCount, ModuleMeta};
use crate::ModelExprs;

/// Emits the function text of `plan`, checking handles and variables.
fn function_text(
    graph: &Graph,
    plan: &FunctionPlan,
    dof: usize,
    options: &EmitOptions,
) -> Result<(String, StraightLineBody), EmitError> {
    let (body, used) = checked_body(graph, plan, dof, Dialect::Rust)?;
    let mut params: Vec<String> = plan
        .interface
        .inputs
        .iter()
        .zip(&used)
        .map(|(input, &used)| {
            let unused = if used { "" } else { "_" };
            format!("{unused}{input}: &[f64; DOF]")
        })
        .collect();
    params.push(plan.interface.rust_output_param.clone());
    let mut text = String::new();
    let _ = writeln!(text, "/// {}", plan.interface.doc);
    let _ = writeln!(text, "///\n/// {}.", body.op_count);
    text.push_str("#[allow(clippy::approx_constant, clippy::excessive_precision)]\n");
    let Some(split) = split_body(&body, options.max_lets_per_function) else {
        text.push_str(&signature(&format!("pub fn {}", plan.name()), &params));
        for statement in body.lets.iter().chain(&body.writes) {
            let _ = writeln!(text, "    {}", statement.render(Dialect::Rust));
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
    text.push_str(&signature(&format!("pub fn {}", plan.name()), &all_inputs));
    let _ = writeln!(text, "    let mut w = [0.0; {}];", split.scratch_len);
    for index in 0..split.parts.len() {
        let _ = writeln!(
            text,
            "    {}_part{index}({}, &mut w);",
            plan.name(),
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
            plan.name()
        );
        text.push_str("#[inline(never)]\n");
        text.push_str(
            "#[allow(unused_variables, clippy::approx_constant, clippy::excessive_precision)]\n",
        );
        text.push_str(&signature(
            &format!("fn {}_part{index}", plan.name()),
            &part_params,
        ));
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
    for plan in plans {
        let inputs = &plan.interface.inputs;
        let params: Vec<String> = inputs.iter().map(|i| format!("{i}: &[f64; DOF]")).collect();
        let output = &plan.interface.rust_output_param;
        let out_name = output.split(':').next().unwrap_or("out");
        let _ = write!(
            text,
            "\n    fn {name}(&self, {params}, {output}) {{\n        {name}({args}, {out_name});\n    }}\n",
            name = plan.name(),
            params = params.join(", "),
            args = inputs.join(", "),
        );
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
