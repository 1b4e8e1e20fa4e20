//! The multi-task controller FMU's variable table, built from the task file's hierarchy
//! (docs/fmu.md, "Multi-task controller FMU"): joint inputs, then per task (named after
//! it) its reference inputs, tunable gains and error outputs, then the shared limits,
//! the per-level σ_min and damping outputs, `saturated`, `damped` and `status`.

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use control::{HierarchySpec, TaskSpace, TaskSpec};
use fmu::{BaseType, Causality, Role, SlotRange, TableBuilder, VariableTable};
use robot_model::JointUnits;

/// "No limit" as an FMU value (FMI start values must be finite), from the runtime.
pub use fmu::NO_LIMIT;

/// Where one task's variables live (Real slots unless noted).
#[derive(Clone, Debug)]
pub struct TaskSlots {
    /// Desired position `T.p_d[1..3]` (pose, position).
    pub p_d: Option<SlotRange>,
    /// Desired orientation `T.quat_d[1..4]` (pose, orientation).
    pub quat_d: Option<SlotRange>,
    /// Desired twist `T.v_d[..]` (6 for pose, 3 for position/orientation).
    pub v_d: Option<SlotRange>,
    /// Desired acceleration `T.a_d[..]`.
    pub a_d: Option<SlotRange>,
    /// Which of the six twist axes `v_d`/`a_d` start at (0, or 3 for orientation).
    pub twist_offset: usize,
    /// Posture target `T.q_d[k]` of the k-th listed joint.
    pub q_d: Option<SlotRange>,
    /// Posture velocity `T.dq_d[k]`.
    pub dq_d: Option<SlotRange>,
    /// Posture acceleration `T.ddq_d[k]`.
    pub ddq_d: Option<SlotRange>,
    /// Stiffness `T.kp[..]` (per axis; one for joint tasks).
    pub kp: SlotRange,
    /// Damping `T.kd[..]`.
    pub kd: SlotRange,
    /// Which of the six gain slots `kp`/`kd` start at.
    pub gain_offset: usize,
    /// Output `T.err_pos` (frame tasks with linear axes).
    pub err_pos: Option<usize>,
    /// Output `T.err_ori` (frame tasks with angular axes).
    pub err_ori: Option<usize>,
    /// Output `T.err` (joint tasks).
    pub err_joint: Option<usize>,
    /// Output frame position `T.p[1..3]` (frame tasks).
    pub p: Option<SlotRange>,
    /// Output frame orientation `T.quat[1..4]` (w, x, y, z; frame tasks).
    pub quat: Option<SlotRange>,
}

/// The table and the slots of every variable.
#[derive(Debug)]
pub struct HierarchyVariables {
    /// The variable table.
    pub table: VariableTable,
    /// Input joint positions.
    pub q: SlotRange,
    /// Input joint velocities.
    pub dq: SlotRange,
    /// Per task, hierarchy order.
    pub tasks: Vec<TaskSlots>,
    /// Torque saturation.
    pub tau_max: SlotRange,
    /// Torque-rate limit.
    pub tau_rate_max: SlotRange,
    /// Position error clip.
    pub err_clip_pos: usize,
    /// Orientation error clip.
    pub err_clip_ori: usize,
    /// DLS threshold (every level).
    pub dls_sigma_threshold: usize,
    /// DLS maximum damping (every level).
    pub dls_lambda_max: usize,
    /// Boolean slot of `gravity_comp`.
    pub gravity_comp: usize,
    /// Boolean slot of `coriolis_comp`.
    pub coriolis_comp: usize,
    /// Output torque.
    pub tau: SlotRange,
    /// Output σ_min of every level (`level<k>.sigma_min`).
    pub level_sigma_min: SlotRange,
    /// Boolean slots of `level<k>.damped`.
    pub level_damped: SlotRange,
    /// Boolean slot of `saturated`.
    pub saturated: usize,
    /// Boolean slot of `damped`.
    pub damped: usize,
    /// Integer slot of `status`.
    pub status: usize,
}

impl TaskSlots {
    fn empty() -> Self {
        let none = SlotRange { start: 0, len: 0 };
        TaskSlots {
            p_d: None,
            quat_d: None,
            v_d: None,
            a_d: None,
            twist_offset: 0,
            q_d: None,
            dq_d: None,
            ddq_d: None,
            kp: none,
            kd: none,
            gain_offset: 0,
            err_pos: None,
            err_ori: None,
            err_joint: None,
            p: None,
            quat: None,
        }
    }
}

/// Units of joint `i`.
fn units(i: usize) -> JointUnits {
    JOINT_TYPES[i].units()
}

