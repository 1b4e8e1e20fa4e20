//! `emit_python_project` writes a complete maturin project: every binding of its table
//! (single and batch), the module constants, abi3 for CPython ≥ 3.9, and stubs that
//! declare the same functions. (Built, installed and checked against Pinocchio from
//! Python by tests/test_python_module.py.)

#[path = "emit_fixture.rs"]
mod emit_fixture;

use codegen::emit::{emit_module, emit_python_project, EmitError};
use emit_fixture::{planar_meta, planar_two_link};

const FUNCTIONS: [&str; 8] = [
    "terms",
    "forward_kinematics",
    "jacobian",
    "jacobian_derivative",
    "jacobian_dot_qdot",
    "mass_matrix",
    "coriolis",
    "gravity",
];

#[test]
fn project_has_every_binding_in_code_and_stubs() {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    let dir = std::env::temp_dir().join(format!("emit-python-{}", std::process::id()));
    emit_python_project(&dir, &module, &meta).unwrap();
    let name = format!("{}_model", meta.module_name);
    let read = |path: &str| std::fs::read_to_string(dir.join(path)).unwrap();
    let (lib, stubs) = (read("src/lib.rs"), read(&format!("{name}.pyi")));
    assert_eq!(read("src/model.rs"), module.code);
    assert!(read("pyproject.toml").contains("requires-python = \">=3.9\""));
    assert!(read("Cargo.toml").contains("abi3-py39"));
    assert!(lib.contains(&format!("fn {name}(m: &Bound<'_, PyModule>)")));
    for function in FUNCTIONS {
        for exposed in [function.to_owned(), format!("{function}_batch")] {
            assert!(
                lib.contains(&format!("wrap_pyfunction!({exposed}, m)")),
                "{exposed} not registered"
            );
            assert!(
                stubs.contains(&format!("def {exposed}(")),
                "{exposed} not in stubs"
            );
        }
    }
    for key in [
        "\"M\"", "\"c\"", "\"g\"", "\"J\"", "\"jdqd\"", "\"pos\"", "\"rot\"",
    ] {
        assert!(
            lib.contains(&format!("intern!(py, {key})")),
            "terms key {key}"
        );
    }
    assert!(lib.contains("py.detach("), "batches must release the GIL");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn invalid_module_name_writes_nothing() {
    let (graph, exprs) = planar_two_link();
    let mut meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    meta.module_name = "not-an-identifier".to_owned();
    let dir = std::env::temp_dir().join(format!("emit-python-bad-{}", std::process::id()));
    let result = emit_python_project(&dir, &module, &meta);
    assert!(matches!(result, Err(EmitError::InvalidModuleName(_))));
    assert!(!dir.exists());
}

/// The generated module of a chain is rewritten over lanes (src/lanes.rs written, the
/// batch using it); without this the rewrite can silently fall back to the scalar
/// kernel, at a quarter of the batch speed, whenever the emitter's statements change
/// (as when one `robot_model::sin_cos` per joint replaced `q[i].sin_cos()`).
#[test]
fn chain_terms_take_the_lane_kernel() {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    let dir = std::env::temp_dir().join(format!("emit-python-lanes-{}", std::process::id()));
    emit_python_project(&dir, &module, &meta).unwrap();
    let lanes = std::fs::read_to_string(dir.join("src/lanes.rs"))
        .expect("src/lanes.rs written: the terms body was rewritten over lanes");
    assert!(lanes.contains(".sin_cos()"), "sin_cos over lanes");
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    assert!(
        lib.contains("lanes::terms("),
        "terms_batch runs the lane kernel"
    );
    std::fs::remove_dir_all(&dir).ok();
}
