//! An independent importer written in C (tests/c_importer/fmi2_c_importer.c, compiled with
//! the system `cc`) runs the example FMU: real variadic logger, wrong-GUID rejection,
//! serialized-state replay, and the same numbers as the Rust harness.

mod common;

use fmu_conformance::{FmuLibrary, TestInstance};
use std::path::PathBuf;
use std::process::Command;

fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps")
        .to_path_buf()
}

fn guid() -> String {
    common::EXAMPLE_GUID.to_owned()
}

#[test]
fn c_importer_runs_the_example_fmu() {
    let source =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/c_importer/fmi2_c_importer.c");
    let importer = profile_dir().join("fmi2_c_importer");
    let compiled = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O1", "-o"])
        .arg(&importer)
        .arg(&source)
        .arg("-ldl")
        .status()
        .expect("run cc");
    assert!(compiled.success(), "cc failed");
    let library = profile_dir().join("examples/libfirst_order_lag.so");
    common::assert_example_is_fresh(&library);
    let output = Command::new(&importer)
        .arg(&library)
        .arg(guid())
        .args(["100", "set:0=0.75", "get:1", "get:2"])
        .output()
        .expect("run the C importer");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "C importer failed:\n{stdout}");
    assert!(stdout.contains("version 2.0"), "{stdout}");
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("log 3 logStatusError c%s%d:") && l.contains("{bad%s%n}")),
        "wrong GUID not logged verbatim through \"%s\":\n{stdout}"
    );
    let values = |prefix: &str| -> Vec<f64> {
        stdout
            .lines()
            .filter_map(|l| l.strip_prefix(prefix))
            .filter_map(|l| l.split_whitespace().nth(1))
            .map(|v| v.parse().expect("number"))
            .collect()
    };
    let (final_values, replay) = (values("final "), values("replay "));
    assert_eq!(final_values.len(), 2, "{stdout}");
    assert_eq!(
        final_values, replay,
        "replay from the deserialized state differs"
    );
    let library = FmuLibrary::load(&library).unwrap();
    let inst = TestInstance::new(&library, "rust", &guid()).unwrap();
    inst.initialize(&[]).unwrap();
    let trace = inst.run(0.0, 0.001, 100, &[(0, 0.75)], &[1, 2]).unwrap();
    assert_eq!(trace[99], final_values, "C and Rust importers disagree");
}
