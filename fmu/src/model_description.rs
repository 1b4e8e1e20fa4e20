//! modelDescription.xml (FMI 2.0 §2.2) written with quick-xml + serde from the same
//! [`VariableTable`] and [`ModelInfo`] that drive the binary.

use crate::logger::LOG_CATEGORIES;
use crate::model::ModelInfo;
use crate::variable::{Causality, Initial, Variability, VariableKind, VariableTable};
use serde::Serialize;
use thiserror::Error;

/// Why the XML could not be written.
#[derive(Debug, Error)]
pub enum ModelDescriptionError {
    /// Serializer failure.
    #[error("writing modelDescription.xml: {0}")]
    Serialize(#[from] quick_xml::SeError),
    /// A Real attribute is NaN or infinite (not representable as xs:double here).
    #[error("variable {0}: non-finite start/min/max")]
    NonFinite(String),
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct FmiModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    base_unit: Option<BaseUnit>,
}

#[derive(Serialize, Default)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<XmlScalarVariable>,
}

#[derive(Serialize)]
struct XmlScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<XmlReal>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<XmlInteger>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<XmlBoolean>,
}

#[derive(Serialize)]
struct XmlReal {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize)]
struct XmlInteger {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct XmlBoolean {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Unknowns::is_empty")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Unknowns::is_empty")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

/// Exponents (kg, m, s, rad) of the SI units this project uses, for `<BaseUnit>`.
pub fn base_unit_exponents(unit: &str) -> Option<[i32; 4]> {
    Some(match unit {
        "rad" => [0, 0, 0, 1],
        "rad/s" => [0, 0, -1, 1],
        "rad/s2" => [0, 0, -2, 1],
        "m" => [0, 1, 0, 0],
        "m/s" => [0, 1, -1, 0],
        "m/s2" => [0, 1, -2, 0],
        "s" => [0, 0, 1, 0],
        "1/s" => [0, 0, -1, 0],
        "1/s2" => [0, 0, -2, 0],
        "Hz" => [0, 0, -1, 0],
        "kg" => [1, 0, 0, 0],
        "N" => [1, 1, -2, 0],
        "N.m" => [1, 2, -2, 0],
        "N.m/s" => [1, 2, -3, 0],
        "N.m/rad" => [1, 2, -2, -1],
        "N.m.s/rad" => [1, 2, -1, -1],
        "N.s/m" => [1, 0, -1, 0],
        _ => return None,
    })
}

/// Shortest decimal text that parses back to exactly `x`: plain for ordinary
/// magnitudes, with an exponent for very large or small ones (f64::MAX is written
/// 1.7976931348623157e308, not as 309 digits).
pub fn format_real(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e16 || x.abs() < 1e-5) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

fn dependency_list(vrs: &[u32]) -> String {
    let mut indices: Vec<u32> = vrs.iter().map(|vr| vr + 1).collect();
    indices.sort_unstable();
    indices.dedup();
    indices
        .iter()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join(" ")
}

/// The complete modelDescription.xml text of an FMU (deterministic: no timestamp).
pub fn model_description_xml(
    info: &ModelInfo,
    table: &VariableTable,
) -> Result<String, ModelDescriptionError> {
    let mut unit_names: Vec<&'static str> = Vec::new();
    let mut variables = Vec::with_capacity(table.variables().len());
    for (vr, v) in table.variables().iter().enumerate() {
        let initial = v.effective_initial();
        let has_start = initial != Some(Initial::Calculated);
        let (mut real, mut integer, mut boolean) = (None, None, None);
        match v.kind {
            VariableKind::Real {
                start,
                unit,
                min,
                max,
            } => {
                if !start.is_finite()
                    || min.is_some_and(|m| !m.is_finite())
                    || max.is_some_and(|m| !m.is_finite())
                {
                    return Err(ModelDescriptionError::NonFinite(v.name.clone()));
                }
                if let Some(u) = unit {
                    if !unit_names.contains(&u) {
                        unit_names.push(u);
                    }
                }
                real = Some(XmlReal {
                    unit,
                    min: min.map(format_real),
                    max: max.map(format_real),
                    start: has_start.then(|| format_real(start)),
                });
            }
            VariableKind::Integer { start, min, max } => {
                integer = Some(XmlInteger {
                    min,
                    max,
                    start: has_start.then_some(start),
                })
            }
            VariableKind::Boolean { start } => {
                boolean = Some(XmlBoolean {
                    start: has_start.then_some(start),
                })
            }
        }
        variables.push(XmlScalarVariable {
            name: v.name.clone(),
            value_reference: u32::try_from(vr).unwrap_or(u32::MAX),
            description: v.description.clone(),
            causality: causality_name(v.causality),
            variability: variability_name(v.variability),
            initial: v.initial.map(initial_name),
            real,
            integer,
            boolean,
        });
    }
    unit_names.sort_unstable();
    let units = unit_names
        .into_iter()
        .map(|name| Unit {
            name: name.to_owned(),
            base_unit: base_unit_exponents(name).map(|[kg, m, s, rad]| BaseUnit { kg, m, s, rad }),
        })
        .collect();
    let outputs = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| Unknown {
            index: i + 1,
            dependencies: dependency_list(&v.output_dependencies),
        })
        .collect();
    let initial_unknowns = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_initial_unknown())
        .map(|(i, v)| Unknown {
            index: i + 1,
            dependencies: dependency_list(&v.initial_dependencies),
        })
        .collect();
    let description = FmiModelDescription {
        fmi_version: "2.0",
        model_name: info.model_name.clone(),
        guid: info.guid.clone(),
        description: info.description.clone(),
        generation_tool: info.generation_tool.clone(),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: info.model_identifier.clone(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        },
        unit_definitions: UnitDefinitions { units },
        log_categories: LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|c| Category {
                    name: c.name,
                    description: c.description,
                })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start_time: format_real(0.0),
            stop_time: format_real(info.default_stop_time),
            step_size: format_real(info.default_step_size),
        },
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: Unknowns { unknowns: outputs },
            initial_unknowns: Unknowns {
                unknowns: initial_unknowns,
            },
        },
    };
    let mut body = String::new();
    let mut serializer = quick_xml::se::Serializer::new(&mut body);
    serializer.indent(' ', 2);
    description.serialize(serializer)?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variable::{Attributes, BaseType};

    fn example() -> (ModelInfo, VariableTable) {
        let mut t = VariableTable::new();
        let u = t.add_real_array(
            "u",
            Causality::Input,
            Variability::Continuous,
            &[0.5, -1.0],
            &Attributes {
                unit: Some("N.m"),
                ..Attributes::default()
            },
        );
        let y = t.add_real_array(
            "y",
            Causality::Output,
            Variability::Continuous,
            &[0.0, 0.0],
            &Attributes {
                initial: Some(Initial::Calculated),
                ..Attributes::default()
            },
        );
        t.add_real(
            "k",
            Causality::Parameter,
            Variability::Tunable,
            0.1,
            &Attributes {
                min: Some(0.0),
                max: Some(1e3),
                initial: Some(Initial::Exact),
                ..Attributes::default()
            },
        );
        t.add_integer(
            "law",
            Causality::Parameter,
            Variability::Fixed,
            4,
            Some((0, 5)),
            &Attributes::default(),
        );
        t.add_boolean(
            "on",
            Causality::Parameter,
            Variability::Tunable,
            true,
            &Attributes::default(),
        );
        let u_vrs = t.value_references(BaseType::Real, u);
        t.set_dependencies(BaseType::Real, y, &u_vrs, &u_vrs);
        let info = ModelInfo {
            model_name: "m".into(),
            model_identifier: "m_id".into(),
            guid: "{g}".into(),
            description: "d & <e>".into(),
            generation_tool: "t".into(),
            default_step_size: 0.001,
            default_stop_time: 2.0,
        };
        (info, t)
    }

    #[test]
    fn writes_attributes_units_and_structure() {
        let (info, table) = example();
        let xml = model_description_xml(&info, &table).unwrap();
        for expected in [
            r#"fmiVersion="2.0""#,
            r#"guid="{g}""#,
            r#"description="d &amp; &lt;e&gt;""#,
            r#"variableNamingConvention="structured""#,
            r#"modelIdentifier="m_id""#,
            r#"canHandleVariableCommunicationStepSize="true""#,
            r#"<DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>"#,
            r#"<Unit name="N.m">"#,
            r#"<BaseUnit kg="1" m="2" s="-2"/>"#,
            r#"<ScalarVariable name="u[2]" valueReference="1" causality="input" variability="continuous">"#,
            r#"<Real unit="N.m" start="-1"/>"#,
            r#"<Real min="0" max="1000" start="0.1"/>"#,
            r#"<Integer min="0" max="5" start="4"/>"#,
            r#"<Boolean start="true"/>"#,
            r#"<Unknown index="3" dependencies="1 2"/>"#,
        ] {
            assert!(xml.contains(expected), "missing {expected} in\n{xml}");
        }
        assert!(!xml.contains(r#"name="y[1]" valueReference="2" causality="output" variability="continuous" initial="calculated">
      <Real start"#));
        let outputs = xml
            .split("<Outputs>")
            .nth(1)
            .and_then(|s| s.split("</Outputs>").next())
            .unwrap();
        assert_eq!(outputs.matches("<Unknown").count(), 2);
    }

    #[test]
    fn rejects_non_finite_attributes() {
        let (info, mut table) = example();
        table.add_real(
            "bad",
            Causality::Parameter,
            Variability::Fixed,
            f64::NAN,
            &Attributes::default(),
        );
        assert!(
            matches!(model_description_xml(&info, &table), Err(ModelDescriptionError::NonFinite(name)) if name == "bad")
        );
    }

    #[test]
    fn reals_round_trip_and_stay_short() {
        for x in [
            0.0,
            -1.0,
            0.1,
            400.0,
            1e-9,
            2.5e-7,
            f64::MAX,
            -f64::MAX,
            1e20,
            123456.789,
        ] {
            let text = format_real(x);
            assert_eq!(text.parse::<f64>(), Ok(x), "{text}");
            assert!(text.len() <= 24, "{text} is too long");
        }
        assert_eq!(format_real(f64::MAX), "1.7976931348623157e308");
        assert_eq!(format_real(-1.0), "-1");
    }
}
