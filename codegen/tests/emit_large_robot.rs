//! The emitter on derived models of the n-DOF spatial test arm: the text stays
//! rustfmt-clean and deterministic at real sizes. (How long derivation, emission and
//! the release build take is a measurement: `cargo run --release -p codegen --example
//! large_robot_build`.)

use std::process::Command;

use codegen::derive::derive_symbolic;
use codegen::emit::{emit_module, EmittedModule, ModuleMeta};
use urdf_model::{parse_urdf, Chain, ChainOptions};

fn spatial_chain(dof: usize) -> Chain {
    let urdf = parse_urdf(&urdf_model::spatial_chain_urdf(dof)).expect("valid test arm");
    urdf.chain(&ChainOptions::default())
        .expect("single chain")
        .0
}

fn meta_for(chain: &Chain, module_name: &str) -> ModuleMeta {
    codegen::generate::chain_module_meta(
        chain,
        module_name,
        [0.0, 0.0, -9.81],
        vec![format!("test arm, {} DOF", chain.dof())],
    )
}

fn emit_spatial(dof: usize) -> (EmittedModule, ModuleMeta, usize) {
    let chain = spatial_chain(dof);
    let (graph, exprs) = derive_symbolic(&chain, [0.0, 0.0, -9.81]);
    let meta = meta_for(&chain, &format!("spatial{dof}"));
    let module = emit_module(&graph, &exprs, &meta).expect("emittable");
    (module, meta, graph.len())
}

fn rustfmt_check(code: &str, file_name: &str) {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(file_name);
    std::fs::write(&path, code).unwrap();
    let result = Command::new("rustfmt")
        .args(["--check", "--edition", "2021"])
        .arg(&path)
        .output()
        .expect("rustfmt runs");
    let diff = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "rustfmt would change {file_name}:\n{}",
        &diff[..diff.len().min(4000)]
    );
}

#[test]
fn seven_dof_module_is_rustfmt_clean_and_deterministic() {
    let (first, _, _) = emit_spatial(7);
    let (second, _, _) = emit_spatial(7);
    assert_eq!(first.code, second.code, "byte-identical across runs");
    rustfmt_check(&first.code, "spatial7.rs");
    let longest = first
        .code
        .lines()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0);
    assert!(longest <= 100, "a line of {longest} columns");
}

#[test]
fn twenty_dof_module_is_rustfmt_clean() {
    let (module, _, _) = emit_spatial(20);
    rustfmt_check(&module.code, "spatial20.rs");
}

#[test]
fn generated_code_names_the_body_and_term_of_each_block() {
    let chain = spatial_chain(7);
    let (module, _, _) = emit_spatial(7);
    // The fused function and its `#[inline(never)]` parts.
    let terms: String = module
        .code
        .split("\n}\n")
        .filter(|function| function.contains("fn terms(") || function.contains("fn terms_part"))
        .collect::<Vec<_>>()
        .join("\n}\n");
    assert!(terms.contains("fn terms("), "terms emitted");
    for (i, joint) in chain.joints.iter().enumerate() {
        let body = &joint.child_link;
        let mut blocks = vec![format!("// body {body}: joint transform")];
        // The first body's pose, motion and torque are single products, inlined into
        // their users: no statement of their own to head.
        if i > 0 {
            blocks.extend([
                format!("// body {body}: base-frame pose"),
                format!("// body {body}: RNEA forward pass (velocity, acceleration)"),
                format!("// body {body}: RNEA body force"),
                format!("// body {body}: RNEA backward pass"),
            ]);
        }
        for block in blocks {
            assert!(terms.contains(&block), "no `{block}` in terms:\n{terms}");
        }
    }
    for block in [
        "// M: composite inertia of body ",
        "// M: column ",
        "// J of frame 0: column ",
        "// J̇q̇: task-frame classical acceleration",
    ] {
        assert!(terms.contains(block), "no `{block}` in terms:\n{terms}");
    }
    // One comment per block: never two comment lines in a row.
    let lines: Vec<&str> = terms.lines().map(str::trim).collect();
    assert!(
        lines
            .windows(2)
            .all(|w| !(w[0].starts_with("// ") && w[1].starts_with("// "))),
        "{terms}"
    );
}
