//! Emitter tests on a hand-built planar 2R model: the text is rustfmt-clean,
//! deterministic, free of trivial operations, and states what it computes.

use std::process::Command;

#[path = "emit_fixture.rs"]
mod emit_fixture;

use codegen::emit::{emit_module, EmitError, EmittedModule};
use emit_fixture::{planar_meta, planar_two_link};
use symbolic::Graph;

fn emitted() -> EmittedModule {
    let (graph, exprs) = planar_two_link();
    emit_module(&graph, &exprs, &planar_meta()).expect("valid model")
}

/// Body of the generated function `name` (between its signature and the closing brace):
/// its `NAME_body`, which both encodings compile.
fn function_body<'a>(code: &'a str, name: &str) -> &'a str {
    let start = code
        .find(&format!("fn {name}_body("))
        .expect("function present");
    let end = code[start..].find("\n}\n").expect("function end") + start;
    &code[start..end]
}

#[test]
fn output_is_rustfmt_clean() {
    let module = emitted();
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("emit_rustfmt_check.rs");
    std::fs::write(&path, &module.code).unwrap();
    let result = Command::new("rustfmt")
        .args(["--check", "--edition", "2021"])
        .arg(&path)
        .output()
        .expect("rustfmt runs");
    assert!(
        result.status.success(),
        "rustfmt would change the module:\n{}",
        String::from_utf8_lossy(&result.stdout)
    );
}

#[test]
fn output_is_deterministic() {
    assert_eq!(emitted().code, emitted().code);
}

#[test]
fn no_trivial_operations_are_emitted() {
    let code = emitted().code;
    let tokens: Vec<&str> = code
        .split(|c: char| c.is_whitespace() || "();,[]".contains(c))
        .filter(|t| !t.is_empty())
        .collect();
    for pair in tokens.windows(2) {
        let trivial = matches!(
            (pair[0], pair[1]),
            ("0.0", "*" | "+" | "-" | "/")
                | ("*" | "+" | "-" | "/", "0.0")
                | ("1.0", "*")
                | ("*" | "/", "1.0")
                | ("-", "-")
        );
        assert!(
            !trivial,
            "trivial operation `{} {}` emitted",
            pair[0], pair[1]
        );
    }
}

#[test]
fn structural_zeros_are_written_not_computed() {
    let code = emitted().code;
    let fk = function_body(&code, "forward_kinematics");
    assert!(fk.contains("pose.position[2] = 0.0;"), "{fk}");
    assert!(fk.contains("pose.rotation[2][2] = 1.0;"), "{fk}");
    let jacobian = function_body(&code, "jacobian");
    assert!(jacobian.contains("out[1][5] = 1.0;"), "{jacobian}");
    assert!(jacobian.contains("out[0][3] = 0.0;"), "{jacobian}");
}

#[test]
fn sine_and_cosine_of_a_variable_share_one_sin_cos() {
    let code = emitted().code;
    let fk = function_body(&code, "forward_kinematics");
    // One call for q[0], alone or in a two-joint group (with q[0] + q[1] here).
    let calls = fk.matches("robot_model::sin_cos(q[0]);").count()
        + fk.matches("robot_model::sin_cos_n([q[0], ").count();
    assert_eq!(calls, 1, "{fk}");
    assert!(
        !fk.contains("robot_model::sin_cos(q[0]).") && !fk.contains(".sin()"),
        "{fk}"
    );
    // gravity needs only cosines: one half of the pair, no `(s, c)` binding there.
    let gravity = function_body(&code, "gravity");
    assert!(!gravity.contains("let (x"), "{gravity}");
    assert!(gravity.contains(").1"), "{gravity}");
}

#[test]
fn each_function_only_computes_what_it_needs() {
    let module = emitted();
    let count = |name: &str| {
        module
            .op_counts
            .iter()
            .find(|c| c.function == name)
            .map(|c| c.ops)
            .expect("counted")
    };
    let mass = count("mass_matrix");
    assert_eq!(mass.trig, 1, "only cos q1 is needed");
    let terms = count("terms");
    assert!(
        terms.total
            < count("forward_kinematics").total
                + count("jacobian").total
                + mass.total
                + count("coriolis").total
                + count("gravity").total
                + count("jacobian_dot_qdot").total,
        "fused terms share work"
    );
    let mass_body = function_body(&module.code, "mass_matrix");
    assert!(!mass_body.contains("q[0]"), "{mass_body}");
    assert!(
        mass_body.contains("fn mass_matrix_body(q: &[f64; DOF]"),
        "{mass_body}"
    );
    assert!(module.code.contains("pub fn mass_matrix(q: &[f64; DOF]"));
    for count in &module.op_counts {
        let line = format!("//   {}: {}", count.function, count.ops);
        assert!(module.code.contains(&line), "header lacks `{line}`");
    }
}

#[test]
fn metadata_is_stated() {
    let code = emitted().code;
    assert!(code.contains("// URDF SHA-256: 00ff\n// options: defaults\n"));
    assert!(code.contains(r#"pub const NAME: &str = "planar \"two\" link";"#));
    assert!(code.contains("pub const DOF: usize = 2;"));
    assert!(code.contains(r#"pub const JOINT_NAMES: [&str; DOF] = ["shoulder", "elbow"];"#));
    assert!(code.contains("effort: 1e-5,") && code.contains("velocity: f64::INFINITY,"));
    assert!(code.contains("pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];"));
    assert!(code.contains("impl robot_model::RobotModel<DOF> for Model {"));
}

#[test]
fn invalid_input_is_a_typed_error() {
    let (mut graph, exprs) = planar_two_link();
    let mut meta = planar_meta();
    meta.module_name = "2bad-name".into();
    assert!(matches!(
        emit_module(&graph, &exprs, &meta),
        Err(EmitError::InvalidModuleName(_))
    ));
    meta.module_name = "type".into();
    assert!(matches!(
        emit_module(&graph, &exprs, &meta),
        Err(EmitError::InvalidModuleName(_))
    ));
    let mut short = exprs.clone();
    short.coriolis.pop();
    assert!(matches!(
        emit_module(&graph, &short, &planar_meta()),
        Err(EmitError::DimensionMismatch {
            what: "coriolis",
            expected: 2,
            found: 1
        })
    ));
    let mut velocity_in_mass = exprs.clone();
    velocity_in_mass.mass_matrix[1][1] = graph.variable("dq[0]");
    assert!(matches!(
        emit_module(&graph, &velocity_in_mass, &planar_meta()),
        Err(EmitError::UnexpectedVariable { ref function, .. }) if function == "mass_matrix"
    ));
    let mut out_of_range = exprs;
    out_of_range.gravity[0] = graph.variable("q[2]");
    assert!(matches!(
        emit_module(&graph, &out_of_range, &planar_meta()),
        Err(EmitError::UnexpectedVariable { ref function, .. }) if function == "gravity"
    ));
    let tiny = Graph::new();
    assert!(matches!(
        emit_module(&tiny, &planar_two_link().1, &planar_meta()),
        Err(EmitError::ForeignExpr { .. })
    ));
}
