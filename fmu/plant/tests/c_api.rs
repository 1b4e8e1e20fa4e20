//! The plant FMU binary through its C ABI, loaded with libloading (fmu_conformance).

use fmu::{Causality, FmuModel};
use fmu_conformance::{self as conformance, real_vrs, FmuLibrary};
use fmu_plant::PlantModel;
use std::path::PathBuf;

/// The cdylib cargo built for this test run: target/<profile>/deps/libfmu_plant.so, next
/// to the test executable (cargo test does not copy it up to target/<profile>).
fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .expect("target/<profile>/deps")
        .join("libfmu_plant.so")
}

fn library() -> FmuLibrary {
    FmuLibrary::load(&library_path()).expect("load the plant cdylib")
}

fn guid() -> &'static str {
    &PlantModel::info().guid
}

fn torques(scale: f64) -> Vec<(u32, f64)> {
    real_vrs(PlantModel::variables(), Causality::Input)
        .into_iter()
        .enumerate()
        .map(|(i, vr)| (vr, scale * (1.0 + i as f64)))
        .collect()
}

fn outputs() -> Vec<u32> {
    real_vrs(PlantModel::variables(), Causality::Output)
}

fn table() -> &'static fmu::VariableTable {
    PlantModel::variables()
}

fmu_conformance::layer_conformance_tests!();

#[test]
fn non_finite_inputs_are_rejected() {
    conformance::check_non_finite_inputs(&library(), guid(), PlantModel::variables()).unwrap();
}

#[test]
fn instances_are_independent_also_on_threads() {
    conformance::check_independent_instances(
        &library(),
        guid(),
        &torques(0.5),
        &torques(-0.3),
        &outputs(),
    )
    .unwrap();
}

#[test]
fn reset_reproduces_the_first_run() {
    let (vr, _) = PlantModel::variables()
        .by_name("friction[1]")
        .expect("friction[1]");
    conformance::check_reset_rerun(&library(), guid(), &[(vr, 0.7)], &torques(0.5), &outputs())
        .unwrap();
}

#[test]
fn corrupt_serialized_states_are_refused_by_name_and_change_nothing() {
    let run = conformance::check_corrupted_serialized_states(
        &library(),
        guid(),
        &torques(0.5),
        &outputs(),
    )
    .unwrap();
    assert_eq!(run.len(), 14, "{run:?}");
}

#[test]
fn fmu_state_rollback_and_serialization_continue_identically() {
    conformance::check_fmu_state_rollback(&library(), guid(), &torques(0.5), &outputs()).unwrap();
}

#[test]
fn start_values_in_the_binary_equal_the_xml() {
    let xml =
        fmu::model_description::model_description_xml(PlantModel::info(), PlantModel::variables())
            .unwrap();
    conformance::check_start_values_match_model_description(&library(), &xml).unwrap();
}

/// The independent C importer (fmu/tests/c_importer) runs the plant: all 34 symbols resolve,
/// the wrong GUID is rejected, and a deserialized state replays the second half exactly.
#[test]
fn independent_c_importer_runs_the_plant() {
    let source =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/c_importer/fmi2_c_importer.c");
    let importer = library_path().with_file_name("fmi2_c_importer_plant");
    let compiled = std::process::Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O1", "-o"])
        .arg(&importer)
        .arg(&source)
        .arg("-ldl")
        .status()
        .expect("run cc");
    assert!(compiled.success(), "cc failed");
    let mut command = std::process::Command::new(&importer);
    command.arg(library_path()).arg(guid()).arg("200");
    command.args(torques(0.5).iter().map(|(vr, v)| format!("set:{vr}={v}")));
    command.args(outputs().iter().map(|vr| format!("get:{vr}")));
    let output = command.output().expect("run the C importer");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success() && stdout.contains("done"),
        "C importer failed:\n{stdout}"
    );
    let values = |prefix: &str| -> Vec<String> {
        stdout
            .lines()
            .filter_map(|l| l.strip_prefix(prefix))
            .map(str::to_owned)
            .collect()
    };
    assert_eq!(values("final ").len(), outputs().len());
    assert_eq!(
        values("final "),
        values("replay "),
        "replay from the deserialized state differs"
    );
}
