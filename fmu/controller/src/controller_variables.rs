//! The controller FMU's variable table (docs/architecture.md, "FMU variables: Controller"),
//! one row per element of `control::Inputs`, `control::Params` and `control::Outputs`.
//! Start values come from `Params::with_effort_limits(JOINT_LIMITS)`, `Inputs::default()`
//! and `Outputs::default()`, so the binary and modelDescription.xml share them.

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use control::{Inputs, Law, NullProjector, Outputs, Params, ReferenceKind, TaskKind};
use fmu::{Attributes, BaseType, Causality, Initial, SlotRange, Variability, VariableTable};
use robot_model::JointType;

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

/// The table and where each variable lives in the storage (Real slots unless noted).
#[derive(Debug)]
pub struct ControllerVariables {
    /// The variable table.
    pub table: VariableTable,
    /// Input joint positions.
    pub q: SlotRange,
    /// Input joint velocities.
    pub dq: SlotRange,
    /// Input desired position.
    pub p_d: SlotRange,
    /// Input desired orientation (w, x, y, z).
    pub quat_d: SlotRange,
    /// Input desired twist (linear, angular).
    pub v_d: SlotRange,
    /// Input desired acceleration (linear, angular).
    pub a_d: SlotRange,
    /// Input posture target.
    pub q_null: SlotRange,
    /// Integer slot of `law`.
    pub law: usize,
    /// Integer slot of `task`.
    pub task: usize,
    /// Integer slot of `reference`.
    pub reference: usize,
    /// Boolean slots of `axis_mask[1..6]`.
    pub axis_mask: SlotRange,
    /// Minimum-jerk target position.
    pub ref_p: SlotRange,
    /// Internal reference orientation.
    pub ref_quat: SlotRange,
    /// Minimum-jerk duration.
    pub ref_duration: usize,
    /// Circle / figure-eight centre.
    pub ref_center: SlotRange,
    /// Circle radius / figure-eight half-width.
    pub ref_radius: usize,
    /// Circle / figure-eight frequency.
    pub ref_frequency: usize,
    /// Figure-eight orientation amplitude.
    pub ref_ori_amplitude: usize,
    /// Task stiffness.
    pub kp: SlotRange,
    /// Task damping.
    pub kd: SlotRange,
    /// Task damping ratio.
    pub zeta: SlotRange,
    /// Boolean slot of `use_damping_ratio`.
    pub use_damping_ratio: usize,
    /// Joint stiffness.
    pub kp_joint: SlotRange,
    /// Joint damping.
    pub kd_joint: SlotRange,
    /// Posture stiffness.
    pub kp_null: usize,
    /// Posture damping.
    pub kd_null: usize,
    /// Integer slot of `null_projector`.
    pub null_projector: usize,
    /// Nullspace torque clamp.
    pub tau_null_max: usize,
    /// DLS threshold.
    pub dls_sigma_threshold: usize,
    /// DLS maximum damping.
    pub dls_lambda_max: usize,
    /// Torque saturation.
    pub tau_max: SlotRange,
    /// Torque-rate limit.
    pub tau_rate_max: SlotRange,
    /// Position error clip.
    pub err_clip_pos: usize,
    /// Orientation error clip.
    pub err_clip_ori: usize,
    /// Boolean slot of `gravity_comp`.
    pub gravity_comp: usize,
    /// Boolean slot of `coriolis_comp`.
    pub coriolis_comp: usize,
    /// Joint-limit repulsion stiffness.
    pub joint_limit_gain: usize,
    /// Joint-limit repulsion margin.
    pub joint_limit_margin: usize,
    /// Boolean slot of `use_q_null_input`.
    pub use_q_null_input: usize,
    /// Output joint torques.
    pub tau: SlotRange,
    /// Output tip position.
    pub p: SlotRange,
    /// Output tip orientation.
    pub quat: SlotRange,
    /// Output reference position.
    pub p_ref: SlotRange,
    /// Output reference orientation.
    pub quat_ref: SlotRange,
    /// Output position error.
    pub err_pos: usize,
    /// Output orientation error.
    pub err_ori: usize,
    /// Output smallest singular value.
    pub sigma_min: usize,
    /// Boolean slot of the output `saturated`.
    pub saturated: usize,
    /// Integer slot of the output `status`.
    pub status: usize,
}

