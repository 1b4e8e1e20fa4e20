//! Prints the chain of a URDF: the report tree, then one line per joint with its
//! placement and lumped body as plain numbers (for cross-checks against other tools).
//!
//! `cargo run -p urdf-model --example inspect_urdf -- FILE [BASE|-] [TIP] [--raw-axes]`

use urdf_model::{parse_urdf, ChainOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let raw_axes = args.iter().any(|a| a == "--raw-axes");
    let mut positional = args.iter().filter(|a| !a.starts_with("--"));
    let path = positional
        .next()
        .ok_or("usage: inspect_urdf FILE [BASE|-] [TIP] [--raw-axes]")?;
    let base = positional.next().filter(|b| *b != "-").cloned();
    let tip = positional.next().cloned();
    let text = std::fs::read_to_string(path)?;
    let urdf = parse_urdf(&text)?;
    let options = ChainOptions {
        base,
        tip,
        canonicalize_axes: !raw_axes,
        ..ChainOptions::default()
    };
    let (chain, report) = urdf.chain(&options)?;
    print!("{}", report.tree);
    println!(
        "snapped {} constants, max change {:e}; canonicalised {:?}",
        report.snapped.count, report.snapped.max_change, report.canonicalized_joints
    );
    let numbers = |values: &[f64]| {
        values
            .iter()
            .map(|v| format!("{v:e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for joint in &chain.joints {
        let t = joint.parent_to_joint;
        let b = joint.body;
        println!(
            "JOINT {} | {} | {} | {} | {} | {} | {}",
            joint.name,
            numbers(&t.translation),
            numbers(&t.rotation.concat()),
            numbers(&joint.axis),
            b.mass,
            numbers(&b.com),
            numbers(&b.inertia.concat())
        );
    }
    println!(
        "TIP {} | {} | {}",
        chain.tip_link(),
        numbers(&chain.frames[0].offset.translation),
        numbers(&chain.frames[0].offset.rotation.concat())
    );
    Ok(())
}
