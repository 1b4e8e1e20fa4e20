//! The plant FMU's variable table (docs/architecture.md, "FMU variables: Plant").

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use fmu::{Attributes, BaseType, Causality, Initial, SlotRange, Variability, VariableTable};
use robot_model::JointType;

/// The table and where each variable lives in the storage.
#[derive(Debug)]
pub struct PlantVariables {
    /// The variable table.
    pub table: VariableTable,
    /// Input joint torques/forces.
    pub tau: SlotRange,
    /// Output joint positions.
    pub q: SlotRange,
    /// Output joint velocities.
    pub dq: SlotRange,
    /// Output tip position.
    pub p: SlotRange,
    /// Output tip orientation (w, x, y, z).
    pub quat: SlotRange,
    /// Initial joint positions.
    pub q0: SlotRange,
    /// Initial joint velocities.
    pub dq0: SlotRange,
    /// Payload mass.
    pub payload_mass: usize,
    /// Payload centre of mass in the tip frame.
    pub payload_com: SlotRange,
    /// Viscous friction coefficients.
    pub friction: SlotRange,
    /// RK4 sub-step.
    pub integrator_step: usize,
}

fn joint_units(i: usize) -> (&'static str, &'static str, &'static str, &'static str) {
    match JOINT_TYPES[i] {
        JointType::Revolute => ("rad", "rad/s", "N.m", "N.m.s/rad"),
        JointType::Prismatic => ("m", "m/s", "N", "N.s/m"),
    }
}

/// Adds `name[1..=DOF]`, one Real per joint, with `template`'s attributes, the joint name
/// appended to its description and the unit `unit_of(joint)`.
fn joint_array(
    table: &mut VariableTable,
    name: &str,
    causality: Causality,
    variability: Variability,
    starts: [f64; DOF],
    template: &Attributes,
    unit_of: fn(usize) -> &'static str,
) -> SlotRange {
    let first = table.slot_counts().0;
    for (i, start) in starts.iter().enumerate() {
        let attributes = Attributes {
            description: format!("{}, joint {}", template.description, JOINT_NAMES[i]),
            unit: Some(unit_of(i)),
            ..template.clone()
        };
        table.add_real(
            &format!("{name}[{}]", i + 1),
            causality,
            variability,
            *start,
            &attributes,
        );
    }
    SlotRange {
        start: first,
        len: DOF,
    }
}

/// Start joint position: 0 if within the limits, else the middle of the range.
fn default_q0(i: usize) -> f64 {
    let limit = JOINT_LIMITS[i];
    if (limit.lower..=limit.upper).contains(&0.0)
        || !(limit.lower.is_finite() && limit.upper.is_finite())
    {
        0.0
    } else {
        0.5 * (limit.lower + limit.upper)
    }
}

impl PlantVariables {
    /// Builds the table: inputs, outputs, then parameters, with ModelStructure dependencies.
    pub fn new() -> Self {
        let mut t = VariableTable::new();
        let calc = Some(Initial::Calculated);
        let tau = joint_array(
            &mut t,
            "tau",
            Causality::Input,
            Variability::Continuous,
            [0.0; DOF],
            &Attributes {
                description: "Joint torque (force for prismatic joints)".to_owned(),
                initial: None,
                min: None,
                ..Attributes::default()
            },
            |i| joint_units(i).2,
        );
        let q = joint_array(
            &mut t,
            "q",
            Causality::Output,
            Variability::Continuous,
            [0.0; DOF],
            &Attributes {
                description: "Joint position".to_owned(),
                initial: calc,
                min: None,
                ..Attributes::default()
            },
            |i| joint_units(i).0,
        );
        let dq = joint_array(
            &mut t,
            "dq",
            Causality::Output,
            Variability::Continuous,
            [0.0; DOF],
            &Attributes {
                description: "Joint velocity".to_owned(),
                initial: calc,
                min: None,
                ..Attributes::default()
            },
            |i| joint_units(i).1,
        );
        let out = |d: &str, u| Attributes {
            description: d.to_owned(),
            unit: u,
            initial: calc,
            ..Attributes::default()
        };
        let p = t.add_real_array(
            "p",
            Causality::Output,
            Variability::Continuous,
            &[0.0; 3],
            &out("Tip position in the base frame", Some("m")),
        );
        let quat = t.add_real_array(
            "quat",
            Causality::Output,
            Variability::Continuous,
            &[1.0, 0.0, 0.0, 0.0],
            &out(
                "Tip orientation quaternion (w, x, y, z) in the base frame",
                None,
            ),
        );
        let q0 = joint_array(
            &mut t,
            "q0",
            Causality::Parameter,
            Variability::Fixed,
            std::array::from_fn(default_q0),
            &Attributes {
                description: "Initial joint position".to_owned(),
                initial: Some(Initial::Exact),
                min: None,
                ..Attributes::default()
            },
            |i| joint_units(i).0,
        );
        let dq0 = joint_array(
            &mut t,
            "dq0",
            Causality::Parameter,
            Variability::Fixed,
            [0.0; DOF],
            &Attributes {
                description: "Initial joint velocity".to_owned(),
                initial: Some(Initial::Exact),
                min: None,
                ..Attributes::default()
            },
            |i| joint_units(i).1,
        );
        let param = |d: &str, u, min| Attributes {
            description: d.to_owned(),
            unit: u,
            min,
            initial: Some(Initial::Exact),
            ..Attributes::default()
        };
        let payload_mass = t.add_real(
            "payload_mass",
            Causality::Parameter,
            Variability::Tunable,
            0.0,
            &param("Point payload mass at the tip", Some("kg"), Some(0.0)),
        );
        let payload_com = t.add_real_array(
            "payload_com",
            Causality::Parameter,
            Variability::Tunable,
            &[0.0; 3],
            &param("Payload centre of mass in the tip frame", Some("m"), None),
        );
        let friction = joint_array(
            &mut t,
            "friction",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &Attributes {
                description: "Viscous joint friction coefficient".to_owned(),
                initial: Some(Initial::Exact),
                min: Some(0.0),
                ..Attributes::default()
            },
            |i| joint_units(i).3,
        );
        let integrator_step = t.add_real(
            "integrator_step",
            Causality::Parameter,
            Variability::Fixed,
            1e-4,
            &Attributes {
                max: Some(1.0),
                ..param(
                    "Maximum RK4 sub-step inside a communication step",
                    Some("s"),
                    Some(1e-9),
                )
            },
        );

        let q0_vrs = t.value_references(BaseType::Real, q0);
        let dq0_vrs = t.value_references(BaseType::Real, dq0);
        for (i, (vr_q, vr_dq)) in t
            .value_references(BaseType::Real, q)
            .into_iter()
            .zip(t.value_references(BaseType::Real, dq))
            .enumerate()
        {
            t.set_variable_dependencies(vr_q, &[], &q0_vrs[i..=i]);
            t.set_variable_dependencies(vr_dq, &[], &dq0_vrs[i..=i]);
        }
        t.set_dependencies(BaseType::Real, p, &[], &q0_vrs);
        t.set_dependencies(BaseType::Real, quat, &[], &q0_vrs);
        PlantVariables {
            table: t,
            tau,
            q,
            dq,
            p,
            quat,
            q0,
            dq0,
            payload_mass,
            payload_com,
            friction,
            integrator_step,
        }
    }
}

impl Default for PlantVariables {
    fn default() -> Self {
        Self::new()
    }
}
