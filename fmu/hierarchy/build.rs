//! Reads the robot (`FMU_URDF`, default `models/arm7.urdf`; `FMU_BASE`; `FMU_NAME`) and
//! the task file (`FMU_TASKS`, default `tasks/arm7.json`), validates the tasks, generates
//! the whole-tree model with one task frame per frame the tasks name, and writes
//! `OUT_DIR/robot.rs`, `OUT_DIR/hierarchy_spec.rs` and `OUT_DIR/hierarchy_config.rs`
//! (name, identifier `<name>_hierarchy`, GUID: a content hash of URDF, task file,
//! generated code and the sources of this crate, the fmu layer and `control`).
//! Build scripts report failure by panicking with the message, which names the file and
//! the element at fault.

#[path = "build/task_file.rs"]
mod task_file;

use std::path::{Path, PathBuf};

fn main() {
    for var in ["FMU_URDF", "FMU_BASE", "FMU_NAME", "FMU_TASKS"] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    let urdf_path = std::env::var("FMU_URDF")
        .map(PathBuf::from)
        .unwrap_or_else(|_| manifest.join("../../models/arm7.urdf"));
    let tasks_path = std::env::var("FMU_TASKS")
        .map(PathBuf::from)
        .unwrap_or_else(|_| manifest.join("tasks/arm7.json"));
    println!("cargo:rerun-if-changed={}", urdf_path.display());
    println!("cargo:rerun-if-changed={}", tasks_path.display());
    let fail = |what: String| -> ! { panic!("fmu-hierarchy: {what}") };
    let tasks_text = std::fs::read_to_string(&tasks_path)
        .unwrap_or_else(|e| fail(format!("reading {}: {e}", tasks_path.display())));
    let file = task_file::parse(&tasks_text)
        .unwrap_or_else(|e| fail(format!("{}: {e}", tasks_path.display())));
    let frames =
        task_file::frames(&file).unwrap_or_else(|e| fail(format!("{}: {e}", tasks_path.display())));
    let urdf = std::fs::read_to_string(&urdf_path)
        .unwrap_or_else(|e| fail(format!("reading {}: {e}", urdf_path.display())));
    let options = codegen::Options {
        base: std::env::var("FMU_BASE").ok(),
        frames: frames
            .iter()
            .map(|f| urdf_model::FrameOption {
                link: f.link.clone(),
                tool: (f.xyz != [0.0; 3] || f.rpy != [0.0; 3])
                    .then(|| urdf_model::Transform::from_xyz_rpy(f.xyz, f.rpy)),
            })
            .collect(),
        name: std::env::var("FMU_NAME").ok(),
        ..codegen::Options::default()
    };
    if frames.is_empty() {
        fail(format!(
            "{}: the hierarchy has no frame task (the model needs at least one task frame)",
            tasks_path.display()
        ));
    }
    let generated = codegen::generate_module(&urdf, &options).unwrap_or_else(|e| {
        fail(format!(
            "generating {} for the frames of {}: {e}",
            urdf_path.display(),
            tasks_path.display()
        ))
    });
    let joint_names: Vec<String> = generated
        .chain
        .joints
        .iter()
        .map(|j| j.name.clone())
        .collect();
    let levels = task_file::resolve(&file, &frames, &joint_names)
        .unwrap_or_else(|e| fail(format!("{}: {e}", tasks_path.display())));
    let spec_source = task_file::rust_source(&file, &levels, &frames);
    let name = options
        .name
        .clone()
        .unwrap_or_else(|| generated.module_name.clone());

    let mut parts: Vec<Vec<u8>> = vec![
        b"hierarchy".to_vec(),
        env!("CARGO_PKG_VERSION").as_bytes().to_vec(),
        urdf.into_bytes(),
        format!("{options:?}").into_bytes(),
        tasks_text.into_bytes(),
        generated.code.as_bytes().to_vec(),
    ];
    for dir in ["src", "build", "../src", "../../control/src"] {
        let dir = manifest.join(dir);
        println!("cargo:rerun-if-changed={}", dir.display());
        collect_files(&dir, &mut parts);
    }
    let slices: Vec<&[u8]> = parts.iter().map(Vec::as_slice).collect();
    let guid = fmu_packaging::guid::content_guid(&slices);
    let source = format!(
        "generated from {} with the tasks of {}",
        file_name(&urdf_path),
        file_name(&tasks_path)
    );
    write(&out_dir.join("robot.rs"), &generated.code);
    write(&out_dir.join("hierarchy_spec.rs"), &spec_source);
    write(
        &out_dir.join("hierarchy_config.rs"),
        &format!(
            "/// Model name (robot name).\npub const MODEL_NAME: &str = {name:?};\n\
             /// FMI model identifier.\npub const MODEL_IDENTIFIER: &str = {identifier:?};\n\
             /// GUID: content hash of URDF, task file, options, generated code and sources.\n\
             pub const GUID: &str = {guid:?};\n\
             /// Where the robot model and the hierarchy came from.\npub const MODEL_SOURCE: &str = {source:?};\n",
            identifier = format!("{name}_hierarchy"),
        ),
    );
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Every file below `dir`, in sorted path order (contents only, for the GUID).
fn collect_files(dir: &Path, out: &mut Vec<Vec<u8>>) {
    let entries = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading hashed source directory {}: {e}", dir.display()));
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for path in paths {
        if path.is_dir() {
            collect_files(&path, out);
        } else {
            out.push(
                std::fs::read(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display())),
            );
        }
    }
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}
