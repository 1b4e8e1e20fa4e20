//! The build script of a robot FMU crate (`fmu/plant`, `fmu/controller`), in one call.
//!
//! Reads the robot from the environment — `FMU_URDF` (default `models/arm7.urdf`),
//! `FMU_BASE`, `FMU_TIP`, `FMU_TOOL_XYZ`, `FMU_TOOL_RPY` (`x,y,z`), `FMU_NAME` — generates
//! its model with `codegen::generate_module` into `OUT_DIR/robot.rs`, and writes
//! `OUT_DIR/<kind>_config.rs` with `MODEL_NAME`, `MODEL_IDENTIFIER` (`<name>_<kind>`),
//! `GUID` and `MODEL_SOURCE`. The GUID is a content hash of the URDF, the options, the
//! generated code and the FMU's own sources, so any change to what the binary does
//! changes it. Also links the cdylib with `-z nodelete`, so that an importer unloading
//! it cannot unmap code that Rust's thread-local destructors still need.
//!
//! Build scripts report failure by panicking with the message (cargo prints it), so
//! every error here is a panic naming the variable or file at fault.

use std::path::{Path, PathBuf};

/// The environment variables that select the robot.
pub const ROBOT_VARIABLES: [&str; 7] = [
    "FMU_URDF",
    "FMU_BASE",
    "FMU_TIP",
    "FMU_FRAME",
    "FMU_TOOL_XYZ",
    "FMU_TOOL_RPY",
    "FMU_NAME",
];

/// What differs between FMU crates.
pub struct FmuBuild<'a> {
    /// `plant` or `controller`: names the config file and the model identifier suffix.
    pub kind: &'a str,
    /// Source directories (relative to the crate's manifest) whose contents enter the GUID.
    pub hashed_sources: &'a [&'a str],
    /// Also write `OUT_DIR/chain_bodies.rs`: the chain's joint frames, axes and (lumped)
    /// body inertias as `BODIES: [crate::body_parameters::ChainBody; DOF]`, `TIP` and
    /// `CHAIN_GRAVITY` — the numeric description a model-mismatch plant scales at run time.
    pub chain_bodies: bool,
}

/// Runs the whole build script for `build` (see the crate documentation).
pub fn run(build: &FmuBuild<'_>) {
    for var in ROBOT_VARIABLES {
        println!("cargo:rerun-if-env-changed={var}");
    }
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(env("OUT_DIR"));
    let urdf_path = std::env::var("FMU_URDF")
        .map(PathBuf::from)
        .unwrap_or_else(|_| manifest_dir.join("../../models/arm7.urdf"));
    println!("cargo:rerun-if-changed={}", urdf_path.display());

    let options = codegen::Options {
        base: std::env::var("FMU_BASE").ok(),
        tip: std::env::var("FMU_TIP").ok(),
        // Whole-tree models: the controller's task frame (the primary frame).
        frames: std::env::var("FMU_FRAME")
            .ok()
            .map(|link| urdf_model::FrameOption { link, tool: None })
            .into_iter()
            .collect(),
        tool_xyz: triple("FMU_TOOL_XYZ"),
        tool_rpy: triple("FMU_TOOL_RPY"),
        name: std::env::var("FMU_NAME").ok(),
        ..codegen::Options::default()
    };
    let urdf = std::fs::read_to_string(&urdf_path)
        .unwrap_or_else(|e| panic!("fmu-{}: reading {}: {e}", build.kind, urdf_path.display()));
    let generated = codegen::generate_module(&urdf, &options).unwrap_or_else(|e| {
        panic!(
            "fmu-{}: generating {}: {e}",
            build.kind,
            urdf_path.display()
        )
    });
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

    let mut sources = Vec::new();
    for dir in build.hashed_sources {
        let dir = manifest_dir.join(dir);
        println!("cargo:rerun-if-changed={}", dir.display());
        collect_files(&dir, &mut sources);
    }
    let options_text = format!("{options:?}");
    let mut parts: Vec<&[u8]> = vec![
        build.kind.as_bytes(),
        env!("CARGO_PKG_VERSION").as_bytes(),
        urdf.as_bytes(),
        options_text.as_bytes(),
        generated.code.as_bytes(),
    ];
    parts.extend(sources.iter().map(Vec::as_slice));
    let guid = fmu::guid::content_guid(&parts);

    write(&out_dir.join("robot.rs"), &generated.code);
    if build.chain_bodies {
        write(
            &out_dir.join("chain_bodies.rs"),
            &chain_bodies_source(&generated.chain, options.gravity),
        );
    }
    let config = format!(
        "/// Model name (robot name).\npub const MODEL_NAME: &str = {name:?};\n\
         /// FMI model identifier.\npub const MODEL_IDENTIFIER: &str = {identifier:?};\n\
         /// GUID: content hash of URDF, options, generated code and the FMU's sources.\n\
         pub const GUID: &str = {guid:?};\n\
         /// Where the robot model came from.\npub const MODEL_SOURCE: &str = {source:?};\n",
        identifier = format!("{name}_{}", build.kind),
    );
    write(&out_dir.join(format!("{}_config.rs", build.kind)), &config);
}

