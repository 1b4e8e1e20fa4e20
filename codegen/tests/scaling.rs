//! Operation counts of the generated code grow like the recursive algorithms, not like
//! an expanded Lagrangian: M is O(n²), c, g, J, J̇q̇ are O(n) per entry row.
//!
//! Prints the table for n = 2 … 30 (run with `--nocapture`; recorded in docs/benchmarks.md).

use codegen::{generate_module, Options};

fn op_counts(dof: usize) -> Vec<(String, usize)> {
    let urdf = urdf_model::spatial_chain_urdf(dof);
    let generated = generate_module(&urdf, &Options::default()).expect("test arm generates");
    generated
        .module
        .op_counts
        .iter()
        .map(|count| (count.function.clone(), count.ops.total))
        .collect()
}

fn count_of(counts: &[(String, usize)], function: &str) -> f64 {
    counts
        .iter()
        .find(|(name, _)| *name == function)
        .map(|(_, total)| *total as f64)
        .unwrap_or_else(|| panic!("no operation count for {function}"))
}

/// Least-squares slope of log(ops) against log(n).
fn growth_exponent(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|(n, ops)| (n.ln(), ops.ln())).collect();
    let mean_x = logs.iter().map(|p| p.0).sum::<f64>() / logs.len() as f64;
    let mean_y = logs.iter().map(|p| p.1).sum::<f64>() / logs.len() as f64;
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mean_x) * (y - mean_y)).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mean_x).powi(2)).sum();
    sxy / sxx
}

#[test]
fn operation_counts_grow_polynomially() {
    let sizes = [2usize, 4, 6, 8, 10, 12, 15, 20, 25, 30];
    let functions = [
        "forward_kinematics",
        "jacobian",
        "jacobian_dot_qdot",
        "mass_matrix",
        "coriolis",
        "gravity",
        "terms",
    ];
    println!("| n | {} |", functions.join(" | "));
    println!("|---|{}", "---|".repeat(functions.len()));
    let mut table = Vec::new();
    for &n in &sizes {
        let counts = op_counts(n);
        let row: Vec<String> = functions
            .iter()
            .map(|f| format!("{}", count_of(&counts, f)))
            .collect();
        println!("| {n} | {} |", row.join(" | "));
        table.push((n, counts));
    }
    let fit = |function: &str| {
        let points: Vec<(f64, f64)> = table
            .iter()
            .filter(|(n, _)| *n >= 10)
            .map(|(n, counts)| (*n as f64, count_of(counts, function)))
            .collect();
        growth_exponent(&points)
    };
    let mass = fit("mass_matrix");
    let coriolis = fit("coriolis");
    let gravity = fit("gravity");
    let jacobian = fit("jacobian");
    println!("growth exponents (n = 10 … 30): M {mass:.2}, c {coriolis:.2}, g {gravity:.2}, J {jacobian:.2}");
    // M has n(n+1)/2 entries, each O(1) given the composite inertias: O(n²).
    assert!(mass <= 2.1, "M grows as n^{mass:.2}, faster than O(n²)");
    // RNEA is O(n); each of the n Jacobian columns is O(1) given the shared frames; g is
    // O(n) by the composite first moments.
    assert!(
        coriolis <= 1.3,
        "c grows as n^{coriolis:.2}, faster than O(n)"
    );
    assert!(
        gravity <= 1.3,
        "g grows as n^{gravity:.2}, faster than O(n)"
    );
    assert!(
        jacobian <= 1.3,
        "J grows as n^{jacobian:.2}, faster than O(n)"
    );
}
