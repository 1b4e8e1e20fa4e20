//! Generates the models of `models/*.urdf` with `codegen` at build time.

use std::path::{Path, PathBuf};

/// (module name, URDF file in models/): the robots every Rust test can use.
const ROBOTS: [(&str, &str); 3] = [
    ("two_link", "two_link.urdf"),
    ("planar_4dof", "planar_4dof.urdf"),
    ("arm7", "arm7.urdf"),
];

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let models = manifest.join("../../models");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    for (module, file) in ROBOTS {
        generate(&models.join(file), module, &out);
    }
}

fn generate(urdf: &Path, module: &str, out: &Path) {
    println!("cargo:rerun-if-changed={}", urdf.display());
    let text = std::fs::read_to_string(urdf)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", urdf.display()));
    let options = codegen::Options {
        name: Some(module.to_owned()),
        ..codegen::Options::default()
    };
    let generated = codegen::generate_module(&text, &options)
        .unwrap_or_else(|e| panic!("{}: {e}", urdf.display()));
    let path = out.join(format!("{module}.rs"));
    std::fs::write(&path, generated.code)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}
