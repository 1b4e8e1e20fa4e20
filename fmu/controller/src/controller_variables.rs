//! The controller FMU's variable table (docs/architecture.md, "FMU variables: Controller"),
//! one row per element of `control::Inputs`, `control::Params` and `control::Outputs`.
//! Start values come from `Params::with_effort_limits(JOINT_LIMITS)`, `Inputs::default()`
//! and `Outputs::default()`, so the binary and modelDescription.xml share them.

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use control::{Inputs, Law, NullProjector, Outputs, Params, ReferenceKind, TaskKind};
use fmu::{BaseType, Causality, Role, SlotRange, TableBuilder, VariableTable};
use robot_model::JointUnits;

/// The value standing for "no limit" (`f64::INFINITY` in `control::Params`): FMI start,
/// min and max values must be finite, so the FMU publishes the largest finite double.
pub const NO_LIMIT: f64 = f64::MAX;

/// A limit of `control::Params` as an FMU value: infinity becomes [`NO_LIMIT`].
pub fn limit_to_fmu(value: f64) -> f64 {
    if value == f64::INFINITY {
        NO_LIMIT
    } else {
        value
    }
}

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

/// The table, declared once: each row `field: kind(arguments);` is a field of
/// [`ControllerVariables`] (its slot, `slot_type!(kind)`) and one row of
/// [`fmu::table_rows!`]: the [`TableBuilder`] method `kind` with the variable name
/// `stringify!(field)` and the arguments, in row order (the value-reference order). Start values come from the
/// identifiers bound by `with (params, inputs, outputs)`: `start_params()`,
/// `Inputs::default()` and `Outputs::default()`.
macro_rules! variable_table {
    (
        with ($params:ident, $inputs:ident, $outputs:ident);
        $( $(#[$doc:meta])* $field:ident: $kind:ident($($arg:expr),* $(,)?); )*
    ) => {
        /// The table and where each variable lives in the storage (Real slots unless noted).
        #[derive(Debug)]
        pub struct ControllerVariables {
            /// The variable table.
            pub table: VariableTable,
            $( $(#[$doc])* pub $field: slot_type!($kind), )*
        }

        impl ControllerVariables {
            /// Builds the table: inputs, parameters, outputs, then the ModelStructure dependencies.
            pub fn new() -> Self {
                let $params = start_params();
                let $inputs = Inputs::<DOF>::default();
                let $outputs = Outputs::<DOF>::default();
                let mut builder = TableBuilder::new();
                fmu::table_rows! { builder; $( $field: $kind($($arg),*); )* }
                let mut variables = ControllerVariables {
                    table: builder.table,
                    $( $field, )*
                };
                declare_dependencies(&mut variables);
                variables
            }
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
    with (params, inputs, outputs);
    /// Input joint positions.
    q: real_array(Role::Input, "Measured joint position", &inputs.q, |i| (joint_suffix(i), Some(joint_units(i).position)), None, None);
    /// Input joint velocities.
    dq: real_array(Role::Input, "Measured joint velocity", &inputs.dq, |i| (joint_suffix(i), Some(joint_units(i).velocity)), None, None);
    /// Input desired position.
    p_d: real_array(Role::Input, "Desired tip position in the base frame (reference = 0)", &inputs.p_d, |i| (axis_suffix(i), Some("m")), None, None);
    /// Input desired orientation (w, x, y, z).
    quat_d: real_array(Role::Input, "Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)", &inputs.quat_d, |_| (String::new(), None), None, None);
    /// Input desired twist (linear, angular).
    v_d: real_array(Role::Input, "Desired tip twist, feed-forward (reference = 0)", &inputs.v_d, |i| (axis_suffix(i), task_unit(i, "m/s", "rad/s")), None, None);
    /// Input desired acceleration (linear, angular).
    a_d: real_array(Role::Input, "Desired tip acceleration, feed-forward (reference = 0)", &inputs.a_d, |i| (axis_suffix(i), task_unit(i, "m/s2", "rad/s2")), None, None);
    /// Input posture target.
    q_null: real_array(Role::Input, "Posture target of the nullspace task (when use_q_null_input)", &inputs.q_null, |i| (joint_suffix(i), Some(joint_units(i).position)), None, None);
    /// Integer slot of `law`.
    law: integer(Role::Structural, "Control law: 0 joint PD + g, 1 joint computed torque, 2 Cartesian PD + g, 3 Cartesian PD + g with joint damping, 4 operational-space inverse dynamics, 5 resolved acceleration", law_index(params.law), Some((0, 5)));
    /// Integer slot of `task`.
    task: integer(Role::Structural, "Controlled task coordinates: 0 pose (6-D), 1 position (3-D)", task_index(params.task), Some((0, 1)));
    /// Integer slot of `reference`.
    reference: integer(Role::Structural, "Reference source: 0 external inputs, 1 minimum-jerk to ref_p/ref_quat over ref_duration, 2 circle about ref_center, 3 figure-eight about ref_center", reference_index(params.reference), Some((0, 3)));
    /// Boolean slots of `axis_mask[1..6]`.
    axis_mask: boolean_array(Role::Structural, "Task axis selected (on top of task)", &params.axis_mask, axis_suffix);
    /// Minimum-jerk target position.
    ref_p: real_array(Role::Structural, "Minimum-jerk target position (reference = 1)", &params.ref_p, |i| (axis_suffix(i), Some("m")), None, None);
    /// Internal reference orientation.
    ref_quat: real_array(Role::Structural, "Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)", &params.ref_quat, |_| (String::new(), None), None, None);
    /// Minimum-jerk duration.
    ref_duration: real_scalar(Role::Structural, "Minimum-jerk duration (reference = 1)", Some("s"), params.ref_duration, NON_NEGATIVE, None);
    /// Circle / figure-eight centre.
    ref_center: real_array(Role::Structural, "Circle / figure-eight centre (reference = 2, 3)", &params.ref_center, |i| (axis_suffix(i), Some("m")), None, None);
    /// Circle radius / figure-eight half-width.
    ref_radius: real_scalar(Role::Structural, "Circle radius / figure-eight half-width (reference = 2, 3)", Some("m"), params.ref_radius, NON_NEGATIVE, None);
    /// Circle / figure-eight frequency.
    ref_frequency: real_scalar(Role::Structural, "Circle / figure-eight frequency (reference = 2, 3)", Some("Hz"), params.ref_frequency, NON_NEGATIVE, None);
    /// Figure-eight orientation amplitude.
    ref_ori_amplitude: real_scalar(Role::Structural, "Figure-eight orientation oscillation amplitude about the tool z axis (reference = 3)", Some("rad"), params.ref_ori_amplitude, None, None);
    /// Task stiffness.
    kp: real_array(Role::Tunable, "Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3)", &params.kp, |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_STIFFNESS));
    /// Task damping.
    kd: real_array(Role::Tunable, "Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5)", &params.kd, |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING));
    /// Task damping ratio.
    zeta: real_array(Role::Tunable, "Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio", &params.zeta, |i| (axis_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING_RATIO));
    /// Boolean slot of `use_damping_ratio`.
    use_damping_ratio: boolean(Role::Tunable, "K_D = 2 zeta sqrt(K_P) (true) or kd (false)", params.use_damping_ratio);
    /// Joint stiffness.
    kp_joint: real_array(Role::Tunable, "Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1)", &params.kp_joint, |i| (joint_suffix(i), None), NON_NEGATIVE, Some(MAX_STIFFNESS));
    /// Joint damping.
    kd_joint: real_array(Role::Tunable, "Joint damping of the joint-space laws 0, 1 and of law 3", &params.kd_joint, |i| (joint_suffix(i), None), NON_NEGATIVE, Some(MAX_DAMPING));
    /// Posture stiffness.
    kp_null: real_scalar(Role::Tunable, "Posture stiffness of the nullspace task", None, params.kp_null, NON_NEGATIVE, Some(MAX_STIFFNESS));
    /// Posture damping.
    kd_null: real_scalar(Role::Tunable, "Posture damping of the nullspace task", None, params.kd_null, NON_NEGATIVE, Some(MAX_DAMPING));
    /// Integer slot of `null_projector`.
    null_projector: integer(Role::Tunable, "Nullspace projector: 0 dynamically consistent, 1 kinematic", null_projector_index(params.null_projector), Some((0, 1)));
    /// Nullspace torque clamp.
    tau_null_max: real_scalar(Role::Tunable, "Largest component of the projected nullspace torque (1.7976931348623157e308: no clamp)", Some("N.m"), limit_to_fmu(params.tau_null_max), NON_NEGATIVE, None);
    /// DLS threshold.
    dls_sigma_threshold: real_scalar(Role::Tunable, "Smallest singular value of the task Jacobian below which damped least squares damps", None, limit_to_fmu(params.dls_sigma_threshold), NON_NEGATIVE, None);
    /// DLS maximum damping.
    dls_lambda_max: real_scalar(Role::Tunable, "Damped-least-squares damping at sigma_min = 0", None, params.dls_lambda_max, NON_NEGATIVE, None);
    /// Torque saturation.
    tau_max: real_array(Role::Tunable, "Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none)", &params.tau_max.map(limit_to_fmu), |i| (joint_suffix(i), Some(joint_units(i).effort)), NON_NEGATIVE, None);
    /// Torque-rate limit.
    tau_rate_max: real_array(Role::Tunable, "Torque-rate limit (1.7976931348623157e308: none)", &params.tau_rate_max.map(limit_to_fmu), |i| (joint_suffix(i), joint_units(i).effort_rate), NON_NEGATIVE, None);
    /// Position error clip.
    err_clip_pos: real_scalar(Role::Tunable, "Largest position error fed to the law", Some("m"), limit_to_fmu(params.err_clip_pos), NON_NEGATIVE, None);
    /// Orientation error clip.
    err_clip_ori: real_scalar(Role::Tunable, "Largest orientation error fed to the law", Some("rad"), limit_to_fmu(params.err_clip_ori), NON_NEGATIVE, None);
    /// Boolean slot of `gravity_comp`.
    gravity_comp: boolean(Role::Tunable, "Add the gravity compensation g(q)", params.gravity_comp);
    /// Boolean slot of `coriolis_comp`.
    coriolis_comp: boolean(Role::Tunable, "Add the Coriolis/centrifugal compensation c(q, dq)", params.coriolis_comp);
    /// Joint-limit repulsion stiffness.
    joint_limit_gain: real_scalar(Role::Tunable, "Stiffness of the repulsion near joint position limits (0: off)", Some("N.m/rad"), params.joint_limit_gain, NON_NEGATIVE, Some(MAX_STIFFNESS));
    /// Joint-limit repulsion margin.
    joint_limit_margin: real_scalar(Role::Tunable, "Distance from a joint limit where the repulsion starts", Some("rad"), params.joint_limit_margin, NON_NEGATIVE, None);
    /// Boolean slot of `use_q_null_input`.
    use_q_null_input: boolean(Role::Tunable, "Posture target from the q_null inputs (true) or q at the first step (false)", params.use_q_null_input);
    /// Output joint torques.
    tau: real_array(Role::Output, "Joint torque command", &outputs.tau, |i| (joint_suffix(i), Some(joint_units(i).effort)), None, None);
    /// Output tip position.
    p: real_array(Role::Output, "Measured tip position p(q) in the base frame", &outputs.p, |i| (axis_suffix(i), Some("m")), None, None);
    /// Output tip orientation.
    quat: real_array(Role::Output, "Measured tip orientation quaternion (w, x, y, z), w >= 0", &outputs.quat, |_| (String::new(), None), None, None);
    /// Output reference position.
    p_ref: real_array(Role::Output, "Reference position used at this communication point", &outputs.p_ref, |i| (axis_suffix(i), Some("m")), None, None);
    /// Output reference orientation.
    quat_ref: real_array(Role::Output, "Reference orientation (w, x, y, z) used at this communication point, w >= 0", &outputs.quat_ref, |_| (String::new(), None), None, None);
    /// Output position error.
    err_pos: real_scalar(Role::Output, "Position error |p_ref - p| before clipping", Some("m"), outputs.err_pos, None, None);
    /// Output orientation error.
    err_ori: real_scalar(Role::Output, "Rotation angle between reference and measured orientation, before clipping", Some("rad"), outputs.err_ori, None, None);
    /// Output smallest singular value.
    sigma_min: real_scalar(Role::Output, "Smallest singular value of the selected task Jacobian", None, outputs.sigma_min, None, None);
    /// Boolean slot of the output `saturated`.
    saturated: boolean(Role::Output, "Torque saturation or the torque-rate limit was active", outputs.saturated);
    /// Integer slot of the output `status`.
    status: integer(Role::Output, "0 ok; 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix not positive definite, 5 task inertia singular, 6 bad time step, 7 non-finite model term (tau then holds the last good torque)", outputs.status, None);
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