const AXES: [&str; 6] = ["x", "y", "z", "rotation x", "rotation y", "rotation z"];

/// Which twist axes a frame task's mask selects: (linear, angular, first axis, count).
fn frame_layout(mask: &[bool; 6]) -> (bool, bool, usize, usize) {
    let linear = mask[..3].iter().any(|&m| m);
    let angular = mask[3..].iter().any(|&m| m);
    let (offset, count) = match (linear, angular) {
        (true, true) => (0, 6),
        (true, false) => (0, 3),
        _ => (3, 3),
    };
    (linear, angular, offset, count)
}

/// A position row `name[1..3]` [m], one element per axis.
fn position_row(b: &mut TableBuilder, name: &str, role: Role, description: &str) -> SlotRange {
    let axis = |i: usize| (format!(", axis {}", AXES[i]), Some("m"));
    b.real_array(name, role, description, &[0.0; 3], axis, None, None)
}

/// An orientation row `name[1..4]` (w, x, y, z), starting at the identity.
fn quaternion_row(b: &mut TableBuilder, name: &str, role: Role, description: &str) -> SlotRange {
    let part = |i: usize| (format!(", {}", ["w", "x", "y", "z"][i]), None);
    b.real_array(
        name,
        role,
        description,
        &[1.0, 0.0, 0.0, 0.0],
        part,
        None,
        None,
    )
}

/// The reference inputs and gains of one task, each row declared once for every kind of
/// task: frame tasks take position, orientation, twist and acceleration references on
/// their selected axes, posture tasks joint references; every task has kp and kd.
fn task_inputs(b: &mut TableBuilder, task: &TaskSpec, what: &str) -> TaskSlots {
    let name = &task.name;
    let mut slots = TaskSlots::empty();
    let axis = |offset: usize| move |i: usize| format!(", axis {}", AXES[i + offset]);
    // The gain rows: (first gain, count, one per axis (else one for every joint)).
    let gains: (usize, usize, bool);
    if let Some((_, mask)) = task.space.frame_axes() {
        let (linear, angular, offset, count) = frame_layout(&mask);
        slots.twist_offset = offset;
        if linear {
            let description = format!("Desired position of task {what}");
            slots.p_d = Some(position_row(
                b,
                &format!("{name}.p_d"),
                Role::Input,
                &description,
            ));
        }
        if angular {
            let description = format!("Desired orientation (w, x, y, z) of task {what}");
            let row = quaternion_row(b, &format!("{name}.quat_d"), Role::Input, &description);
            slots.quat_d = Some(row);
        }
        let references = [
            (&mut slots.v_d, "v_d", "Desired velocity", ["m/s", "rad/s"]),
            (
                &mut slots.a_d,
                "a_d",
                "Desired acceleration",
                ["m/s2", "rad/s2"],
            ),
        ];
        for (target, field, quantity, [linear_unit, angular_unit]) in references {
            let unit = |i: usize| {
                Some(if i + offset < 3 {
                    linear_unit
                } else {
                    angular_unit
                })
            };
            *target = Some(b.real_array(
                &format!("{name}.{field}"),
                Role::Input,
                &format!("{quantity} (feed-forward) of task {what}"),
                &vec![0.0; count],
                |i| (axis(offset)(i), unit(i)),
                None,
                None,
            ));
        }
        slots.gain_offset = offset;
        gains = (offset, count, true);
    } else {
        if let TaskSpace::JointPosture { joints } = &task.space {
            let suffix = |k: usize| format!(", joint {}", JOINT_NAMES[joints[k]]);
            let references = [
                (&mut slots.q_d, "q_d", "Posture target"),
                (&mut slots.dq_d, "dq_d", "Posture velocity (feed-forward)"),
                (
                    &mut slots.ddq_d,
                    "ddq_d",
                    "Posture acceleration (feed-forward)",
                ),
            ];
            for (derivative, (target, field, quantity)) in references.into_iter().enumerate() {
                *target = Some(b.real_array(
                    &format!("{name}.{field}"),
                    Role::Input,
                    &format!("{quantity} of task {what}"),
                    &vec![0.0; joints.len()],
                    |k| {
                        let u = units(joints[k]);
                        (
                            suffix(k),
                            Some([u.position, u.velocity, u.acceleration][derivative]),
                        )
                    },
                    None,
                    None,
                ));
            }
        }
        gains = (0, 1, false);
    }
    let (first, count, per_axis) = gains;
    let every = if per_axis { "" } else { " (every joint)" };
    let element = |i: usize| {
        if per_axis {
            axis(first)(i)
        } else {
            String::new()
        }
    };
    let gain_rows = [
        (&mut slots.kp, "kp", "Stiffness", &task.gains.kp, "1/s2"),
        (&mut slots.kd, "kd", "Damping", &task.gains.kd, "1/s"),
    ];
    for (target, field, quantity, values, unit) in gain_rows {
        *target = b.real_array(
            &format!("{name}.{field}"),
            Role::Tunable,
            &format!("{quantity} of task {what}{every}"),
            &values[first..first + count],
            |i| (element(i), Some(unit)),
            Some(0.0),
            None,
        );
    }
    slots
}

