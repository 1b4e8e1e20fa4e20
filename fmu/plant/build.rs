//! Generates the robot module for the plant FMU from the URDF named by the environment
//! (FMU_URDF, FMU_BASE, FMU_TIP, FMU_TOOL_XYZ, FMU_TOOL_RPY, FMU_NAME) with
//! `codegen::generate_module`, and the FMU configuration (identifier, GUID).
//!
//! While code generation is unavailable the hand-written 2-link model in
//! tests/fixtures is used, with a warning, unless FMU_REQUIRE_GENERATED=1 (the packager
//! sets it, so a released FMU is always generated code).

use std::path::{Path, PathBuf};

fn parse_triple(var: &str) -> [f64; 3] {
    let Ok(text) = std::env::var(var) else {
        return [0.0; 3];
    };
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .unwrap_or_else(|e| panic!("{var}={text:?}: {e}"))
        })
        .collect();
    match parts.as_slice() {
        [x, y, z] => [*x, *y, *z],
        _ => panic!("{var}={text:?}: expected three comma-separated numbers"),
    }
}

fn main() {
    for var in [
        "FMU_URDF",
        "FMU_BASE",
        "FMU_TIP",
        "FMU_TOOL_XYZ",
        "FMU_TOOL_RPY",
        "FMU_NAME",
        "FMU_REQUIRE_GENERATED",
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    let manifest_dir =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let fallback = manifest_dir.join("tests/fixtures/two_link_model.rs");
    println!("cargo:rerun-if-changed={}", fallback.display());
    let urdf_path = std::env::var("FMU_URDF")
        .map(PathBuf::from)
        .unwrap_or_else(|_| manifest_dir.join("../../models/arm7.urdf"));
    println!("cargo:rerun-if-changed={}", urdf_path.display());
    let require_generated = std::env::var("FMU_REQUIRE_GENERATED").is_ok_and(|v| v == "1");

    let options = codegen::Options {
        base: std::env::var("FMU_BASE").ok(),
        tip: std::env::var("FMU_TIP").ok(),
        tool_xyz: parse_triple("FMU_TOOL_XYZ"),
        tool_rpy: parse_triple("FMU_TOOL_RPY"),
        name: std::env::var("FMU_NAME").ok(),
        ..codegen::Options::default()
    };
    let generated = std::fs::read_to_string(&urdf_path)
        .map_err(|e| format!("reading {}: {e}", urdf_path.display()))
        .and_then(|urdf| {
            codegen::generate_module(&urdf, &options)
                .map(|g| (urdf, g))
                .map_err(|e| format!("generating {}: {e}", urdf_path.display()))
        });
    let (name, code, source, urdf_text) = match generated {
        Ok((urdf, g)) => (
            options.name.clone().unwrap_or(g.module_name.clone()),
            g.code,
            format!(
                "generated from {}",
                urdf_path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default()
            ),
            urdf,
        ),
        Err(e) if !require_generated => {
            println!(
                "cargo:warning=fmu-plant: {e}; using the hand-written 2-link model {}",
                fallback.display()
            );
            let code = std::fs::read_to_string(&fallback)
                .expect("the 2-link fallback model is part of the crate");
            (
                options
                    .name
                    .clone()
                    .unwrap_or_else(|| "two_link".to_owned()),
                code,
                "hand-written 2-link fallback model".to_owned(),
                String::new(),
            )
        }
        Err(e) => panic!("fmu-plant: {e} (FMU_REQUIRE_GENERATED=1)"),
    };
    let options_text = format!("{options:?}");
    let version = std::env::var("CARGO_PKG_VERSION").unwrap_or_default();
    let guid = fmu::guid::content_guid(&[
        b"fmu-plant",
        version.as_bytes(),
        urdf_text.as_bytes(),
        options_text.as_bytes(),
        code.as_bytes(),
    ]);
    write(&out_dir.join("robot.rs"), &code);
    let config = format!(
        "/// Model name (robot name).\npub const MODEL_NAME: &str = {name:?};\n\
         /// FMI model identifier.\npub const MODEL_IDENTIFIER: &str = {identifier:?};\n\
         /// GUID: content hash of URDF, options and generated code.\npub const GUID: &str = {guid:?};\n\
         /// Where the robot model came from.\npub const MODEL_SOURCE: &str = {source:?};\n",
        identifier = format!("{name}_plant"),
    );
    write(&out_dir.join("plant_config.rs"), &config);
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}
