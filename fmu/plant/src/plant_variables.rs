//! The plant FMU's variable table (docs/architecture.md, "FMU variables: Plant").

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use fmu::{Attributes, BaseType, Causality, Initial, SlotRange, Variability, VariableTable};
use robot_model::{JointType, JointUnits};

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
    /// Largest integrator sub-step.
    pub integrator_step: usize,
    /// Reflected rotor inertia added to M's diagonal.
    pub armature: SlotRange,
    /// Coulomb friction and stiction level.
    pub coulomb: SlotRange,
    /// Actuator saturation |τ_i| ≤ tau_limit_i.
    pub tau_limit: SlotRange,
    /// Hard-stop spring stiffness at the URDF position limits (0: off).
    pub hard_stop_stiffness: usize,
    /// Hard-stop damping while in contact.
    pub hard_stop_damping: usize,
    /// Standard deviation of the noise on the q outputs.
    pub noise_q_std: SlotRange,
    /// Standard deviation of the noise on the dq outputs.
    pub noise_dq_std: SlotRange,
    /// Seed of the noise generator (Integer slot).
    pub noise_seed: usize,
    /// Encoder quantum of the q outputs (0: none).
    pub encoder_resolution: SlotRange,
    /// Output delay in communication steps (Integer slot).
    pub output_delay_steps: usize,
    /// Input (torque) delay in communication steps (Integer slot).
    pub input_delay_steps: usize,
    /// Per-body mass factors.
    pub mass_scale: SlotRange,
    /// Per-body rotational-inertia factors.
    pub inertia_scale: SlotRange,
}

/// Units of joint `i`.
fn joint_units(i: usize) -> JointUnits {
    JOINT_TYPES[i].units()
}

/// Unit of the armature (reflected inertia) of joint i.
fn armature_unit(i: usize) -> &'static str {
    match JOINT_TYPES[i] {
        JointType::Revolute => "kg.m2",
        JointType::Prismatic => "kg",
    }
}

