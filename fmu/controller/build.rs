//! Generates the robot module for the controller FMU from the URDF named by the
//! environment (FMU_URDF, FMU_BASE, FMU_TIP, FMU_TOOL_XYZ, FMU_TOOL_RPY, FMU_NAME; default
//! models/arm7.urdf) with `codegen::generate_module`, and the FMU configuration
//! (model name, identifier `<name>_controller`, content GUID).

use std::path::{Path, PathBuf};

/// Reads `X,Y,Z` from the environment variable `var` (zero when unset).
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

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}

/// Crate sources whose change must change the GUID (the controller's behaviour).
const CONTROL_SOURCES: &str = "../../control/src";

fn hash_inputs(dir: &Path, out: &mut Vec<Vec<u8>>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            hash_inputs(&path, out);
        } else if let Ok(bytes) = std::fs::read(&path) {
            out.push(bytes);
        }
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
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    // Keep the library mapped after dlclose (thread-local destructors of Rust's std).
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    let manifest_dir =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let urdf_path = std::env::var("FMU_URDF")
        .map(PathBuf::from)
        .unwrap_or_else(|_| manifest_dir.join("../../models/arm7.urdf"));
    println!("cargo:rerun-if-changed={}", urdf_path.display());
    let control_dir = manifest_dir.join(CONTROL_SOURCES);
    println!("cargo:rerun-if-changed={}", control_dir.display());

    let options = codegen::Options {
        base: std::env::var("FMU_BASE").ok(),
        tip: std::env::var("FMU_TIP").ok(),
        tool_xyz: parse_triple("FMU_TOOL_XYZ"),
        tool_rpy: parse_triple("FMU_TOOL_RPY"),
        name: std::env::var("FMU_NAME").ok(),
        ..codegen::Options::default()
    };
    let urdf = std::fs::read_to_string(&urdf_path)
        .unwrap_or_else(|e| panic!("fmu-controller: reading {}: {e}", urdf_path.display()));
    let generated = codegen::generate_module(&urdf, &options)
        .unwrap_or_else(|e| panic!("fmu-controller: generating {}: {e}", urdf_path.display()));
    let name = options
        .name
        .clone()
        .unwrap_or_else(|| generated.module_name.clone());
    let source = format!(
        "generated from {}",
        urdf_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    let options_text = format!("{options:?}");
    let version = std::env::var("CARGO_PKG_VERSION").unwrap_or_default();
    let mut control_code = Vec::new();
    hash_inputs(&control_dir, &mut control_code);
    let mut parts: Vec<&[u8]> = vec![
        b"fmu-controller",
        version.as_bytes(),
        urdf.as_bytes(),
        options_text.as_bytes(),
        generated.code.as_bytes(),
    ];
    parts.extend(control_code.iter().map(Vec::as_slice));
    let guid = fmu::guid::content_guid(&parts);
    write(&out_dir.join("robot.rs"), &generated.code);
    let config = format!(
        "/// Model name (robot name).\npub const MODEL_NAME: &str = {name:?};\n\
         /// FMI model identifier.\npub const MODEL_IDENTIFIER: &str = {identifier:?};\n\
         /// GUID: content hash of URDF, options, generated code and the control sources.\n\
         pub const GUID: &str = {guid:?};\n\
         /// Where the robot model came from.\npub const MODEL_SOURCE: &str = {source:?};\n",
        identifier = format!("{name}_controller"),
    );
    write(&out_dir.join("controller_config.rs"), &config);
}
