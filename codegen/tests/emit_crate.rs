//! The emitted crate builds, and its Rust API, its C ABI and the C99 source of the
//! same model compute bit for bit what the symbolic graph evaluates to (the emitted
//! code performs the same operations in the same order), split or not, in both
//! encodings of every function (AVX2 where the CPU has it, and the SSE2 baseline).

#[path = "emit_fixture.rs"]
mod emit_fixture;

use std::path::{Path, PathBuf};
use std::process::Command;

use codegen::emit::{
    emit_c, emit_c_with, emit_crate, emit_module, emit_module_with, write_c_files,
    write_target_cpu_config, EmitError, EmitOptions,
};
use emit_fixture::{planar_meta, planar_two_link};
use symbolic::Expr;

const Q: [f64; 2] = [0.7, -1.3];
const DQ: [f64; 2] = [0.25, 2.0];

/// Prints every term (Terms layout, then J̇) from the generated Rust API, one per line.
const DUMP_RS: &str = r#"use robot_model::RobotModel;
fn main() {
    let v: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (q, dq) = ([v[0], v[1]], [v[2], v[3]]);
    let mut terms = robot_model::Terms::<2>::default();
    planar2_model::Model.terms(&q, &dq, &mut terms);
    let mut jd = [[0.0; 6]; 2];
    planar2_model::Model.jacobian_derivative(&q, &dq, &mut jd);
    let mut m = [[0.0; 2]; 2];
    planar2_model::mass_matrix(&q, &mut m);
    assert_eq!(m, terms.mass_matrix, "mass_matrix and terms agree");
    // The baseline (SSE2) encoding: the same bits as the one `terms` ran (AVX2 here).
    let mut baseline = robot_model::Terms::<2>::default();
    planar2_model::terms_baseline(&q, &dq, &mut baseline);
    assert_eq!(format!("{baseline:?}"), format!("{terms:?}"), "the encodings agree");
    let flat = terms.position.iter()
        .chain(terms.rotation.as_flattened())
        .chain(terms.jacobian.as_flattened())
        .chain(&terms.jacobian_dot_qdot)
        .chain(terms.mass_matrix.as_flattened())
        .chain(&terms.coriolis)
        .chain(&terms.gravity)
        .chain(jd.as_flattened());
    for x in flat {
        println!("{x:?}");
    }
}
"#;

/// Calls the C ABI: NULL handling, then every term in the `planar2_terms` layout,
/// then J̇ (in-place: the output buffer overlaps the input `q`).
const MAIN_C: &str = r#"#include <stdio.h>
#include "planar2.h"
int main(void) {
    double q[PLANAR2_DOF] = {0.7, -1.3}, dq[PLANAR2_DOF] = {0.25, 2.0};
    double terms[PLANAR2_TERMS_SIZE], m[PLANAR2_DOF * PLANAR2_DOF], jd[6 * PLANAR2_DOF];
    int i;
    if (planar2_dof() != PLANAR2_DOF) return 2;
    if (planar2_mass_matrix(NULL, m) != -1 || planar2_terms(q, NULL, terms) != -1) return 3;
    if (planar2_terms(q, dq, terms) != 0 || planar2_mass_matrix(q, m) != 0) return 4;
    for (i = 0; i < PLANAR2_DOF * PLANAR2_DOF; ++i)
        if (m[i] != terms[PLANAR2_TERMS_MASS_MATRIX + i]) return 5;
    for (i = 0; i < PLANAR2_TERMS_SIZE; ++i) printf("%.17g\n", terms[i]);
    jd[0] = q[0];
    jd[1] = q[1];
    if (planar2_jacobian_derivative(jd, dq, jd) != 0) return 6;
    for (i = 0; i < 6 * PLANAR2_DOF; ++i) printf("%.17g\n", jd[i]);
    return 0;
}
"#;

fn expected_values(with_jacobian_derivative: bool) -> Vec<f64> {
    let (mut graph, exprs) = planar_two_link();
    let mut outputs: Vec<Expr> = exprs.position.to_vec();
    outputs.extend(exprs.rotation.iter().flatten());
    outputs.extend(exprs.jacobian.iter().flatten());
    outputs.extend(exprs.jacobian_dot_qdot);
    outputs.extend(exprs.mass_matrix.iter().flatten());
    outputs.extend(&exprs.coriolis);
    outputs.extend(&exprs.gravity);
    if with_jacobian_derivative {
        outputs.extend(exprs.jacobian_derivative.iter().flatten());
    }
    let names = ["q[0]", "q[1]", "dq[0]", "dq[1]"];
    let values = [Q[0], Q[1], DQ[0], DQ[1]];
    let bindings: Vec<(Expr, f64)> = names
        .iter()
        .zip(values)
        .map(|(name, value)| (graph.variable(name), value))
        .collect();
    graph.eval(&outputs, &bindings).unwrap()
}

fn parse_lines(text: &[u8]) -> Vec<f64> {
    String::from_utf8_lossy(text)
        .lines()
        .map(|line| line.trim().parse().expect("a number per line"))
        .collect()
}

