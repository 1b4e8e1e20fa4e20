//! Measurement (not a test): what each term adds to the fused `terms` function, in
//! operations. For choosing where a cheaper algorithm would pay off (issue 10, item 3):
//! a term's *marginal* cost is `terms` minus `terms` without that term's outputs.
//!
//! `cargo run --release -p codegen --example term_marginal_ops -- URDF [BASE TIP]`

use std::process::ExitCode;

use codegen::{generate, Options};
use symbolic::Expr;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: term_marginal_ops URDF [BASE TIP]");
        return ExitCode::FAILURE;
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(error) => {
            eprintln!("cannot read {path}: {error}");
            return ExitCode::FAILURE;
        }
    };
    let options = Options {
        base: args.next(),
        tip: args.next(),
        ..Options::default()
    };
    let generated = match generate::generate_module(&text, &options) {
        Ok(generated) => generated,
        Err(error) => {
            eprintln!("{path}: {error}");
            return ExitCode::FAILURE;
        }
    };
    let e = &generated.exprs;
    let groups: Vec<(&str, Vec<Expr>)> = vec![
        (
            "FK",
            e.position
                .iter()
                .chain(e.rotation.iter().flatten())
                .copied()
                .collect(),
        ),
        ("J", e.jacobian.iter().flatten().copied().collect()),
        ("J̇q̇", e.jacobian_dot_qdot.to_vec()),
        ("M", e.mass_matrix.iter().flatten().copied().collect()),
        ("c", e.coriolis.clone()),
        ("g", e.gravity.clone()),
    ];
    let ops = |outputs: Vec<Expr>| generated.graph.schedule(&outputs).op_count().total;
    let all: Vec<Expr> = groups.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    let total = ops(all);
    println!("terms: {total} ops");
    for (name, outputs) in &groups {
        let rest: Vec<Expr> = groups
            .iter()
            .filter(|(other, _)| other != name)
            .flat_map(|(_, v)| v.iter().copied())
            .collect();
        println!(
            "{name:>4}: alone {:>5}, marginal {:>5}",
            ops(outputs.clone()),
            total - ops(rest)
        );
    }
    ExitCode::SUCCESS
}
