//! The controller FMU's variable table (docs/architecture.md, "FMU variables: Controller"),
//! one row per element of `control::Inputs`, `control::Params` and `control::Outputs`.
//! Each row also names the codec of its value ([`crate::signal_mapping`]), from which the
//! start values (the encoding of `Params::with_effort_limits(JOINT_LIMITS)`,
//! `Inputs::default()` and `Outputs::default()`, so the binary and modelDescription.xml
//! share them) and [`read_params`], [`read_inputs`] and [`write_outputs`] are generated.

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use crate::signal_mapping::{read_field, read_total, write_field, Codec, Enumerated, Limit, Plain};
use control::{Inputs, Law, NullProjector, Outputs, Params, ReferenceKind, TaskKind};
use fmu::{BaseType, Causality, ModelError, Role, SlotRange, TableBuilder, Values, VariableTable};
use robot_model::JointUnits;

/// "No limit" of `control::Params` (infinity) as an FMU value, from the runtime.
pub use fmu::{limit_to_fmu, NO_LIMIT};

/// Largest task and joint stiffness accepted by the table.
pub const MAX_STIFFNESS: f64 = 1e8;
/// Largest task and joint damping accepted by the table.
pub const MAX_DAMPING: f64 = 1e6;
/// Largest damping ratio accepted by the table.
pub const MAX_DAMPING_RATIO: f64 = 100.0;

/// `Option<f64>` lower bound of the non-negative parameters.
const NON_NEGATIVE: Option<f64> = Some(0.0);

/// The slot type of a row kind: arrays hold a [`SlotRange`], scalars one slot.
macro_rules! slot_type {
    (real_array) => {
        SlotRange
    };
    (boolean_array) => {
        SlotRange
    };
    (real_scalar) => {
        usize
    };
    (integer) => {
        usize
    };
    (boolean) => {
        usize
    };
}

/// One row of the [`TableBuilder`]: `kind(arguments)` is the builder method `kind`
/// without the variable name and the start value, which this macro inserts where the
/// method takes them.
macro_rules! table_row {
    ($builder:ident, $name:expr, $start:expr, real_array($role:expr, $description:expr, $($rest:expr),*)) => {
        $builder.real_array($name, $role, $description, &$start, $($rest),*)
    };
    ($builder:ident, $name:expr, $start:expr, real_scalar($role:expr, $description:expr, $unit:expr, $($rest:expr),*)) => {
        $builder.real_scalar($name, $role, $description, $unit, $start, $($rest),*)
    };
    ($builder:ident, $name:expr, $start:expr, integer($role:expr, $description:expr, $($rest:expr),*)) => {
        $builder.integer($name, $role, $description, $start, $($rest),*)
    };
    ($builder:ident, $name:expr, $start:expr, boolean_array($role:expr, $description:expr, $($rest:expr),*)) => {
        $builder.boolean_array($name, $role, $description, &$start, $($rest),*)
    };
    ($builder:ident, $name:expr, $start:expr, boolean($role:expr, $description:expr)) => {
        $builder.boolean($name, $role, $description, $start)
    };
}

