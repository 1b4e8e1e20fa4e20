//! Measurement (not a test): how long derivation, emission and the release build of the
//! emitted crate take for the n-DOF spatial test arm. Figures are in docs/benchmarks.md.
//!
//! `cargo run --release -p codegen --example large_robot_build [DOF] [MAX_LETS]`
//! (DOF default 30; MAX_LETS, the emitter's split threshold, default
//! [`EmitOptions::default`]).

use std::process::{Command, ExitCode};
use std::time::Instant;

use codegen::derive::derive_symbolic;
use codegen::emit::{emit_crate, emit_module_with, EmitOptions};
use urdf_model::{parse_urdf, ChainOptions};

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let dof: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(30);
    let mut options = EmitOptions::default();
    if let Some(max) = args.next().and_then(|v| v.parse().ok()) {
        options.max_lets_per_function = max;
    }
    match measure(dof, &options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("large_robot_build: {message}");
            ExitCode::FAILURE
        }
    }
}

fn measure(dof: usize, options: &EmitOptions) -> Result<(), String> {
    let start = Instant::now();
    let urdf = parse_urdf(&urdf_model::spatial_chain_urdf(dof)).map_err(|e| e.to_string())?;
    let (chain, _) = urdf
        .chain(&ChainOptions::default())
        .map_err(|e| e.to_string())?;
    let (graph, exprs) = derive_symbolic(&chain, [0.0, 0.0, -9.81]);
    let derived = start.elapsed();
    let meta = codegen::generate::chain_module_meta(
        &chain,
        &format!("spatial{dof}"),
        [0.0, 0.0, -9.81],
        vec![format!("test arm, {dof} DOF")],
    );
    let module = emit_module_with(&graph, &exprs, &meta, options).map_err(|e| e.to_string())?;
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
    let dir = std::env::temp_dir().join(format!("codegen-spatial{dof}-model"));
    emit_crate(&dir, &module, &meta).map_err(|e| e.to_string())?;
    let build = Instant::now();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "release build of {} failed: {status}",
            dir.display()
        ));
    }
    println!(
        "release build of the emitted crate (max {} lets per function): {:.1} s",
        options.max_lets_per_function,
        build.elapsed().as_secs_f64()
    );
    Ok(())
}