/// Units of joint `i`: (position, velocity, acceleration, effort, effort rate, damping).
fn joint_units(i: usize) -> [Option<&'static str>; 6] {
    match JOINT_TYPES[i] {
        JointType::Revolute => [
            Some("rad"),
            Some("rad/s"),
            Some("rad/s2"),
            Some("N.m"),
            Some("N.m/s"),
            Some("N.m.s/rad"),
        ],
        JointType::Prismatic => [
            Some("m"),
            Some("m/s"),
            Some("m/s2"),
            Some("N"),
            None,
            Some("N.s/m"),
        ],
    }
}

const POSITION: usize = 0;
const VELOCITY: usize = 1;
const EFFORT: usize = 3;
const EFFORT_RATE: usize = 4;

/// Task axis names (x, y, z, rx, ry, rz) for descriptions.
const TASK_AXES: [&str; 6] = ["x", "y", "z", "rotation x", "rotation y", "rotation z"];

/// Builds the table row by row, keeping each row's first slot.
struct TableBuilder {
    table: VariableTable,
}

/// Causality, variability and (for parameters) `initial="exact"` of one row kind.
#[derive(Clone, Copy)]
enum Role {
    Input,
    Structural,
    Tunable,
    Output,
}

impl Role {
    fn causality(self) -> Causality {
        match self {
            Role::Input => Causality::Input,
            Role::Structural | Role::Tunable => Causality::Parameter,
            Role::Output => Causality::Output,
        }
    }
    fn variability(self, base_type: BaseType) -> Variability {
        match self {
            Role::Input => Variability::Continuous,
            Role::Structural => Variability::Fixed,
            Role::Tunable => Variability::Tunable,
            Role::Output if base_type == BaseType::Real => Variability::Continuous,
            Role::Output => Variability::Discrete,
        }
    }
    fn initial(self) -> Option<Initial> {
        match self {
            Role::Input => None,
            Role::Structural | Role::Tunable => Some(Initial::Exact),
            Role::Output => Some(Initial::Calculated),
        }
    }
}

/// Name, description, unit and range of one Real row.
struct RealRow {
    name: String,
    description: String,
    unit: Option<&'static str>,
    min: Option<f64>,
    max: Option<f64>,
    start: f64,
    role: Role,
}

impl TableBuilder {
    fn real(&mut self, row: RealRow) -> usize {
        let attributes = Attributes {
            description: row.description,
            unit: row.unit,
            min: row.min,
            max: row.max,
            initial: row.role.initial(),
        };
        self.table.add_real(
            &row.name,
            row.role.causality(),
            row.role.variability(BaseType::Real),
            row.start,
            &attributes,
        )
    }