/// The error and frame-pose outputs of one task, into its `slots`.
fn task_outputs(b: &mut TableBuilder, task: &TaskSpec, slots: &mut TaskSlots) {
    let name = &task.name;
    let Some((_, mask)) = task.space.frame_axes() else {
        let description = format!(
            "Joint error norm of task {name} (posture) or deepest intrusion into a joint-limit margin"
        );
        let err = b.real_scalar(
            &format!("{name}.err"),
            Role::Output,
            &description,
            None,
            0.0,
            None,
            None,
        );
        slots.err_joint = Some(err);
        return;
    };
    let (linear, angular, _, _) = frame_layout(&mask);
    let errors = [
        (
            &mut slots.err_pos,
            linear,
            "err_pos",
            "Position error norm",
            "m",
        ),
        (
            &mut slots.err_ori,
            angular,
            "err_ori",
            "Orientation error angle",
            "rad",
        ),
    ];
    for (target, selected, field, quantity, unit) in errors {
        if selected {
            *target = Some(b.real_scalar(
                &format!("{name}.{field}"),
                Role::Output,
                &format!("{quantity} of task {name} (controlled axes)"),
                Some(unit),
                0.0,
                None,
                None,
            ));
        }
    }
    let position = format!("Measured position of the frame of task {name}");
    slots.p = Some(position_row(
        b,
        &format!("{name}.p"),
        Role::Output,
        &position,
    ));
    let orientation =
        format!("Measured orientation (w, x, y, z; w >= 0) of the frame of task {name}");
    slots.quat = Some(quaternion_row(
        b,
        &format!("{name}.quat"),
        Role::Output,
        &orientation,
    ));
}

/// Short description of a task's space, for variable descriptions and documentation.
pub fn describe_space(space: &TaskSpace) -> String {
    let frame = |f: usize| crate::spec::FRAME_LINKS.get(f).map_or("?", |l| l.0);
    let joint_list = |joints: &[usize]| {
        joints
            .iter()
            .map(|&j| JOINT_NAMES[j])
            .collect::<Vec<_>>()
            .join(", ")
    };
    let axes = |mask: &[bool], offset: usize| {
        mask.iter()
            .enumerate()
            .filter(|(_, &m)| m)
            .map(|(a, _)| AXES[a + offset])
            .collect::<Vec<_>>()
            .join(", ")
    };
    match space {
        TaskSpace::Pose { frame: f, mask } => format!("pose of {} ({})", frame(*f), axes(mask, 0)),
        TaskSpace::Position { frame: f, mask } => {
            format!("position of {} ({})", frame(*f), axes(mask, 0))
        }
        TaskSpace::Orientation { frame: f, mask } => {
            format!("orientation of {} ({})", frame(*f), axes(mask, 3))
        }
        TaskSpace::JointPosture { joints } => format!("posture of {}", joint_list(joints)),
        TaskSpace::JointLimitAvoidance { joints, margin } => format!(
            "joint-limit avoidance (margin {margin}) of {}",
            joint_list(joints)
        ),
    }
}

