//! The `fmi` crate parses both FMUs' modelDescription.xml with its own FMI 2.0 schema; the
//! parsed description must match the contract of docs/architecture.md "FMU variables".

mod common;

use std::collections::BTreeMap;

use common::{import, Role, TestResult, DOF};
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription};
use fmi::traits::FmiImport;

/// `(name, causality)` of every variable the contract lists for `role`, arrays expanded 1-based.
fn contract_variables(role: Role) -> Vec<(String, Causality)> {
    let n = DOF;
    let groups: &[(&str, usize, Causality)] = match role {
        Role::Plant => &[
            ("tau", n, Causality::Input),
            ("q", n, Causality::Output),
            ("dq", n, Causality::Output),
            ("p", 3, Causality::Output),
            ("quat", 4, Causality::Output),
            ("q0", n, Causality::Parameter),
            ("dq0", n, Causality::Parameter),
            ("payload_mass", 0, Causality::Parameter),
            ("payload_com", 3, Causality::Parameter),
            ("friction", n, Causality::Parameter),
            ("integrator_step", 0, Causality::Parameter),
            ("armature", n, Causality::Parameter),
            ("coulomb", n, Causality::Parameter),
            ("tau_limit", n, Causality::Parameter),
            ("hard_stop_stiffness", 0, Causality::Parameter),
            ("hard_stop_damping", 0, Causality::Parameter),
            ("noise_q_std", n, Causality::Parameter),
            ("noise_dq_std", n, Causality::Parameter),
            ("noise_seed", 0, Causality::Parameter),
            ("encoder_resolution", n, Causality::Parameter),
            ("output_delay_steps", 0, Causality::Parameter),
            ("input_delay_steps", 0, Causality::Parameter),
            ("mass_scale", n, Causality::Parameter),
            ("inertia_scale", n, Causality::Parameter),
        ],
        Role::Controller => &[
            ("q", n, Causality::Input),
            ("dq", n, Causality::Input),
            ("p_d", 3, Causality::Input),
            ("quat_d", 4, Causality::Input),
            ("v_d", 6, Causality::Input),
            ("a_d", 6, Causality::Input),
            ("q_null", n, Causality::Input),
            ("law", 0, Causality::Parameter),
            ("task", 0, Causality::Parameter),
            ("reference", 0, Causality::Parameter),
            ("axis_mask", 6, Causality::Parameter),
            ("ref_p", 3, Causality::Parameter),
            ("ref_quat", 4, Causality::Parameter),
            ("ref_duration", 0, Causality::Parameter),
            ("ref_center", 3, Causality::Parameter),
            ("ref_radius", 0, Causality::Parameter),
            ("ref_frequency", 0, Causality::Parameter),
            ("ref_ori_amplitude", 0, Causality::Parameter),
            ("kp", 6, Causality::Parameter),
            ("kd", 6, Causality::Parameter),
            ("zeta", 6, Causality::Parameter),
            ("use_damping_ratio", 0, Causality::Parameter),
            ("kp_joint", n, Causality::Parameter),
            ("kd_joint", n, Causality::Parameter),
            ("kp_null", 0, Causality::Parameter),
            ("kd_null", 0, Causality::Parameter),
            ("null_projector", 0, Causality::Parameter),
            ("use_q_null_input", 0, Causality::Parameter),
            ("tau_null_max", 0, Causality::Parameter),
            ("dls_sigma_threshold", 0, Causality::Parameter),
            ("dls_lambda_max", 0, Causality::Parameter),
            ("tau_max", n, Causality::Parameter),
            ("tau_rate_max", n, Causality::Parameter),
            ("err_clip_pos", 0, Causality::Parameter),
            ("err_clip_ori", 0, Causality::Parameter),
            ("gravity_comp", 0, Causality::Parameter),
            ("coriolis_comp", 0, Causality::Parameter),
            ("joint_limit_gain", 0, Causality::Parameter),
            ("joint_limit_margin", 0, Causality::Parameter),
            ("tau", n, Causality::Output),
            ("p", 3, Causality::Output),
            ("quat", 4, Causality::Output),
            ("p_ref", 3, Causality::Output),
            ("quat_ref", 4, Causality::Output),
            ("err_pos", 0, Causality::Output),
            ("err_ori", 0, Causality::Output),
            ("sigma_min", 0, Causality::Output),
            ("saturated", 0, Causality::Output),
            ("status", 0, Causality::Output),
        ],
    };
    let mut variables = Vec::new();
    for (name, len, causality) in groups {
        if *len == 0 {
            variables.push((name.to_string(), causality.clone()));
        } else {
            variables.extend((1..=*len).map(|i| (format!("{name}[{i}]"), causality.clone())));
        }
    }
    variables
}

