//! The multi-task controller FMU binary (default build: arm7 with tasks/arm7.json)
//! through its C ABI: the fmu layer's whole conformance and misuse suite (as the
//! single-task controller's), then the hierarchy's own outputs.

use fmu::{Causality, FmuModel, VariableTable};
use fmu_conformance::{self as conformance, real_vrs, FmuLibrary, TestInstance};
use fmu_hierarchy::robot::DOF;
use fmu_hierarchy::HierarchyModel;
use std::path::PathBuf;

const HOME: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .expect("target/<profile>/deps")
        .join("libfmu_hierarchy.so")
}

fn library() -> FmuLibrary {
    FmuLibrary::load(&library_path()).expect("load the hierarchy cdylib")
}

fn guid() -> &'static str {
    &HierarchyModel::info().guid
}

fn table() -> &'static VariableTable {
    HierarchyModel::variables()
}

fn vr(name: &str) -> u32 {
    table()
        .by_name(name)
        .map(|(vr, _)| vr)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

fn pairs(name: &str, values: &[f64]) -> Vec<(u32, f64)> {
    (1..=values.len())
        .map(|i| vr(&format!("{name}[{i}]")))
        .zip(values.iter().copied())
        .collect()
}

fn home_inputs(offset: f64, dq_scale: f64) -> Vec<(u32, f64)> {
    let mut inputs = pairs("q", &HOME);
    inputs.extend(pairs(
        "dq",
        &std::array::from_fn::<f64, DOF, _>(|i| dq_scale * (i as f64 + 1.0)),
    ));
    inputs.extend(pairs("tool_position.p_d", &[0.3 + offset, 0.0, 0.5]));
    inputs.extend(pairs("tool_orientation.quat_d", &[0.0, 1.0, 0.0, 0.0]));
    inputs.extend(pairs("posture.q_d", &HOME));
    inputs
}

fn outputs() -> Vec<u32> {
    real_vrs(table(), Causality::Output)
}

fmu_conformance::layer_conformance_tests!();

#[test]
fn non_finite_inputs_are_rejected_with_a_log_line_and_finite_torques() {
    conformance::check_non_finite_inputs(&library(), guid(), table()).unwrap();
}

#[test]
fn instances_are_independent_also_on_threads() {
    conformance::check_independent_instances(
        &library(),
        guid(),
        &home_inputs(0.05, 0.1),
        &home_inputs(-0.08, -0.2),
        &outputs(),
    )
    .unwrap();
}

#[test]
fn reset_reproduces_the_first_run_and_restores_start_values() {
    let tuned: Vec<(u32, f64)> = pairs("tau_rate_max", &[500.0; DOF])
        .into_iter()
        .chain([(vr("tool_position.kp[1]"), 900.0)])
        .collect();
    conformance::check_reset_rerun(
        &library(),
        guid(),
        &tuned,
        &home_inputs(0.05, 0.1),
        &outputs(),
    )
    .unwrap();
}

#[test]
fn fmu_state_rollback_passes_the_layer_conformance_check() {
    conformance::check_fmu_state_rollback(&library(), guid(), &home_inputs(0.05, 0.1), &outputs())
        .unwrap();
}

#[test]
fn corrupt_serialized_states_are_refused_by_name_and_change_nothing() {
    let run = conformance::check_corrupted_serialized_states(
        &library(),
        guid(),
        &home_inputs(0.05, 0.1),
        &outputs(),
    )
    .unwrap();
    assert_eq!(run.len(), 14, "{run:?}");
}

#[test]
fn start_values_match_the_model_description() {
    let xml = fmu::model_description::model_description_xml(HierarchyModel::info(), table())
        .expect("xml");
    conformance::check_start_values_match_model_description(&library(), &xml).unwrap();
}

#[test]
fn the_hierarchy_outputs_are_published() {
    let library = library();
    let inst = TestInstance::new(&library, "outputs", guid()).unwrap();
    inst.initialize(&[]).unwrap();
    let inputs = home_inputs(0.05, 0.0);
    let names = [
        "tau[1]",
        "tool_position.err_pos",
        "tool_orientation.err_ori",
        "posture.err",
        "level_sigma_min[1]",
        "level_sigma_min[2]",
        "tool_position.p[3]",
        "tool_orientation.quat[1]",
    ];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let values = inst.run(0.0, 0.001, 5, &inputs, &vrs).unwrap();
    let last = values.last().expect("five steps");
    assert!(last.iter().all(|v| v.is_finite()), "{last:?}");
    assert!(last[1] > 0.0 && last[1] < 0.2, "position error {}", last[1]);
    assert!(
        last[4] > 0.0 && last[5] > 0.0,
        "σ_min per level {:?}",
        &last[4..]
    );
}