/// The Rust source of `chain_bodies.rs` (see [`FmuBuild::chain_bodies`]); every number is
/// printed with `{:?}`, which round-trips f64 exactly.
pub fn chain_bodies_source(chain: &urdf_model::Chain, gravity: [f64; 3]) -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "/// Parents, joint frames, axes and lumped body inertias of the tree, depth-first (from the URDF,\n\
         /// after lumping, snapping and axis canonicalisation: the data the generated code was derived from).\n\
         pub const BODIES: [crate::body_parameters::ChainBody; DOF] = [\n",
    );
    // The primary frame: the body carrying it (a tip payload is lumped into that body)
    // and its offset on it.
    let (tip_body, tip) = chain
        .tip()
        .map_or((None, urdf_model::Transform::IDENTITY), |frame| {
            (frame.body, frame.offset)
        });
    for joint in &chain.joints {
        let body = &joint.body;
        let _ = writeln!(
            out,
            "    // {name} moves {link}\n    crate::body_parameters::ChainBody {{\n        \
             parent: {parent:?},\n        rotation: {rotation:?},\n        translation: {translation:?},\n        \
             axis: {axis:?},\n        prismatic: {prismatic},\n        mass: {mass:?},\n        \
             com: {com:?},\n        inertia: {inertia:?},\n    }},",
            name = joint.name,
            link = joint.child_link,
            parent = joint.parent,
            rotation = joint.parent_to_joint.rotation,
            translation = joint.parent_to_joint.translation,
            axis = joint.axis,
            prismatic = joint.kind == urdf_model::ChainJointKind::Prismatic,
            mass = body.mass,
            com = body.com,
            inertia = body.inertia,
        );
    }
    let _ = writeln!(
        out,
        "];\n/// The primary (tip) frame: its body and offset on it (rotation row-major, translation).\n\
         pub const TIP: crate::body_parameters::TipFrame = ({tip_body:?}, {:?}, {:?});\n\
         /// Gravity the model was generated with, base frame [m/s²].\n\
         pub const CHAIN_GRAVITY: [f64; 3] = {gravity:?};",
        tip.rotation, tip.translation
    );
    out
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("cargo sets {name}"))
}

/// `X,Y,Z` from the environment variable `var` (zero when unset).
fn triple(var: &str) -> [f64; 3] {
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
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => [*x, *y, *z],
        [_, _, _] => panic!("{var}={text:?}: values must be finite"),
        _ => panic!("{var}={text:?}: expected three comma-separated numbers"),
    }
}

/// Every file below `dir`, in sorted path order (so the hash is deterministic).
fn collect_files(dir: &Path, out: &mut Vec<Vec<u8>>) {
    let entries = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading hashed source directory {}: {e}", dir.display()));
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            collect_files(&path, out);
        } else {
            let bytes =
                std::fs::read(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
            // Contents only: the hash must not depend on where the checkout lives.
            out.push(bytes);
        }
    }
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}
