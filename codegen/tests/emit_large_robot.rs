//! The emitter on derived models of the n-DOF spatial test arm: the text stays
//! rustfmt-clean and deterministic at real sizes, and (ignored, a measurement) how
//! long derivation, emission and the release build of the emitted crate take.

use std::process::Command;
use std::time::Instant;

use codegen::derive::derive_symbolic;
use codegen::emit::{
    emit_crate, emit_module, emit_module_with, EmitOptions, EmittedModule, ModuleMeta,
};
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

/// Measurement, run with `cargo test --release -p codegen --test emit_large_robot --
/// --ignored --nocapture` (EMIT_DOF selects the DOF, default 30; EMIT_MAX_LETS the
/// split threshold, default [`EmitOptions::default`]).
#[test]
#[ignore = "measurement: builds a large crate in release mode"]
fn measure_large_robot() {
    let dof: usize = std::env::var("EMIT_DOF")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    let start = Instant::now();
    let chain = spatial_chain(dof);
    let (graph, exprs) = derive_symbolic(&chain, [0.0, 0.0, -9.81]);
    let derived = start.elapsed();
    let meta = meta_for(&chain, &format!("spatial{dof}"));
    let mut options = EmitOptions::default();
    if let Some(max) = std::env::var("EMIT_MAX_LETS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        options.max_lets_per_function = max;
    }
    let module = emit_module_with(&graph, &exprs, &meta, &options).unwrap();
    let emitted = start.elapsed() - derived;
    println!(
        "{dof} DOF: {} graph nodes, derive {:.2} s, emit {:.2} s, {} lines, {} bytes",
        graph.len(),
        derived.as_secs_f64(),
        emitted.as_secs_f64(),
        module.code.lines().count(),
        module.code.len()
    );
    for count in &module.op_counts {
        println!("  {}: {}", count.function, count.ops);
    }
    assert!(derived.as_secs_f64() + emitted.as_secs_f64() < 30.0);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("spatial{dof}-model"));
    emit_crate(&dir, &module, &meta).unwrap();
    let build = Instant::now();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .status()
        .unwrap();
    assert!(status.success());
    println!(
        "release build of the emitted crate (max {} lets per function): {:.1} s",
        options.max_lets_per_function,
        build.elapsed().as_secs_f64()
    );
}
