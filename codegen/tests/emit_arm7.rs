//! The default robot end to end through the emitter: the crate emitted for
//! `models/arm7.urdf` builds, computes bit for bit what its symbolic graph evaluates
//! to, and agrees with the numeric (f64) derivation.

use std::path::Path;
use std::process::Command;

use codegen::derive::{derive, derive_symbolic};
use codegen::emit::{emit_crate, emit_module, ModuleMeta};
use symbolic::Expr;
use urdf_model::{parse_urdf, Chain, ChainOptions};

const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Prints every term (Terms layout, then J̇) of the generated Rust API, one per line.
const DUMP_RS: &str = r#"use robot_model::RobotModel;
use arm7_model::DOF;
fn main() {
    let v: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let mut q = [0.0; DOF];
    let mut dq = [0.0; DOF];
    q.copy_from_slice(&v[..DOF]);
    dq.copy_from_slice(&v[DOF..]);
    let mut terms = robot_model::Terms::<DOF>::default();
    arm7_model::Model.terms(&q, &dq, &mut terms);
    let mut jd = [[0.0; 6]; DOF];
    arm7_model::Model.jacobian_derivative(&q, &dq, &mut jd);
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

fn arm7_chain() -> Chain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/arm7.urdf");
    let text = std::fs::read_to_string(&path).expect("models/arm7.urdf is readable");
    let urdf = parse_urdf(&text).expect("arm7 parses");
    urdf.chain(&ChainOptions::default()).expect("arm7 chain").0
}

fn meta_for(chain: &Chain) -> ModuleMeta {
    codegen::generate::chain_module_meta(chain, "arm7", GRAVITY, Vec::new())
}

/// Every term in the dump order, flattened.
fn flatten<S: Copy>(exprs: &codegen::ModelExprs<S>) -> Vec<S> {
    let mut all: Vec<S> = exprs.position.to_vec();
    all.extend(exprs.rotation.iter().flatten());
    all.extend(exprs.jacobian.iter().flatten());
    all.extend(exprs.jacobian_dot_qdot);
    all.extend(exprs.mass_matrix.iter().flatten());
    all.extend(&exprs.coriolis);
    all.extend(&exprs.gravity);
    all.extend(exprs.jacobian_derivative.iter().flatten());
    all
}

fn run(command: &mut Command) -> std::process::Output {
    let output = command.output().expect("command starts");
    assert!(
        output.status.success(),
        "{command:?} failed ({}):\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

#[test]
fn arm7_crate_matches_its_graph_exactly_and_the_numeric_derivation_closely() {
    let chain = arm7_chain();
    let n = chain.dof();
    let (mut graph, exprs) = derive_symbolic(&chain, GRAVITY);
    let meta = meta_for(&chain);
    let module = emit_module(&graph, &exprs, &meta).unwrap();
    for pattern in ["+ -", "- -", "0.0 *", "* 1.0 "] {
        assert!(!module.code.contains(pattern), "`{pattern}` emitted");
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("arm7-model");
    emit_crate(&dir, &module, &meta).unwrap();
    std::fs::create_dir_all(dir.join("src/bin")).unwrap();
    std::fs::write(dir.join("src/bin/dump.rs"), DUMP_RS).unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(Command::new(cargo)
        .args(["build", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target")));

    let outputs = flatten(&exprs);
    let q_vars: Vec<Expr> = (0..n).map(|i| graph.variable(&format!("q[{i}]"))).collect();
    let dq_vars: Vec<Expr> = (0..n)
        .map(|i| graph.variable(&format!("dq[{i}]")))
        .collect();
    for state in 0..3 {
        // Deterministic, well-spread joint states.
        let q: Vec<f64> = (0..n)
            .map(|i| ((i * 7 + state * 3) as f64 * 0.37).sin() * 1.5)
            .collect();
        let dq: Vec<f64> = (0..n)
            .map(|i| ((i * 5 + state) as f64 * 0.91).cos() * 2.0)
            .collect();
        let args: Vec<String> = q.iter().chain(&dq).map(|x| format!("{x:?}")).collect();
        let dump = run(Command::new(dir.join("target/debug/dump")).args(&args));
        let emitted: Vec<f64> = String::from_utf8_lossy(&dump.stdout)
            .lines()
            .map(|l| l.parse().unwrap())
            .collect();
        let bindings: Vec<(Expr, f64)> = q_vars
            .iter()
            .copied()
            .zip(q.iter().copied())
            .chain(dq_vars.iter().copied().zip(dq.iter().copied()))
            .collect();
        let evaluated = graph.eval(&outputs, &bindings).unwrap();
        assert_eq!(emitted, evaluated, "state {state}: emitted code ≠ graph");
        let numeric = flatten(&derive(&chain, &q, &dq, GRAVITY).unwrap());
        for (index, (&e, &x)) in emitted.iter().zip(&numeric).enumerate() {
            assert!(
                (e - x).abs() <= 1e-9 * (1.0 + x.abs()),
                "state {state}, entry {index}: emitted {e} vs numeric {x}"
            );
        }
    }
}
