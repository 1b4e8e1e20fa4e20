//! The declarative controller variable table (`controller_variables.rs`, one row per
//! variable) produces the same modelDescription.xml as the 1,010 hand-written lines it
//! replaced: same names, value references, causality, variability, initial, start
//! values, units, ranges, descriptions and ModelStructure. The reference is that table's
//! XML for the default robot (arm7), saved before the change; only the GUID, a hash of the
//! crate's sources, is left out of the comparison.

use fmu::FmuModel;
use fmu_controller::ControllerModel;

/// `xml` with the value of the `guid="…"` attribute blanked.
fn without_guid(xml: &str) -> String {
    let Some(start) = xml.find("guid=\"") else {
        return xml.to_owned();
    };
    let value = start + "guid=\"".len();
    let end = xml[value..].find('"').map_or(xml.len(), |n| value + n);
    format!("{}{}", &xml[..value], &xml[end..])
}

#[test]
fn model_description_equals_the_hand_written_tables() {
    assert_eq!(
        fmu_controller::config::MODEL_IDENTIFIER,
        "arm7_controller",
        "the reference XML is the default robot's (arm7): build without FMU_URDF/FMU_NAME"
    );
    let reference = include_str!("data/arm7_controller_modelDescription.xml");
    let xml = fmu::model_description::model_description_xml(
        ControllerModel::info(),
        ControllerModel::variables(),
    )
    .expect("the table serializes");
    let (expected, actual) = (without_guid(reference), without_guid(&xml));
    if expected != actual {
        let first = expected
            .lines()
            .zip(actual.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(0);
        panic!(
            "modelDescription.xml differs from the reference at line {}:\n  reference: {}\n  table:     {}",
            first + 1,
            expected.lines().nth(first).unwrap_or("<end>"),
            actual.lines().nth(first).unwrap_or("<end>")
        );
    }
    assert!(xml.contains("name=\"kp[6]\"") && xml.contains("name=\"axis_mask[6]\""));
}