fn run(command: &mut Command) -> std::process::Output {
    let output = command.output().expect("command starts");
    assert!(
        output.status.success(),
        "{command:?} failed ({}):\n{}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn build_crate(dir_name: &str, options: &EmitOptions) -> PathBuf {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module_with(&graph, &exprs, &meta, options).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir_name);
    emit_crate(&dir, &module, &meta).unwrap();
    std::fs::create_dir_all(dir.join("src/bin")).unwrap();
    std::fs::write(dir.join("src/bin/dump.rs"), DUMP_RS).unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(Command::new(cargo)
        .args(["build", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target")));
    dir
}

#[test]
fn emitted_crate_matches_the_graph_bit_for_bit_through_rust_and_c() {
    check_crate("planar2-model", &EmitOptions::default());
}

#[test]
fn split_functions_compute_the_same_bits() {
    let options = EmitOptions {
        max_lets_per_function: 2,
    };
    let dir = check_crate("planar2-split-model", &options);
    let model = std::fs::read_to_string(dir.join("src/model.rs")).unwrap();
    assert!(model.contains("fn terms_part1("), "terms is split");
    assert!(model.contains("w[0] = x"), "values cross parts");
}

/// Builds the crate emitted with `options` and compares its outputs with the graph's.
fn check_crate(dir_name: &str, options: &EmitOptions) -> PathBuf {
    let dir = build_crate(dir_name, options);
    let args = [Q[0], Q[1], DQ[0], DQ[1]].map(|x| format!("{x:?}"));
    let rust = run(Command::new(dir.join("target/debug/dump")).args(&args));
    assert_eq!(parse_lines(&rust.stdout), expected_values(true));

    let exe = dir.join("target/c_abi_check");
    std::fs::write(dir.join("main.c"), MAIN_C).unwrap();
    let lib_dir = dir.join("target/debug");
    run(Command::new("cc")
        .arg(dir.join("main.c"))
        .arg("-I")
        .arg(dir.join("include"))
        .arg("-L")
        .arg(&lib_dir)
        .arg("-lplanar2_model")
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .arg("-o")
        .arg(&exe));
    let c = run(&mut Command::new(&exe));
    assert_eq!(parse_lines(&c.stdout), expected_values(true));

    // The C99 source of the same model, through the same header and test program.
    let (graph, exprs) = planar_two_link();
    let source = emit_c_with(&graph, &exprs, &planar_meta(), options).unwrap();
    let header = std::fs::read_to_string(dir.join("include/planar2.h")).unwrap();
    assert_eq!(
        source.header, header,
        "one header for the crate and the C99 source"
    );
    let c99_dir = dir.join("c99");
    write_c_files(&c99_dir, &source).unwrap();
    let c99_exe = dir.join("target/c99_check");
    run(Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-O2",
        ])
        .arg(dir.join("main.c"))
        .arg(c99_dir.join("planar2.c"))
        .arg("-I")
        .arg(&c99_dir)
        .arg("-lm")
        .arg("-o")
        .arg(&c99_exe));
    let c99 = run(&mut Command::new(&c99_exe));
    assert_eq!(parse_lines(&c99.stdout), expected_values(true));
    dir
}

#[test]
fn c99_source_has_the_rust_modules_header_comment_and_functions() {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    let source = emit_c(&graph, &exprs, &meta).unwrap();
    assert_eq!(source.op_counts, module.op_counts);
    let rust_header: String = module
        .code
        .lines()
        .take_while(|line| line.starts_with("//"))
        .map(|line| format!("{line}\n"))
        .collect();
    assert!(source.source.starts_with(&rust_header));
    assert!(source.header.starts_with(&rust_header));
    for function in &module.functions {
        let definition = format!("int planar2_{}(", function.name);
        assert!(source.source.contains(&definition), "{definition}");
        let declaration = format!("int planar2_{}(", function.name);
        assert!(source.header.contains(&declaration), "{declaration}");
    }
    assert!(!source.source.contains("malloc"));
    assert_eq!(
        source
            .source
            .lines()
            .filter(|l| l.starts_with("#include"))
            .collect::<Vec<_>>(),
        ["#include \"planar2.h\"", "#include <math.h>"]
    );
}

#[test]
fn crate_for_an_invalid_name_is_refused() {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    let mut bad = meta;
    bad.module_name = "no spaces".into();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("never-written");
    assert!(matches!(
        emit_crate(&dir, &module, &bad),
        Err(EmitError::InvalidModuleName(_))
    ));
    assert!(!dir.exists());
}

#[test]
fn crate_built_for_x86_64_v3_computes_the_same_bits_and_the_opt_in_is_reversible() {
    let (graph, exprs) = planar_two_link();
    let meta = planar_meta();
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("planar2-v3-model");
    emit_crate(&dir, &module, &meta).unwrap();
    write_target_cpu_config(&dir, Some("x86-64-v3")).unwrap();
    let config = std::fs::read_to_string(dir.join(".cargo/config.toml")).unwrap();
    assert!(
        config.contains("rustflags = [\"-C\", \"target-cpu=x86-64-v3\"]"),
        "{config}"
    );
    assert!(matches!(
        write_target_cpu_config(&dir, Some("x86-64 v3\"]")),
        Err(EmitError::InvalidTargetCpu(_))
    ));
    // The opt-in build runs only on a CPU that has the instructions (this machine's CI).
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        std::fs::create_dir_all(dir.join("src/bin")).unwrap();
        std::fs::write(dir.join("src/bin/dump.rs"), DUMP_RS).unwrap();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        run(Command::new(cargo)
            .args(["build", "--offline", "--quiet"])
            .current_dir(&dir)
            .env_remove("RUSTFLAGS")
            .env("CARGO_TARGET_DIR", dir.join("target")));
        let args = [Q[0], Q[1], DQ[0], DQ[1]].map(|x| format!("{x:?}"));
        let rust = run(Command::new(dir.join("target/debug/dump")).args(&args));
        assert_eq!(parse_lines(&rust.stdout), expected_values(true));
    }
    // Regenerating without a target CPU removes the file again: portable by default.
    write_target_cpu_config(&dir, None).unwrap();
    assert!(!dir.join(".cargo/config.toml").exists());
}
