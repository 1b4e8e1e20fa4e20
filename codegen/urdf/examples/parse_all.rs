//! Parses every URDF given on the command line and prints OK (links, joints, leaves) or
//! the error: `cargo run -p urdf-model --example parse_all -- FILES...`.

use urdf_model::{parse_urdf, ChainOptions};

fn main() {
    for path in std::env::args().skip(1) {
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) => {
                println!("{path}: cannot read: {e}");
                continue;
            }
        };
        match parse_urdf(&text) {
            Ok(urdf) => {
                let chain = urdf.chain(&ChainOptions::default());
                let summary = match chain {
                    Ok((chain, _)) => format!("default chain {} DOF", chain.dof()),
                    Err(e) => format!("default chain: {e}"),
                };
                println!(
                    "{path}: OK, {} links, {} joints; {summary}",
                    urdf.links().len(),
                    urdf.joints().len()
                );
            }
            Err(e) => println!("{path}: {e}"),
        }
    }
}
