//! Prints the chain report of a URDF: `cargo run -p urdf-model --example inspect_urdf -- FILE [BASE] [TIP]`.

use urdf_model::{parse_urdf, ChainOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: inspect_urdf FILE [BASE] [TIP]")?;
    let base = args.next().filter(|b| b != "-");
    let tip = args.next();
    let text = std::fs::read_to_string(&path)?;
    let urdf = parse_urdf(&text)?;
    let options = ChainOptions {
        base,
        tip,
        ..ChainOptions::default()
    };
    let (chain, report) = urdf.chain(&options)?;
    print!("{}", report.tree);
    println!(
        "snapped {} constants, max change {:e}",
        report.snapped.count, report.snapped.max_change
    );
    println!("canonicalized: {:?}", report.canonicalized_joints);
    for (joint, body) in chain.joints.iter().zip(&report.bodies) {
        println!(
            "{} axis {:?} lumped {:?}\n  T {:?}\n  body {:?}",
            joint.name, joint.axis, body.links, joint.parent_to_joint, joint.body
        );
    }
    println!("tip {:?}", chain.tip);
    Ok(())
}