/// Header attributes and the Co-Simulation element as parsed by the `fmi` crate.
fn check_header(role: Role, description: &Fmi2ModelDescription) -> TestResult {
    assert_eq!(description.fmi_version, "2.0", "{role:?}: fmiVersion");
    let guid = description.guid.as_str();
    let hex: String = guid.chars().filter(|c| c.is_ascii_hexdigit()).collect();
    assert!(
        guid.starts_with('{') && guid.ends_with('}') && hex.len() == 32,
        "{role:?}: GUID {guid:?} is not a braced 128-bit hex GUID"
    );
    let co_simulation = description
        .co_simulation
        .as_ref()
        .ok_or_else(|| format!("{role:?}: no CoSimulation element"))?;
    assert_eq!(co_simulation.model_identifier, role.model_identifier());
    assert!(description.model_exchange.is_none(), "{role:?}: CS only");
    assert_eq!(
        description.variable_naming_convention.as_deref(),
        Some("structured")
    );
    let step = description
        .default_experiment
        .as_ref()
        .and_then(|experiment| experiment.step_size);
    assert_eq!(step, Some(0.001), "{role:?}: DefaultExperiment stepSize");
    Ok(())
}

/// Variable names, causalities and value references against the contract.
fn check_variables(role: Role, description: &Fmi2ModelDescription) {
    let contract: BTreeMap<String, Causality> = contract_variables(role).into_iter().collect();
    let parsed: BTreeMap<String, Causality> = description
        .get_model_variables()
        .map(|v| (v.name.clone(), v.causality.clone()))
        .collect();
    assert_eq!(
        description.num_variables(),
        contract.len(),
        "{role:?}: number of variables"
    );
    assert_eq!(parsed, contract, "{role:?}: variable names and causalities");
    let mut references: Vec<u32> = description
        .get_model_variables()
        .map(|v| v.value_reference)
        .collect();
    references.sort_unstable();
    references.dedup();
    assert_eq!(
        references.len(),
        description.num_variables(),
        "{role:?}: value references are unique"
    );
}

/// ModelStructure: exactly the outputs, in order, each listed once under `Outputs`, with
/// dependencies only on inputs (FMI 2.0 §3.3.1 for Co-Simulation), and every output also
/// under `InitialUnknowns`.
fn check_model_structure(role: Role, description: &Fmi2ModelDescription) {
    let variables: Vec<_> = description.get_model_variables().collect();
    // ScalarVariable indices are 1-based.
    let output_indices: Vec<u32> = (1u32..)
        .zip(&variables)
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(index, _)| index)
        .collect();
    let listed: Vec<u32> = description
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    assert!(!output_indices.is_empty(), "{role:?}: has outputs");
    assert_eq!(listed, output_indices, "{role:?}: ModelStructure/Outputs");
    for unknown in &description.model_structure.outputs.unknowns {
        for dependency in &unknown.dependencies {
            let known = (*dependency as usize)
                .checked_sub(1)
                .and_then(|i| variables.get(i));
            let causality = known.map(|v| v.causality.clone());
            assert_eq!(
                causality,
                Some(Causality::Input),
                "{role:?}: output index {} depends on index {dependency}, not an input",
                unknown.index
            );
        }
    }
    let initial: Vec<u32> = description
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    for index in &output_indices {
        assert!(
            initial.contains(index),
            "{role:?}: output index {index} missing from InitialUnknowns"
        );
    }
}

/// The controller's outputs are direct feedthrough: τ must declare dependencies on q and dq.
fn check_controller_feedthrough(description: &Fmi2ModelDescription) -> TestResult {
    let variables: Vec<_> = description.get_model_variables().collect();
    let index_of = |name: &str| -> TestResult<u32> {
        let position = variables
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| format!("no variable {name}"))?;
        Ok(u32::try_from(position + 1)?)
    };
    let tau_1 = index_of("tau[1]")?;
    let unknown = description
        .model_structure
        .outputs
        .unknowns
        .iter()
        .find(|u| u.index == tau_1)
        .ok_or("tau[1] not under Outputs")?;
    for name in ["q[1]", "dq[1]"] {
        let index = index_of(name)?;
        assert!(
            unknown.dependencies.contains(&index),
            "controller tau[1] does not declare a dependency on {name}"
        );
    }
    Ok(())
}

#[test]
fn controller_model_description_parses_and_matches_the_contract() -> TestResult {
    let fmu = import(Role::Controller)?;
    let description = fmu.model_description();
    check_header(Role::Controller, description)?;
    check_variables(Role::Controller, description);
    check_model_structure(Role::Controller, description);
    check_controller_feedthrough(description)
}

#[test]
fn plant_model_description_parses_and_matches_the_contract() -> TestResult {
    let fmu = import(Role::Plant)?;
    let description = fmu.model_description();
    check_header(Role::Plant, description)?;
    check_variables(Role::Plant, description);
    check_model_structure(Role::Plant, description);
    Ok(())
}

#[test]
fn the_two_fmus_have_different_guids() -> TestResult {
    let controller = import(Role::Controller)?;
    let plant = import(Role::Plant)?;
    assert_ne!(
        controller.model_description().guid,
        plant.model_description().guid
    );
    Ok(())
}