impl HierarchyVariables {
    /// The table of hierarchy `spec` (with its build-time gains as start values).
    pub fn new(spec: &HierarchySpec) -> Self {
        let mut b = TableBuilder::new();
        let joint = |i: usize| format!(", joint {}", JOINT_NAMES[i]);
        let zeros = [0.0; DOF];
        fmu::table_rows! { b;
            q: real_array(Role::Input, "Measured joint position", &zeros, |i| (joint(i), Some(units(i).position)), None, None);
            dq: real_array(Role::Input, "Measured joint velocity", &zeros, |i| (joint(i), Some(units(i).velocity)), None, None);
        }
        let mut tasks = Vec::new();
        for (level, level_tasks) in spec.levels.iter().enumerate() {
            for task in level_tasks {
                let space = describe_space(&task.space);
                let what = format!("{} (level {}: {space})", task.name, level + 1);
                tasks.push(task_inputs(&mut b, task, &what));
            }
        }
        let effort = |i: usize| {
            let e = JOINT_LIMITS[i].effort;
            if e.is_finite() && e > 0.0 {
                e
            } else {
                NO_LIMIT
            }
        };
        let tau_max_start: Vec<f64> = (0..DOF).map(effort).collect();
        let damping = crate::spec::DAMPING;
        fmu::table_rows! { b;
            tau_max: real_array(Role::Tunable, "Torque saturation |tau| <= tau_max", &tau_max_start, |i| (joint(i), Some(units(i).effort)), Some(0.0), None);
            tau_rate_max: real_array(Role::Tunable, "Torque-rate limit", &[NO_LIMIT; DOF], |i| (joint(i), units(i).effort_rate), Some(0.0), None);
            err_clip_pos: real_scalar(Role::Tunable, "Position error clip of every frame task", Some("m"), NO_LIMIT, Some(0.0), None);
            err_clip_ori: real_scalar(Role::Tunable, "Orientation error clip of every frame task", Some("rad"), NO_LIMIT, Some(0.0), None);
            dls_sigma_threshold: real_scalar(Role::Tunable, "Damped least squares: a level is damped below this sigma_min (of L^-1 J_k|prec^T)", None, damping.sigma_threshold, Some(0.0), None);
            dls_lambda_max: real_scalar(Role::Tunable, "Damped least squares: damping lambda at sigma_min = 0", None, damping.lambda_max, Some(0.0), None);
            gravity_comp: boolean(Role::Tunable, "Add gravity compensation g(q)", true);
            coriolis_comp: boolean(Role::Tunable, "Add Coriolis compensation c(q, dq)", true);
            tau: real_array(Role::Output, "Commanded joint torque", &zeros, |i| (joint(i), Some(units(i).effort)), None, None);
        }
        for (slots, task) in tasks.iter_mut().zip(spec.tasks()) {
            task_outputs(&mut b, task, slots);
        }
        let levels = spec.levels.len();
        fmu::table_rows! { b;
            level_sigma_min: real_array(Role::Output, "Smallest singular value of L^-1 J_k|prec^T (sqrt of the smallest eigenvalue of the inverse task inertia) of level", &vec![0.0; levels], |k| (format!(" {}", k + 1), None), None, None);
        }
        let first_damped = b.table.slot_counts().2;
        for k in 1..=levels {
            let description = format!(
                "Level {k} is damped (rank lost: singular or conflicting with a higher level)"
            );
            b.boolean(
                &format!("level_damped[{k}]"),
                Role::Output,
                &description,
                false,
            );
        }
        let level_damped = SlotRange {
            start: first_damped,
            len: levels,
        };
        fmu::table_rows! { b;
            saturated: boolean(Role::Output, "The torque-rate limit or the torque saturation was active", false);
            damped: boolean(Role::Output, "Some level with no more rows than the joints its higher levels leave is damped: singular, out of reach or in conflict with a higher level", false);
            status: integer(Role::Output, "0 ok; else the error code of the failed step (torque held): 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix not positive definite, 5 task inertia singular, 6 invalid time step, 7 non-finite model term", 0, None);
        }
        let mut variables = HierarchyVariables {
            table: b.table,
            q,
            dq,
            tasks,
            tau_max,
            tau_rate_max,
            err_clip_pos,
            err_clip_ori,
            dls_sigma_threshold,
            dls_lambda_max,
            gravity_comp,
            coriolis_comp,
            tau,
            level_sigma_min,
            level_damped,
            saturated,
            damped,
            status,
        };
        variables.declare_dependencies();
        variables
    }

    /// ModelStructure: every output depends directly on every input (conservatively; the
    /// frame positions only on q), and during initialization also on every parameter.
    fn declare_dependencies(&mut self) {
        let t = &mut self.table;
        let inputs = t.value_references_of(Causality::Input);
        let parameters = t.value_references_of(Causality::Parameter);
        let q = t.value_references(BaseType::Real, self.q);
        let with_parameters: Vec<u32> = inputs.iter().chain(&parameters).copied().collect();
        let positions: Vec<SlotRange> = self
            .tasks
            .iter()
            .flat_map(|s| [s.p, s.quat])
            .flatten()
            .collect();
        let outputs = t.value_references_of(Causality::Output);
        for vr in outputs {
            let is_position = t.get(vr).is_some_and(|v| {
                v.base_type() == BaseType::Real
                    && positions.iter().any(|p| p.range().contains(&v.slot))
            });
            if is_position {
                t.set_variable_dependencies(vr, &q, &q);
            } else {
                t.set_variable_dependencies(vr, &inputs, &with_parameters);
            }
        }
    }
}
