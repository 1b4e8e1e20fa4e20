//! modelDescription.xml (printed by the `controller-model-description` binary) against
//! the FMU binary: every start value in the XML is the value the binary starts with,
//! every variable of docs/architecture.md is there, and the outputs declare feedthrough.

mod common;

use common::*;
use fmu::fmi2_types::Fmi2Status;
use fmu_conformance::TestInstance;
use fmu_controller::robot::DOF;
use std::process::Command;

/// One `<ScalarVariable>` of the XML: name, value reference, type element, start text.
struct XmlVariable {
    name: String,
    value_reference: u32,
    type_name: String,
    start: Option<String>,
}

fn attribute(text: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = text.find(&key)? + key.len();
    let end = text[start..].find('"')? + start;
    Some(text[start..end].to_owned())
}

fn model_description() -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_controller-model-description"))
        .arg("xml")
        .output()
        .expect("run controller-model-description");
    assert!(output.status.success());
    String::from_utf8(output.stdout).expect("UTF-8 XML")
}

fn variables(xml: &str) -> Vec<XmlVariable> {
    xml.split("<ScalarVariable ")
        .skip(1)
        .map(|block| {
            // The split removed the space before the first attribute: put it back.
            let block = format!(
                " {}",
                &block[..block.find("</ScalarVariable>").expect("closed element")]
            );
            let block = block.as_str();
            let type_name = ["Real", "Integer", "Boolean"]
                .into_iter()
                .find(|t| block.contains(&format!("<{t}")))
                .expect("a type element")
                .to_owned();
            let type_element = &block[block.find(&format!("<{type_name}")).unwrap_or(0)..];
            XmlVariable {
                name: attribute(block, "name").expect("name"),
                value_reference: attribute(block, "valueReference")
                    .and_then(|v| v.parse().ok())
                    .expect("valueReference"),
                type_name,
                start: attribute(type_element, "start"),
            }
        })
        .collect()
}

#[test]
fn xml_start_values_are_the_binary_start_values() {
    let xml = model_description();
    let library = library();
    let discrete = DiscreteApi::load();
    let inst = TestInstance::new(&library, "xml", guid()).unwrap();
    enter_initialization(&inst);
    let mut compared = 0;
    for variable in variables(&xml) {
        let Some(start) = variable.start else {
            continue;
        };
        let vr = variable.value_reference;
        match variable.type_name.as_str() {
            "Real" => {
                let expected: f64 = start.parse().expect("a number");
                assert_eq!(get_reals(&inst, &[vr])[0], expected, "{}", variable.name);
            }
            "Integer" => {
                let expected: i32 = start.parse().expect("an integer");
                assert_eq!(
                    get_integer(&inst, vr),
                    (Fmi2Status::Ok, expected),
                    "{}",
                    variable.name
                );
            }
            _ => {
                let expected = start == "true";
                assert_eq!(
                    discrete.get_boolean(&inst, vr),
                    (Fmi2Status::Ok, expected),
                    "{}",
                    variable.name
                );
            }
        }
        compared += 1;
    }
    assert!(compared > 100, "only {compared} start values compared");
}

#[test]
fn every_architecture_variable_is_declared() {
    let xml = model_description();
    let names: Vec<String> = variables(&xml).into_iter().map(|v| v.name).collect();
    let joint = [
        "q",
        "dq",
        "q_null",
        "kp_joint",
        "kd_joint",
        "tau_max",
        "tau_rate_max",
        "tau",
    ];
    let fixed: [(&str, usize); 12] = [
        ("p_d", 3),
        ("quat_d", 4),
        ("v_d", 6),
        ("a_d", 6),
        ("kp", 6),
        ("kd", 6),
        ("zeta", 6),
        ("p", 3),
        ("quat", 4),
        ("p_ref", 3),
        ("quat_ref", 4),
        ("ref_p", 3),
    ];
    let mut expected: Vec<String> = Vec::new();
    for name in joint {
        expected.extend((1..=DOF).map(|i| format!("{name}[{i}]")));
    }
    for (name, len) in fixed {
        expected.extend((1..=len).map(|i| format!("{name}[{i}]")));
    }
    for name in [
        "law",
        "task",
        "reference",
        "ref_duration",
        "ref_radius",
        "ref_frequency",
        "use_damping_ratio",
        "kp_null",
        "kd_null",
        "null_projector",
        "tau_null_max",
        "dls_sigma_threshold",
        "dls_lambda_max",
        "err_clip_pos",
        "err_clip_ori",
        "gravity_comp",
        "coriolis_comp",
        "joint_limit_gain",
        "joint_limit_margin",
        "err_pos",
        "err_ori",
        "sigma_min",
        "saturated",
        "status",
    ] {
        expected.push(name.to_owned());
    }
    expected.extend((1..=3).map(|i| format!("ref_center[{i}]")));
    expected.extend((1..=4).map(|i| format!("ref_quat[{i}]")));
    let missing: Vec<&String> = expected.iter().filter(|n| !names.contains(n)).collect();
    assert!(missing.is_empty(), "missing: {missing:?}");
}

#[test]
fn outputs_are_direct_feedthrough_of_q() {
    let xml = model_description();
    let structure = &xml[xml.find("<Outputs>").expect("ModelStructure/Outputs")..];
    let outputs = &structure[..structure.find("</Outputs>").expect("closed Outputs")];
    let q1_index = vr("q[1]") + 1;
    for name in ["tau[1]", "p[1]", "err_pos", "sigma_min", "status"] {
        let index = vr(name) + 1;
        let key = format!("<Unknown index=\"{index}\"");
        let element = &outputs[outputs
            .find(&key)
            .unwrap_or_else(|| panic!("{name} not an output"))..];
        let dependencies = attribute(element, "dependencies").expect("dependencies");
        assert!(
            dependencies.split(' ').any(|d| d == q1_index.to_string()),
            "{name} does not depend on q[1]: {dependencies}"
        );
    }
}