    /// `name[1..=starts.len()]` with per-element description suffix and unit.
    #[allow(clippy::too_many_arguments)]
    fn real_array(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        starts: &[f64],
        element: impl Fn(usize) -> (String, Option<&'static str>),
        min: Option<f64>,
        max: Option<f64>,
    ) -> SlotRange {
        let first = self.table.slot_counts().0;
        for (i, &start) in starts.iter().enumerate() {
            let (suffix, unit) = element(i);
            self.real(RealRow {
                name: format!("{name}[{}]", i + 1),
                description: format!("{description}{suffix}"),
                unit,
                min,
                max,
                start,
                role,
            });
        }
        SlotRange {
            start: first,
            len: starts.len(),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn real_scalar(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        unit: Option<&'static str>,
        start: f64,
        min: Option<f64>,
        max: Option<f64>,
    ) -> usize {
        self.real(RealRow {
            name: name.to_owned(),
            description: description.to_owned(),
            unit,
            min,
            max,
            start,
            role,
        })
    }

    fn integer(
        &mut self,
        name: &str,
        role: Role,
        description: &str,
        start: i32,
        range: Option<(i32, i32)>,
    ) -> usize {
        self.table.add_integer(
            name,
            role.causality(),
            role.variability(BaseType::Integer),
            start,
            range,
            &Attributes {
                description: description.to_owned(),
                initial: role.initial(),
                ..Attributes::default()
            },
        )
    }

    fn boolean(&mut self, name: &str, role: Role, description: &str, start: bool) -> usize {
        self.table.add_boolean(
            name,
            role.causality(),
            role.variability(BaseType::Boolean),
            start,
            &Attributes {
                description: description.to_owned(),
                initial: role.initial(),
                ..Attributes::default()
            },
        )
    }
}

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

impl ControllerVariables {
    /// Builds the table: inputs, parameters, outputs, then the ModelStructure dependencies.
    pub fn new() -> Self {
        let params = start_params();
        let inputs = Inputs::<DOF>::default();
        let outputs = Outputs::<DOF>::default();
        let mut b = TableBuilder {
            table: VariableTable::new(),
        };
        let non_negative = Some(0.0);

        // Inputs.
        let q = b.real_array(
            "q",
            Role::Input,
            "Measured joint position",
            &inputs.q,
            |i| (joint_suffix(i), joint_units(i)[POSITION]),
            None,
            None,
        );
        let dq = b.real_array(
            "dq",
            Role::Input,
            "Measured joint velocity",
            &inputs.dq,
            |i| (joint_suffix(i), joint_units(i)[VELOCITY]),
            None,
            None,
        );
        let p_d = b.real_array(
            "p_d",
            Role::Input,
            "Desired tip position in the base frame (reference = 0)",
            &inputs.p_d,
            |i| (axis_suffix(i), Some("m")),
            None,
            None,
        );
        let quat_d = b.real_array(
            "quat_d",
            Role::Input,
            "Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)",
            &inputs.quat_d,
            |_| (String::new(), None),
            None,
            None,
        );
        let v_d = b.real_array(
            "v_d",
            Role::Input,
            "Desired tip twist, feed-forward (reference = 0)",
            &inputs.v_d,
            |i| (axis_suffix(i), task_unit(i, "m/s", "rad/s")),
            None,
            None,
        );
        let a_d = b.real_array(
            "a_d",
            Role::Input,
            "Desired tip acceleration, feed-forward (reference = 0)",
            &inputs.a_d,
            |i| (axis_suffix(i), task_unit(i, "m/s2", "rad/s2")),
            None,
            None,
        );
        let q_null = b.real_array(
            "q_null",
            Role::Input,
            "Posture target of the nullspace task (when use_q_null_input)",
            &inputs.q_null,
            |i| (joint_suffix(i), joint_units(i)[POSITION]),
            None,
            None,
        );

        // Structural parameters.
        let law = b.integer(
            "law",
            Role::Structural,
            "Control law: 0 joint PD + g, 1 joint computed torque, 2 Cartesian PD + g, \
             3 Cartesian PD + g with joint damping, 4 operational-space inverse dynamics, \
             5 resolved acceleration",
            law_index(params.law),
            Some((0, 5)),
        );
        let task = b.integer(
            "task",
            Role::Structural,
            "Controlled task coordinates: 0 pose (6-D), 1 position (3-D)",
            task_index(params.task),
            Some((0, 1)),
        );
        let reference = b.integer(
            "reference",
            Role::Structural,
            "Reference source: 0 external inputs, 1 minimum-jerk to ref_p/ref_quat over \
             ref_duration, 2 circle about ref_center, 3 figure-eight about ref_center",
            reference_index(params.reference),
            Some((0, 3)),
        );
        let first_mask = b.table.slot_counts().2;
        for (i, &start) in params.axis_mask.iter().enumerate() {
            b.boolean(
                &format!("axis_mask[{}]", i + 1),
                Role::Structural,
                &format!("Task axis selected (on top of task){}", axis_suffix(i)),
                start,
            );
        }
        let axis_mask = SlotRange {
            start: first_mask,
            len: 6,
        };
        let ref_p = b.real_array(
            "ref_p",
            Role::Structural,
            "Minimum-jerk target position (reference = 1)",
            &params.ref_p,
            |i| (axis_suffix(i), Some("m")),
            None,
            None,
        );
        let ref_quat = b.real_array(
            "ref_quat",
            Role::Structural,
            "Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)",
            &params.ref_quat,
            |_| (String::new(), None),
            None,
            None,
        );
        let ref_duration = b.real_scalar(
            "ref_duration",
            Role::Structural,
            "Minimum-jerk duration (reference = 1)",
            Some("s"),
            params.ref_duration,
            non_negative,
            None,
        );
        let ref_center = b.real_array(
            "ref_center",
            Role::Structural,
            "Circle / figure-eight centre (reference = 2, 3)",
            &params.ref_center,
            |i| (axis_suffix(i), Some("m")),
            None,
            None,
        );
        let ref_radius = b.real_scalar(
            "ref_radius",
            Role::Structural,
            "Circle radius / figure-eight half-width (reference = 2, 3)",
            Some("m"),
            params.ref_radius,
            non_negative,
            None,
        );
        let ref_frequency = b.real_scalar(
            "ref_frequency",
            Role::Structural,
            "Circle / figure-eight frequency (reference = 2, 3)",
            Some("Hz"),
            params.ref_frequency,
            non_negative,
            None,
        );
        let ref_ori_amplitude = b.real_scalar(
            "ref_ori_amplitude",
            Role::Structural,
            "Figure-eight orientation oscillation amplitude about the tool z axis (reference = 3)",
            Some("rad"),
            params.ref_ori_amplitude,
            None,
            None,
        );

        // Tunable parameters.
        let kp = b.real_array(
            "kp",
            Role::Tunable,
            "Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3)",
            &params.kp,
            |i| (axis_suffix(i), None),
            non_negative,
            Some(MAX_STIFFNESS),
        );
        let kd = b.real_array(
            "kd",
            Role::Tunable,
            "Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5)",
            &params.kd,
            |i| (axis_suffix(i), None),
            non_negative,
            Some(MAX_DAMPING),
        );
        let zeta = b.real_array(
            "zeta",
            Role::Tunable,
            "Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio",
            &params.zeta,
            |i| (axis_suffix(i), None),
            non_negative,
            Some(MAX_DAMPING_RATIO),
        );
        let use_damping_ratio = b.boolean(
            "use_damping_ratio",
            Role::Tunable,
            "K_D = 2 zeta sqrt(K_P) (true) or kd (false)",
            params.use_damping_ratio,
        );
        let kp_joint = b.real_array(
            "kp_joint",
            Role::Tunable,
            "Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1)",
            &params.kp_joint,
            |i| (joint_suffix(i), None),
            non_negative,
            Some(MAX_STIFFNESS),
        );
        let kd_joint = b.real_array(
            "kd_joint",
            Role::Tunable,
            "Joint damping of the joint-space laws 0, 1 and of law 3",
            &params.kd_joint,
            |i| (joint_suffix(i), None),
            non_negative,
            Some(MAX_DAMPING),
        );
        let kp_null = b.real_scalar(
            "kp_null",
            Role::Tunable,
            "Posture stiffness of the nullspace task",
            None,
            params.kp_null,
            non_negative,
            Some(MAX_STIFFNESS),
        );
        let kd_null = b.real_scalar(
            "kd_null",
            Role::Tunable,
            "Posture damping of the nullspace task",
            None,
            params.kd_null,
            non_negative,
            Some(MAX_DAMPING),
        );
        let null_projector = b.integer(
            "null_projector",
            Role::Tunable,
            "Nullspace projector: 0 dynamically consistent, 1 kinematic",
            null_projector_index(params.null_projector),
            Some((0, 1)),
        );
        let tau_null_max = b.real_scalar(
            "tau_null_max",
            Role::Tunable,
            "Largest component of the projected nullspace torque (1.7976931348623157e308: no clamp)",
            Some("N.m"),
            limit_to_fmu(params.tau_null_max),
            non_negative,
            None,
        );
        let dls_sigma_threshold = b.real_scalar(
            "dls_sigma_threshold",
            Role::Tunable,
            "Smallest singular value of the task Jacobian below which damped least squares damps",
            None,
            limit_to_fmu(params.dls_sigma_threshold),
            non_negative,
            None,
        );
        let dls_lambda_max = b.real_scalar(
            "dls_lambda_max",
            Role::Tunable,
            "Damped-least-squares damping at sigma_min = 0",
            None,
            params.dls_lambda_max,
            non_negative,
            None,
        );
        let tau_max = b.real_array(
            "tau_max",
            Role::Tunable,
            "Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none)",
            &params.tau_max.map(limit_to_fmu),
            |i| (joint_suffix(i), joint_units(i)[EFFORT]),
            non_negative,
            None,
        );
        let tau_rate_max = b.real_array(
            "tau_rate_max",
            Role::Tunable,
            "Torque-rate limit (1.7976931348623157e308: none)",
            &params.tau_rate_max.map(limit_to_fmu),
            |i| (joint_suffix(i), joint_units(i)[EFFORT_RATE]),
            non_negative,
            None,
        );
        let err_clip_pos = b.real_scalar(
            "err_clip_pos",
            Role::Tunable,
            "Largest position error fed to the law",
            Some("m"),
            limit_to_fmu(params.err_clip_pos),
            non_negative,
            None,
        );
        let err_clip_ori = b.real_scalar(
            "err_clip_ori",
            Role::Tunable,
            "Largest orientation error fed to the law",
            Some("rad"),
            limit_to_fmu(params.err_clip_ori),
            non_negative,
            None,
        );
        let gravity_comp = b.boolean(
            "gravity_comp",
            Role::Tunable,
            "Add the gravity compensation g(q)",
            params.gravity_comp,
        );
        let coriolis_comp = b.boolean(
            "coriolis_comp",
            Role::Tunable,
            "Add the Coriolis/centrifugal compensation c(q, dq)",
            params.coriolis_comp,
        );
        let joint_limit_gain = b.real_scalar(
            "joint_limit_gain",
            Role::Tunable,
            "Stiffness of the repulsion near joint position limits (0: off)",
            Some("N.m/rad"),
            params.joint_limit_gain,
            non_negative,
            Some(MAX_STIFFNESS),
        );
        let joint_limit_margin = b.real_scalar(
            "joint_limit_margin",
            Role::Tunable,
            "Distance from a joint limit where the repulsion starts",
            Some("rad"),
            params.joint_limit_margin,
            non_negative,
            None,
        );
        let use_q_null_input = b.boolean(
            "use_q_null_input",
            Role::Tunable,
            "Posture target from the q_null inputs (true) or q at the first step (false)",
            params.use_q_null_input,
        );

        // Outputs.
        let tau = b.real_array(
            "tau",
            Role::Output,
            "Joint torque command",
            &outputs.tau,
            |i| (joint_suffix(i), joint_units(i)[EFFORT]),
            None,
            None,
        );
        let p = b.real_array(
            "p",
            Role::Output,
            "Measured tip position p(q) in the base frame",
            &outputs.p,
            |i| (axis_suffix(i), Some("m")),
            None,
            None,
        );
        let quat = b.real_array(
            "quat",
            Role::Output,
            "Measured tip orientation quaternion (w, x, y, z), w >= 0",
            &outputs.quat,
            |_| (String::new(), None),
            None,
            None,
        );
        let p_ref = b.real_array(
            "p_ref",
            Role::Output,
            "Reference position used at this communication point",
            &outputs.p_ref,
            |i| (axis_suffix(i), Some("m")),
            None,
            None,
        );
        let quat_ref = b.real_array(
            "quat_ref",
            Role::Output,
            "Reference orientation (w, x, y, z) used at this communication point, w >= 0",
            &outputs.quat_ref,
            |_| (String::new(), None),
            None,
            None,
        );
        let err_pos = b.real_scalar(
            "err_pos",
            Role::Output,
            "Position error |p_ref - p| before clipping",
            Some("m"),
            outputs.err_pos,
            None,
            None,
        );
        let err_ori = b.real_scalar(
            "err_ori",
            Role::Output,
            "Rotation angle between reference and measured orientation, before clipping",
            Some("rad"),
            outputs.err_ori,
            None,
            None,
        );
        let sigma_min = b.real_scalar(
            "sigma_min",
            Role::Output,
            "Smallest singular value of the selected task Jacobian",
            None,
            outputs.sigma_min,
            None,
            None,
        );
        let saturated = b.boolean(
            "saturated",
            Role::Output,
            "Torque saturation or the torque-rate limit was active",
            outputs.saturated,
        );
        let status = b.integer(
            "status",
            Role::Output,
            "0 ok; 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix \
             not positive definite, 5 task inertia singular, 6 bad time step, 7 non-finite model term \
             (tau then holds the last good torque)",
            outputs.status,
            None,
        );

        let mut t = b.table;
        declare_dependencies(
            &mut t,
            &DependencySlots {
                q,
                dq,
                p_d,
                quat_d,
                v_d,
                a_d,
                q_null,
                tau,
                p,
                quat,
                p_ref,
                quat_ref,
                scalar_outputs: [err_pos, err_ori, sigma_min],
                saturated,
                status,
            },
        );
        ControllerVariables {
            table: t,
            q,
            dq,
            p_d,
            quat_d,
            v_d,
            a_d,
            q_null,
            law,
            task,
            reference,
            axis_mask,
            ref_p,
            ref_quat,
            ref_duration,
            ref_center,
            ref_radius,
            ref_frequency,
            ref_ori_amplitude,
            kp,
            kd,
            zeta,
            use_damping_ratio,
            kp_joint,
            kd_joint,
            kp_null,
            kd_null,
            null_projector,
            tau_null_max,
            dls_sigma_threshold,
            dls_lambda_max,
            tau_max,
            tau_rate_max,
            err_clip_pos,
            err_clip_ori,
            gravity_comp,
            coriolis_comp,
            joint_limit_gain,
            joint_limit_margin,
            use_q_null_input,
            tau,
            p,
            quat,
            p_ref,
            quat_ref,
            err_pos,
            err_ori,
            sigma_min,
            saturated,
            status,
        }
    }
}

impl Default for ControllerVariables {
    fn default() -> Self {
        Self::new()
    }
}

/// The slots `declare_dependencies` needs.
struct DependencySlots {
    q: SlotRange,
    dq: SlotRange,
    p_d: SlotRange,
    quat_d: SlotRange,
    v_d: SlotRange,
    a_d: SlotRange,
    q_null: SlotRange,
    tau: SlotRange,
    p: SlotRange,
    quat: SlotRange,
    p_ref: SlotRange,
    quat_ref: SlotRange,
    scalar_outputs: [usize; 3],
    saturated: usize,
    status: usize,
}

/// ModelStructure: every output is direct feedthrough of the inputs it is computed from
/// (conservatively over all structural settings); during initialization the outputs
/// other than the measured pose also depend on every parameter.
fn declare_dependencies(t: &mut VariableTable, s: &DependencySlots) {
    let vrs = |t: &VariableTable, slots: SlotRange| t.value_references(BaseType::Real, slots);
    let q = vrs(t, s.q);
    let all_inputs: Vec<u32> = [s.q, s.dq, s.p_d, s.quat_d, s.v_d, s.a_d, s.q_null]
        .iter()
        .flat_map(|&slots| vrs(t, slots))
        .collect();
    let parameters: Vec<u32> = t
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .filter_map(|(i, _)| u32::try_from(i).ok())
        .collect();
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
    let [err_pos, err_ori, sigma_min] = s.scalar_outputs;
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