/// Default actuator limit: the URDF effort, or the largest finite Real when it has none.
fn default_tau_limit(i: usize) -> f64 {
    let effort = JOINT_LIMITS[i].effort;
    if effort.is_finite() && effort > 0.0 {
        effort
    } else {
        f64::MAX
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
            |i| joint_units(i).effort,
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
            |i| joint_units(i).position,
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
            |i| joint_units(i).velocity,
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
            |i| joint_units(i).position,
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
            |i| joint_units(i).velocity,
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
            |i| joint_units(i).damping,
        );
        let integrator_step = t.add_real(
            "integrator_step",
            Causality::Parameter,
            Variability::Fixed,
            1e-3,
            &Attributes {
                max: Some(1.0),
                ..param(
                    "Maximum Dormand-Prince 5 sub-step inside a communication step (a step within 1e-9 relative above a multiple uses that multiple)",
                    Some("s"),
                    Some(1e-9),
                )
            },
        );
        let tunable = |d: &str| Attributes {
            description: d.to_owned(),
            initial: Some(Initial::Exact),
            min: Some(0.0),
            ..Attributes::default()
        };
        let armature = joint_array(
            &mut t,
            "armature",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &tunable("Reflected rotor inertia added to the mass matrix diagonal (Pinocchio model.armature)"),
            armature_unit,
        );
        let coulomb = joint_array(
            &mut t,
            "coulomb",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &tunable("Coulomb friction and stiction level: a joint at rest stays put while the torque holding it is below it; a moving joint feels -coulomb*sign(dq)"),
            |i| joint_units(i).effort,
        );
        let tau_limit = joint_array(
            &mut t,
            "tau_limit",
            Causality::Parameter,
            Variability::Tunable,
            std::array::from_fn(default_tau_limit),
            &tunable("Actuator saturation: the applied torque is clamped to +-tau_limit (default: URDF effort)"),
            |i| joint_units(i).effort,
        );
        let hard_stop_stiffness = t.add_real(
            "hard_stop_stiffness",
            Causality::Parameter,
            Variability::Tunable,
            0.0,
            &Attributes {
                unit: Some("N.m/rad"),
                ..tunable("Hard stops at the URDF position limits: stiffness of the one-sided spring beyond a limit (0: no hard stops)")
            },
        );
        let hard_stop_damping = t.add_real(
            "hard_stop_damping",
            Causality::Parameter,
            Variability::Tunable,
            0.0,
            &Attributes {
                unit: Some("N.m.s/rad"),
                ..tunable(
                    "Hard stops: damping while beyond a limit (the stop only pushes, never pulls)",
                )
            },
        );
        let noise_q_std = joint_array(
            &mut t,
            "noise_q_std",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &tunable("Standard deviation of the Gaussian noise added to the q output"),
            |i| joint_units(i).position,
        );
        let noise_dq_std = joint_array(
            &mut t,
            "noise_dq_std",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &tunable("Standard deviation of the Gaussian noise added to the dq output"),
            |i| joint_units(i).velocity,
        );
        let noise_seed = t.add_integer(
            "noise_seed",
            Causality::Parameter,
            Variability::Fixed,
            1,
            None,
            &Attributes {
                description: "Seed of the sensor-noise generator (xoshiro256**; the same seed gives the same noise sequence)".to_owned(),
                initial: Some(Initial::Exact),
                ..Attributes::default()
            },
        );
        let encoder_resolution = joint_array(
            &mut t,
            "encoder_resolution",
            Causality::Parameter,
            Variability::Tunable,
            [0.0; DOF],
            &tunable("Encoder quantum: the q output is rounded to a multiple of it after the noise (0: no quantisation)"),
            |i| joint_units(i).position,
        );
        let max_delay = crate::delay_line::MAX_DELAY_STEPS as i32;
        let output_delay_steps = t.add_integer(
            "output_delay_steps",
            Causality::Parameter,
            Variability::Fixed,
            0,
            Some((0, max_delay)),
            &Attributes {
                description: format!("Outputs (q, dq, p, quat) are the measurements of this many communication steps earlier (0 ... {max_delay})"),
                initial: Some(Initial::Exact),
                ..Attributes::default()
            },
        );
        let input_delay_steps = t.add_integer(
            "input_delay_steps",
            Causality::Parameter,
            Variability::Fixed,
            0,
            Some((0, max_delay)),
            &Attributes {
                description: format!("The torque applied in a step is the tau input of this many communication steps earlier (0 ... {max_delay}; before that, the first step's tau)"),
                initial: Some(Initial::Exact),
                ..Attributes::default()
            },
        );
        let mut scale = |d: &str, name: &str| -> SlotRange {
            let first = t.slot_counts().0;
            for (i, joint) in JOINT_NAMES.iter().enumerate() {
                t.add_real(
                    &format!("{name}[{}]", i + 1),
                    Causality::Parameter,
                    Variability::Tunable,
                    1.0,
                    &Attributes {
                        description: format!("{d}, body moved by joint {joint}"),
                        ..tunable("")
                    },
                );
            }
            SlotRange {
                start: first,
                len: DOF,
            }
        };
        let mass_scale = scale(
            "Model mismatch: factor on the body mass (centre of mass kept)",
            "mass_scale",
        );
        let inertia_scale = scale(
            "Model mismatch: factor on the body's rotational inertia about its centre of mass",
            "inertia_scale",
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
            armature,
            coulomb,
            tau_limit,
            hard_stop_stiffness,
            hard_stop_damping,
            noise_q_std,
            noise_dq_std,
            noise_seed,
            encoder_resolution,
            output_delay_steps,
            input_delay_steps,
            mass_scale,
            inertia_scale,
        }
    }
}

impl Default for PlantVariables {
    fn default() -> Self {
        Self::new()
    }
}