/// The table, declared once, in three groups `inputs { … } params { … } outputs { … }`
/// (the fields of `control::Inputs`, `Params` and `Outputs`). Each row
/// `field: kind(arguments) as Codec;` is
/// - a field of [`ControllerVariables`] (its slot, `slot_type!(kind)`);
/// - one row of the [`TableBuilder`] (method `kind`, see `table_row!`) named
///   `stringify!(field)`, in row order (the value-reference order), whose start value is
///   `Codec::encode` of the field of `start_params()`, `Inputs::default()` or
///   `Outputs::default()`;
/// - one field of the struct literals and patterns of the generated `read_params`,
///   `write_params`, `read_inputs`, `write_inputs`, `read_outputs` and `write_outputs`,
///   mapped by the [`Codec`], so a field missing from a group does not compile.
macro_rules! variable_table {
    (
        inputs {
            $( $(#[$idoc:meta])* $ifield:ident: $ikind:ident($($iarg:expr),* $(,)?) as $icodec:ident; )*
        }
        params {
            $( $(#[$pdoc:meta])* $pfield:ident: $pkind:ident($($parg:expr),* $(,)?) as $pcodec:ident; )*
        }
        outputs {
            $( $(#[$odoc:meta])* $ofield:ident: $okind:ident($($oarg:expr),* $(,)?) as $ocodec:ident; )*
        }
    ) => {
        /// The table and where each variable lives in the storage (Real slots unless noted).
        #[derive(Debug)]
        pub struct ControllerVariables {
            /// The variable table.
            pub table: VariableTable,
            $( $(#[$idoc])* pub $ifield: slot_type!($ikind), )*
            $( $(#[$pdoc])* pub $pfield: slot_type!($pkind), )*
            $( $(#[$odoc])* pub $ofield: slot_type!($okind), )*
        }

        impl ControllerVariables {
            /// Builds the table: inputs, parameters, outputs, then the ModelStructure dependencies.
            pub fn new() -> Self {
                let params = start_params();
                let inputs = Inputs::<DOF>::default();
                let outputs = Outputs::<DOF>::default();
                let mut builder = TableBuilder::new();
                $( let $ifield = table_row!(builder, stringify!($ifield), <$icodec as Codec<_>>::encode(&inputs.$ifield), $ikind($($iarg),*)); )*
                $( let $pfield = table_row!(builder, stringify!($pfield), <$pcodec as Codec<_>>::encode(&params.$pfield), $pkind($($parg),*)); )*
                $( let $ofield = table_row!(builder, stringify!($ofield), <$ocodec as Codec<_>>::encode(&outputs.$ofield), $okind($($oarg),*)); )*
                let mut variables = ControllerVariables {
                    table: builder.table,
                    $( $ifield, )*
                    $( $pfield, )*
                    $( $ofield, )*
                };
                declare_dependencies(&mut variables);
                variables
            }
        }

        /// The controller parameters held in `values` (range checks are `Params::validate`'s);
        /// an integer that is no enumerated value is an invalid parameter naming its variable.
        pub fn read_params(v: &ControllerVariables, values: &Values) -> Result<Params<DOF>, ModelError> {
            Ok(Params {
                $( $pfield: read_field::<_, $pcodec>(values, v.$pfield, stringify!($pfield))?, )*
            })
        }

        /// Stores `params` into `values` (inverse of [`read_params`]).
        pub fn write_params(v: &ControllerVariables, values: &mut Values, params: &Params<DOF>) {
            let Params { $( $pfield, )* } = params;
            $( write_field::<_, $pcodec>(values, v.$pfield, $pfield); )*
        }

        /// The controller inputs held in `values`.
        pub fn read_inputs(v: &ControllerVariables, values: &Values) -> Inputs<DOF> {
            Inputs {
                $( $ifield: read_total::<_, $icodec>(values, v.$ifield), )*
            }
        }

        /// Stores `inputs` into `values` (inverse of [`read_inputs`]).
        pub fn write_inputs(v: &ControllerVariables, values: &mut Values, inputs: &Inputs<DOF>) {
            let Inputs { $( $ifield, )* } = inputs;
            $( write_field::<_, $icodec>(values, v.$ifield, $ifield); )*
        }

        /// The controller outputs held in `values` (inverse of [`write_outputs`]).
        pub fn read_outputs(v: &ControllerVariables, values: &Values) -> Outputs<DOF> {
            Outputs {
                $( $ofield: read_total::<_, $ocodec>(values, v.$ofield), )*
            }
        }

        /// Stores the controller outputs into `values`.
        pub fn write_outputs(v: &ControllerVariables, values: &mut Values, out: &Outputs<DOF>) {
            let Outputs { $( $ofield, )* } = out;
            $( write_field::<_, $ocodec>(values, v.$ofield, $ofield); )*
        }
    };
}

/// Units of joint `i`.
fn joint_units(i: usize) -> JointUnits {
    JOINT_TYPES[i].units()
}

/// Task axis names (x, y, z, rx, ry, rz) for descriptions.
const TASK_AXES: [&str; 6] = ["x", "y", "z", "rotation x", "rotation y", "rotation z"];

fn joint_suffix(i: usize) -> String {
    format!(", joint {}", JOINT_NAMES[i])
}

fn axis_suffix(i: usize) -> String {
    format!(", task axis {}", TASK_AXES[i])
}

/// Unit of a task-space vector element: `linear` for x, y, z and `angular` for rotations.
fn task_unit(i: usize, linear: &'static str, angular: &'static str) -> Option<&'static str> {
    Some(if i < 3 { linear } else { angular })
}

/// The FMU integer of a law (inverse of `Law::from_index`).
pub fn law_index(law: Law) -> i32 {
    match law {
        Law::JointPdGravity => 0,
        Law::JointComputedTorque => 1,
        Law::CartesianPdGravity => 2,
        Law::CartesianPdJointDamping => 3,
        Law::OperationalSpaceInverseDynamics => 4,
        Law::ResolvedAcceleration => 5,
    }
}

/// The FMU integer of a task (inverse of `TaskKind::from_index`).
pub fn task_index(task: TaskKind) -> i32 {
    match task {
        TaskKind::Pose => 0,
        TaskKind::Position => 1,
    }
}

/// The FMU integer of a reference source (inverse of `ReferenceKind::from_index`).
pub fn reference_index(reference: ReferenceKind) -> i32 {
    match reference {
        ReferenceKind::External => 0,
        ReferenceKind::MinimumJerk => 1,
        ReferenceKind::Circle => 2,
        ReferenceKind::FigureEight => 3,
    }
}

/// The FMU integer of a nullspace projector (inverse of `NullProjector::from_index`).
pub fn null_projector_index(projector: NullProjector) -> i32 {
    match projector {
        NullProjector::DynamicallyConsistent => 0,
        NullProjector::Kinematic => 1,
    }
}

/// The start parameters: defaults with τ_max from the URDF effort limits.
pub fn start_params() -> Params<DOF> {
    Params::with_effort_limits(&JOINT_LIMITS)
}

// The rows: inputs, structural parameters, tunable parameters, outputs (docs/fmu.md,
// "Controller variables").
variable_table! {
    inputs {
        /// Input joint positions.
        q: real_array(Role::Input, "Measured joint position", |i| (joint_suffix(i), Some(joint_units(i).position)), None, None) as Plain;
        /// Input joint velocities.
        dq: real_array(Role::Input, "Measured joint velocity", |i| (joint_suffix(i), Some(joint_units(i).velocity)), None, None) as Plain;
        /// Input desired position.
        p_d: real_array(Role::Input, "Desired tip position in the base frame (reference = 0)", |i| (axis_suffix(i), Some("m")), None, None) as Plain;
        /// Input desired orientation (w, x, y, z).
        quat_d: real_array(Role::Input, "Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)", |_| (String::new(), None), None, None) as Plain;
        /// Input desired twist (linear, angular).
        v_d: real_array(Role::Input, "Desired tip twist, feed-forward (reference = 0)", |i| (axis_suffix(i), task_unit(i, "m/s", "rad/s")), None, None) as Plain;
        /// Input desired acceleration (linear, angular).
        a_d: real_array(Role::Input, "Desired tip acceleration, feed-forward (reference = 0)", |i| (axis_suffix(i), task_unit(i, "m/s2", "rad/s2")), None, None) as Plain;
        /// Input posture target.
        q_null: real_array(Role::Input, "Posture target of the nullspace task (when use_q_null_input)", |i| (joint_suffix(i), Some(joint_units(i).position)), None, None) as Plain;
    }
    params {
        /// Integer slot of `law`.
        law: integer(Role::Structural, "Control law: 0 joint PD + g, 1 joint computed torque, 2 Cartesian PD + g, 3 Cartesian PD + g with joint damping, 4 operational-space inverse dynamics, 5 resolved acceleration", Some((0, 5))) as Enumerated;
        /// Integer slot of `task`.
        task: integer(Role::Structural, "Controlled task coordinates: 0 pose (6-D), 1 position (3-D)", Some((0, 1))) as Enumerated;
        /// Integer slot of `reference`.
        reference: integer(Role::Structural, "Reference source: 0 external inputs, 1 minimum-jerk to ref_p/ref_quat over ref_duration, 2 circle about ref_center, 3 figure-eight about ref_center", Some((0, 3))) as Enumerated;
        /// Boolean slots of `axis_mask[1..6]`.
        axis_mask: boolean_array(Role::Structural, "Task axis selected (on top of task)", axis_suffix) as Plain;
        /// Minimum-jerk target position.
        ref_p: real_array(Role::Structural, "Minimum-jerk target position (reference = 1)", |i| (axis_suffix(i), Some("m")), None, None) as Plain;
        /// Internal reference orientation.
        ref_quat: real_array(Role::Structural, "Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)", |_| (String::new(), None), None, None) as Plain;
        /// Minimum-jerk duration.
        ref_duration: real_scalar(Role::Structural, "Minimum-jerk duration (reference = 1)", Some("s"), NON_NEGATIVE, None) as Plain;
        /// Circle / figure-eight centre.
        ref_center: real_array(Role::Structural, "Circle / figure-eight centre (reference = 2, 3)", |i| (axis_suffix(i), Some("m")), None, None) as Plain;
        /// Circle radius / figure-eight half-width.
        ref_radius: real_scalar(Role::Structural, "Circle radius / figure-eight half-width (reference = 2, 3)", Some("m"), NON_NEGATIVE, None) as Plain;
        /// Circle / figure-eight frequency.
        ref_frequency: real_scalar(Role::Structural, "Circle / figure-eight frequency (reference = 2, 3)", Some("Hz"), NON_NEGATIVE, None) as Plain;
        /// Figure-eight orientation amplitude.
        ref_ori_amplitude: real_scalar(Role::Structural, "Figure-eight orientation oscillation amplitude about the tool z axis (reference = 3)", Some("rad"), None, None) as Plain;
        /// Task stiffness.
        kp: real_array(Role::Tunable, "Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3)", |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_STIFFNESS)) as Plain;
        /// Task damping.
        kd: real_array(Role::Tunable, "Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5)", |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING)) as Plain;
        /// Task damping ratio.
        zeta: real_array(Role::Tunable, "Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio", |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING_RATIO)) as Plain;
        /// Boolean slot of `use_damping_ratio`.
        use_damping_ratio: boolean(Role::Tunable, "K_D = 2 zeta sqrt(K_P) (true) or kd (false)") as Plain;
        /// Joint stiffness.
        kp_joint: real_array(Role::Tunable, "Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1)", |i| (joint_suffix(i), None), NON_NEGATIVE, Some(MAX_STIFFNESS)) as Plain;
        /// Joint damping.
        kd_joint: real_array(Role::Tunable, "Joint damping of the joint-space laws 0, 1 and of law 3", |i| (joint_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING)) as Plain;
        /// Posture stiffness.
        kp_null: real_scalar(Role::Tunable, "Posture stiffness of the nullspace task", None, NON_NEGATIVE, Some(MAX_STIFFNESS)) as Plain;
        /// Posture damping.
        kd_null: real_scalar(Role::Tunable, "Posture damping of the nullspace task", None, NON_NEGATIVE, Some(MAX_DAMPING)) as Plain;
        /// Integer slot of `null_projector`.
        null_projector: integer(Role::Tunable, "Nullspace projector: 0 dynamically consistent, 1 kinematic", Some((0, 1))) as Enumerated;
        /// Nullspace torque clamp.
        tau_null_max: real_scalar(Role::Tunable, "Largest component of the projected nullspace torque (1.7976931348623157e308: no clamp)", Some("N.m"), NON_NEGATIVE, None) as Limit;
        /// DLS threshold.
        dls_sigma_threshold: real_scalar(Role::Tunable, "Smallest singular value of the task Jacobian below which damped least squares damps", None, NON_NEGATIVE, None) as Limit;
        /// DLS maximum damping.
        dls_lambda_max: real_scalar(Role::Tunable, "Damped-least-squares damping at sigma_min = 0", None, NON_NEGATIVE, None) as Plain;
        /// Torque saturation.
        tau_max: real_array(Role::Tunable, "Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none)", |i| (joint_suffix(i), Some(joint_units(i).effort)), NON_NEGATIVE, None) as Limit;
        /// Torque-rate limit.
        tau_rate_max: real_array(Role::Tunable, "Torque-rate limit (1.7976931348623157e308: none)", |i| (joint_suffix(i), joint_units(i).effort_rate), NON_NEGATIVE, None) as Limit;
        /// Position error clip.
        err_clip_pos: real_scalar(Role::Tunable, "Largest position error fed to the law", Some("m"), NON_NEGATIVE, None) as Limit;
        /// Orientation error clip.
        err_clip_ori: real_scalar(Role::Tunable, "Largest orientation error fed to the law", Some("rad"), NON_NEGATIVE, None) as Limit;
        /// Boolean slot of `gravity_comp`.
        gravity_comp: boolean(Role::Tunable, "Add the gravity compensation g(q)") as Plain;
        /// Boolean slot of `coriolis_comp`.
        coriolis_comp: boolean(Role::Tunable, "Add the Coriolis/centrifugal compensation c(q, dq)") as Plain;
        /// Joint-limit repulsion stiffness.
        joint_limit_gain: real_scalar(Role::Tunable, "Stiffness of the repulsion near joint position limits (0: off)", Some("N.m/rad"), NON_NEGATIVE, Some(MAX_STIFFNESS)) as Plain;
        /// Joint-limit repulsion margin.
        joint_limit_margin: real_scalar(Role::Tunable, "Distance from a joint limit where the repulsion starts", Some("rad"), NON_NEGATIVE, None) as Plain;
        /// Boolean slot of `use_q_null_input`.
        use_q_null_input: boolean(Role::Tunable, "Posture target from the q_null inputs (true) or q at the first step (false)") as Plain;
    }
    outputs {
        /// Output joint torques.
        tau: real_array(Role::Output, "Joint torque command", |i| (joint_suffix(i), Some(joint_units(i).effort)), None, None) as Plain;
        /// Output tip position.
        p: real_array(Role::Output, "Measured tip position p(q) in the base frame", |i| (axis_suffix(i), Some("m")), None, None) as Plain;
        /// Output tip orientation.
        quat: real_array(Role::Output, "Measured tip orientation quaternion (w, x, y, z), w >= 0", |_| (String::new(), None), None, None) as Plain;
        /// Output reference position.
        p_ref: real_array(Role::Output, "Reference position used at this communication point", |i| (axis_suffix(i), Some("m")), None, None) as Plain;
        /// Output reference orientation.
        quat_ref: real_array(Role::Output, "Reference orientation (w, x, y, z) used at this communication point, w >= 0", |_| (String::new(), None), None, None) as Plain;
        /// Output position error.
        err_pos: real_scalar(Role::Output, "Position error |p_ref - p| before clipping", Some("m"), None, None) as Plain;
        /// Output orientation error.
        err_ori: real_scalar(Role::Output, "Rotation angle between reference and measured orientation, before clipping", Some("rad"), None, None) as Plain;
        /// Output smallest singular value.
        sigma_min: real_scalar(Role::Output, "Smallest singular value of the selected task Jacobian", None, None, None) as Plain;
        /// Boolean slot of the output `saturated`.
        saturated: boolean(Role::Output, "Torque saturation or the torque-rate limit was active") as Plain;
        /// Integer slot of the output `status`.
        status: integer(Role::Output, "0 ok; 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix not positive definite, 5 task inertia singular, 6 bad time step, 7 non-finite model term (tau then holds the last good torque)", None) as Plain;
    }
}

impl Default for ControllerVariables {
    fn default() -> Self {
        Self::new()
    }
}

/// ModelStructure: every output is direct feedthrough of the inputs it is computed from
/// (conservatively over all structural settings); during initialization the outputs
/// other than the measured pose also depend on every parameter.
fn declare_dependencies(s: &mut ControllerVariables) {
    let t = &mut s.table;
    let vrs = |t: &VariableTable, slots: SlotRange| t.value_references(BaseType::Real, slots);
    let q = vrs(t, s.q);
    let all_inputs: Vec<u32> = [s.q, s.dq, s.p_d, s.quat_d, s.v_d, s.a_d, s.q_null]
        .iter()
        .flat_map(|&slots| vrs(t, slots))
        .collect();
    let parameters = t.value_references_of(Causality::Parameter);
    let with_parameters = |inputs: &[u32]| -> Vec<u32> {
        inputs
            .iter()
            .chain(&parameters)
            .copied()
            .collect::<Vec<u32>>()
    };
    let q_and = |extra: SlotRange, t: &VariableTable| -> Vec<u32> {
        q.iter().copied().chain(vrs(t, extra)).collect()
    };
    // The measured pose is FK(q).
    t.set_dependencies(BaseType::Real, s.p, &q, &q);
    t.set_dependencies(BaseType::Real, s.quat, &q, &q);
    // The reference is the inputs (reference = 0) or starts at the pose of the first q.
    let p_ref_inputs = q_and(s.p_d, t);
    let quat_ref_inputs = q_and(s.quat_d, t);
    t.set_dependencies(
        BaseType::Real,
        s.p_ref,
        &p_ref_inputs,
        &with_parameters(&p_ref_inputs),
    );
    t.set_dependencies(
        BaseType::Real,
        s.quat_ref,
        &quat_ref_inputs,
        &with_parameters(&quat_ref_inputs),
    );
    t.set_dependencies(
        BaseType::Real,
        s.tau,
        &all_inputs,
        &with_parameters(&all_inputs),
    );
    let [err_pos, err_ori, sigma_min] = [s.err_pos, s.err_ori, s.sigma_min];
    let real_vr = |t: &VariableTable, slot: usize| {
        vrs(
            t,
            SlotRange {
                start: slot,
                len: 1,
            },
        )
    };
    for (slot, inputs) in [
        (err_pos, p_ref_inputs.clone()),
        (err_ori, quat_ref_inputs.clone()),
        (sigma_min, q.clone()),
    ] {
        for vr in real_vr(t, slot) {
            t.set_variable_dependencies(vr, &inputs, &with_parameters(&inputs));
        }
    }
    for (base_type, slot) in [
        (BaseType::Boolean, s.saturated),
        (BaseType::Integer, s.status),
    ] {
        for vr in t.value_references(
            base_type,
            SlotRange {
                start: slot,
                len: 1,
            },
        ) {
            t.set_variable_dependencies(vr, &all_inputs, &with_parameters(&all_inputs));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu::variable::VariableKind;

    /// `array` with every element moved by 1.5.
    fn shifted<const N: usize>(array: [f64; N]) -> [f64; N] {
        array.map(|x| x + 1.5)
    }

    /// Parameters differing from the start parameters in every element of every field.
    fn non_default_params() -> Params<DOF> {
        let s = start_params();
        let mut tau_max = shifted(s.tau_max);
        tau_max[0] = f64::INFINITY;
        Params {
            law: Law::ResolvedAcceleration,
            task: TaskKind::Position,
            axis_mask: s.axis_mask.map(|selected| !selected),
            reference: ReferenceKind::FigureEight,
            ref_p: shifted(s.ref_p),
            ref_quat: shifted(s.ref_quat),
            ref_duration: s.ref_duration + 1.5,
            ref_center: shifted(s.ref_center),
            ref_radius: s.ref_radius + 1.5,
            ref_frequency: s.ref_frequency + 1.5,
            ref_ori_amplitude: s.ref_ori_amplitude + 1.5,
            kp: shifted(s.kp),
            kd: shifted(s.kd),
            zeta: shifted(s.zeta),
            use_damping_ratio: !s.use_damping_ratio,
            kp_joint: shifted(s.kp_joint),
            kd_joint: shifted(s.kd_joint),
            kp_null: s.kp_null + 1.5,
            kd_null: s.kd_null + 1.5,
            null_projector: NullProjector::Kinematic,
            tau_null_max: f64::INFINITY,
            dls_sigma_threshold: s.dls_sigma_threshold + 1.5,
            dls_lambda_max: s.dls_lambda_max + 1.5,
            tau_max,
            tau_rate_max: [2.5e3; DOF],
            err_clip_pos: f64::INFINITY,
            err_clip_ori: s.err_clip_ori + 1.5,
            gravity_comp: !s.gravity_comp,
            coriolis_comp: !s.coriolis_comp,
            joint_limit_gain: s.joint_limit_gain + 1.5,
            joint_limit_margin: s.joint_limit_margin + 1.5,
            use_q_null_input: !s.use_q_null_input,
        }
    }

    /// Inputs differing from the defaults in every element.
    fn non_default_inputs() -> Inputs<DOF> {
        let d = Inputs::<DOF>::default();
        Inputs {
            q: shifted(d.q),
            dq: shifted(d.dq),
            p_d: shifted(d.p_d),
            quat_d: shifted(d.quat_d),
            v_d: shifted(d.v_d),
            a_d: shifted(d.a_d),
            q_null: shifted(d.q_null),
        }
    }

    /// Outputs differing from the defaults in every element.
    fn non_default_outputs() -> Outputs<DOF> {
        let d = Outputs::<DOF>::default();
        Outputs {
            tau: shifted(d.tau),
            p: shifted(d.p),
            quat: shifted(d.quat),
            p_ref: shifted(d.p_ref),
            quat_ref: shifted(d.quat_ref),
            err_pos: d.err_pos + 1.5,
            err_ori: d.err_ori + 1.5,
            sigma_min: d.sigma_min + 1.5,
            saturated: !d.saturated,
            status: d.status + 3,
        }
    }

    /// The names of the variables of `causality` whose stored value equals their start value.
    fn unchanged(table: &VariableTable, values: &Values, causality: Causality) -> Vec<String> {
        table
            .variables()
            .iter()
            .filter(|v| v.causality == causality)
            .filter(|v| match v.kind {
                VariableKind::Real { start, .. } => values.real[v.slot] == start,
                VariableKind::Integer { start, .. } => values.integer[v.slot] == start,
                VariableKind::Boolean { start } => values.boolean[v.slot] == start,
            })
            .map(|v| v.name.clone())
            .collect()
    }

    #[test]
    fn every_field_round_trips_through_the_table() {
        let v = ControllerVariables::new();
        let mut values = v.table.start_values();
        let (params, inputs, outputs) = (
            non_default_params(),
            non_default_inputs(),
            non_default_outputs(),
        );
        write_params(&v, &mut values, &params);
        write_inputs(&v, &mut values, &inputs);
        write_outputs(&v, &mut values, &outputs);
        // Every variable was written (each field differs from the start in every element).
        for causality in [Causality::Parameter, Causality::Input, Causality::Output] {
            assert_eq!(
                unchanged(&v.table, &values, causality),
                Vec::<String>::new()
            );
        }
        assert_eq!(read_params(&v, &values), Ok(params));
        assert_eq!(read_inputs(&v, &values), inputs);
        assert_eq!(read_outputs(&v, &values), outputs);
    }

    #[test]
    fn limits_are_stored_as_no_limit() {
        let v = ControllerVariables::new();
        let mut values = v.table.start_values();
        write_params(&v, &mut values, &non_default_params());
        let stored = |name: &str| {
            let (_, variable) = v.table.by_name(name).expect("a variable of the table");
            values.real[variable.slot]
        };
        assert_eq!(stored("tau_max[1]"), NO_LIMIT);
        assert_eq!(stored("tau_null_max"), NO_LIMIT);
        assert_eq!(stored("err_clip_pos"), NO_LIMIT);
        assert_eq!(stored("tau_rate_max[1]"), 2.5e3);
    }

    #[test]
    fn an_integer_that_is_no_enumerated_value_names_its_variable() {
        let v = ControllerVariables::new();
        for (name, slot, value) in [
            ("law", v.law, 6),
            ("task", v.task, -1),
            ("reference", v.reference, 4),
            ("null_projector", v.null_projector, 2),
        ] {
            let mut values = v.table.start_values();
            values.integer[slot] = value;
            assert_eq!(
                read_params(&v, &values),
                Err(ModelError::InvalidParameter {
                    name: name.to_owned(),
                    reason: format!("{value} is not one of the enumerated values"),
                })
            );
        }
    }
}
