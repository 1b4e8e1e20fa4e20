//! The multi-task controller FMU's variable table, built from the task file's hierarchy
//! (docs/fmu.md, "Multi-task controller FMU"): joint inputs, then per task (named after
//! it) its reference inputs, tunable gains and error outputs, then the shared limits,
//! the per-level σ_min and damping outputs, `saturated`, `damped` and `status`.

use crate::robot::{DOF, JOINT_LIMITS, JOINT_NAMES, JOINT_TYPES};
use control::{HierarchySpec, TaskSpace};
use fmu::{Attributes, BaseType, Causality, Initial, SlotRange, Variability, VariableTable};
use robot_model::JointType;

/// The value standing for "no limit" (FMI start values must be finite).
pub const NO_LIMIT: f64 = f64::MAX;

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

fn units(i: usize) -> [Option<&'static str>; 5] {
    match JOINT_TYPES[i] {
        JointType::Revolute => [
            Some("rad"),
            Some("rad/s"),
            Some("rad/s2"),
            Some("N.m"),
            Some("N.m/s"),
        ],
        JointType::Prismatic => [Some("m"), Some("m/s"), Some("m/s2"), Some("N"), None],
    }
}

const AXES: [&str; 6] = ["x", "y", "z", "rotation x", "rotation y", "rotation z"];

struct Builder {
    table: VariableTable,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn reals(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        description: &str,
        starts: &[f64],
        element: impl Fn(usize) -> (String, Option<&'static str>),
        min: Option<f64>,
    ) -> SlotRange {
        let first = self.table.slot_counts().0;
        let initial = match causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Output => Some(Initial::Calculated),
            _ => None,
        };
        for (i, &start) in starts.iter().enumerate() {
            let (suffix, unit) = element(i);
            self.table.add_real(
                &format!("{name}[{}]", i + 1),
                causality,
                variability,
                start,
                &Attributes {
                    description: format!("{description}{suffix}"),
                    unit,
                    min,
                    max: None,
                    initial,
                },
            );
        }
        SlotRange {
            start: first,
            len: starts.len(),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn real(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        description: &str,
        unit: Option<&'static str>,
        start: f64,
        min: Option<f64>,
    ) -> usize {
        let initial = match causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Output => Some(Initial::Calculated),
            _ => None,
        };
        self.table.add_real(
            name,
            causality,
            variability,
            start,
            &Attributes {
                description: description.to_owned(),
                unit,
                min,
                max: None,
                initial,
            },
        )
    }

    fn boolean(
        &mut self,
        name: &str,
        causality: Causality,
        description: &str,
        start: bool,
    ) -> usize {
        let (variability, initial) = match causality {
            Causality::Parameter => (Variability::Tunable, Some(Initial::Exact)),
            _ => (Variability::Discrete, Some(Initial::Calculated)),
        };
        self.table.add_boolean(
            name,
            causality,
            variability,
            start,
            &Attributes {
                description: description.to_owned(),
                initial,
                ..Attributes::default()
            },
        )
    }
}

/// Short description of a task's space, for variable descriptions and documentation.
pub fn describe_space(space: &TaskSpace) -> String {
    let frame = |f: usize| crate::spec::FRAME_LINKS.get(f).map_or("?", |l| l.0);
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
        TaskSpace::JointPosture { joints } => format!(
            "posture of {}",
            joints
                .iter()
                .map(|&j| JOINT_NAMES[j])
                .collect::<Vec<_>>()
                .join(", ")
        ),
        TaskSpace::JointLimitAvoidance { joints, margin } => format!(
            "joint-limit avoidance (margin {margin}) of {}",
            joints
                .iter()
                .map(|&j| JOINT_NAMES[j])
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

impl HierarchyVariables {
    /// The table of hierarchy `spec` (with its build-time gains as start values).
    pub fn new(spec: &HierarchySpec) -> Self {
        let mut b = Builder {
            table: VariableTable::new(),
        };
        use Causality::{Input, Output, Parameter};
        use Variability::{Continuous, Tunable};
        let joint = |i: usize| format!(", joint {}", JOINT_NAMES[i]);
        let q = b.reals(
            "q",
            Input,
            Continuous,
            "Measured joint position",
            &[0.0; DOF],
            |i| (joint(i), units(i)[0]),
            None,
        );
        let dq = b.reals(
            "dq",
            Input,
            Continuous,
            "Measured joint velocity",
            &[0.0; DOF],
            |i| (joint(i), units(i)[1]),
            None,
        );
        let mut tasks = Vec::new();
        for (level, level_tasks) in spec.levels.iter().enumerate() {
            for task in level_tasks {
                let name = &task.name;
                let what = format!(
                    "{name} (level {}: {})",
                    level + 1,
                    describe_space(&task.space)
                );
                let mut slots = TaskSlots::empty();
                let axis = |offset: usize| move |i: usize| format!(", axis {}", AXES[i + offset]);
                let frame_axes = task.space.frame_axes();
                if let Some((_, mask)) = frame_axes {
                    let linear = mask[..3].iter().any(|&m| m);
                    let angular = mask[3..].iter().any(|&m| m);
                    let (offset, count) = match (linear, angular) {
                        (true, true) => (0, 6),
                        (true, false) => (0, 3),
                        _ => (3, 3),
                    };
                    let twist_unit = move |i: usize| {
                        if i + offset < 3 {
                            Some("m/s")
                        } else {
                            Some("rad/s")
                        }
                    };
                    let acceleration_unit = move |i: usize| {
                        if i + offset < 3 {
                            Some("m/s2")
                        } else {
                            Some("rad/s2")
                        }
                    };
                    slots.twist_offset = offset;
                    if linear {
                        slots.p_d = Some(b.reals(
                            &format!("{name}.p_d"),
                            Input,
                            Continuous,
                            &format!("Desired position of task {what}"),
                            &[0.0; 3],
                            |i| (axis(0)(i), Some("m")),
                            None,
                        ));
                    }
                    if angular {
                        slots.quat_d = Some(b.reals(
                            &format!("{name}.quat_d"),
                            Input,
                            Continuous,
                            &format!("Desired orientation (w, x, y, z) of task {what}"),
                            &[1.0, 0.0, 0.0, 0.0],
                            |i| (format!(", {}", ["w", "x", "y", "z"][i]), None),
                            None,
                        ));
                    }
                    slots.v_d = Some(b.reals(
                        &format!("{name}.v_d"),
                        Input,
                        Continuous,
                        &format!("Desired velocity (feed-forward) of task {what}"),
                        &vec![0.0; count],
                        |i| (axis(offset)(i), twist_unit(i)),
                        None,
                    ));
                    slots.a_d = Some(b.reals(
                        &format!("{name}.a_d"),
                        Input,
                        Continuous,
                        &format!("Desired acceleration (feed-forward) of task {what}"),
                        &vec![0.0; count],
                        |i| (axis(offset)(i), acceleration_unit(i)),
                        None,
                    ));
                    slots.gain_offset = offset;
                    slots.kp = b.reals(
                        &format!("{name}.kp"),
                        Parameter,
                        Tunable,
                        &format!("Stiffness of task {what}"),
                        &task.gains.kp[offset..offset + count],
                        |i| (axis(offset)(i), Some("1/s2")),
                        Some(0.0),
                    );
                    slots.kd = b.reals(
                        &format!("{name}.kd"),
                        Parameter,
                        Tunable,
                        &format!("Damping of task {what}"),
                        &task.gains.kd[offset..offset + count],
                        |i| (axis(offset)(i), Some("1/s")),
                        Some(0.0),
                    );
                } else {
                    if let TaskSpace::JointPosture { joints } = &task.space {
                        let listed = joints.clone();
                        let suffix = move |k: usize| format!(", joint {}", JOINT_NAMES[listed[k]]);
                        let zeros = vec![0.0; joints.len()];
                        let unit = |k: usize, u: usize| units(joints[k])[u];
                        slots.q_d = Some(b.reals(
                            &format!("{name}.q_d"),
                            Input,
                            Continuous,
                            &format!("Posture target of task {what}"),
                            &zeros,
                            |k| (suffix(k), unit(k, 0)),
                            None,
                        ));
                        slots.dq_d = Some(b.reals(
                            &format!("{name}.dq_d"),
                            Input,
                            Continuous,
                            &format!("Posture velocity (feed-forward) of task {what}"),
                            &zeros,
                            |k| (suffix(k), unit(k, 1)),
                            None,
                        ));
                        slots.ddq_d = Some(b.reals(
                            &format!("{name}.ddq_d"),
                            Input,
                            Continuous,
                            &format!("Posture acceleration (feed-forward) of task {what}"),
                            &zeros,
                            |k| (suffix(k), unit(k, 2)),
                            None,
                        ));
                    }
                    slots.kp = b.reals(
                        &format!("{name}.kp"),
                        Parameter,
                        Tunable,
                        &format!("Stiffness of task {what} (every joint)"),
                        &task.gains.kp[..1],
                        |_| (String::new(), Some("1/s2")),
                        Some(0.0),
                    );
                    slots.kd = b.reals(
                        &format!("{name}.kd"),
                        Parameter,
                        Tunable,
                        &format!("Damping of task {what} (every joint)"),
                        &task.gains.kd[..1],
                        |_| (String::new(), Some("1/s")),
                        Some(0.0),
                    );
                }
                tasks.push(slots);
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
        let tau_max = b.reals(
            "tau_max",
            Parameter,
            Tunable,
            "Torque saturation |tau| <= tau_max",
            &tau_max_start,
            |i| (joint(i), units(i)[3]),
            Some(0.0),
        );
        let tau_rate_max = b.reals(
            "tau_rate_max",
            Parameter,
            Tunable,
            "Torque-rate limit",
            &[NO_LIMIT; DOF],
            |i| (joint(i), units(i)[4]),
            Some(0.0),
        );
        let err_clip_pos = b.real(
            "err_clip_pos",
            Parameter,
            Tunable,
            "Position error clip of every frame task",
            Some("m"),
            NO_LIMIT,
            Some(0.0),
        );
        let err_clip_ori = b.real(
            "err_clip_ori",
            Parameter,
            Tunable,
            "Orientation error clip of every frame task",
            Some("rad"),
            NO_LIMIT,
            Some(0.0),
        );
        let dls_sigma_threshold = b.real(
            "dls_sigma_threshold",
            Parameter,
            Tunable,
            "Damped least squares: a level is damped below this sigma_min (of L^-1 J_k|prec^T)",
            None,
            crate::spec::DAMPING.sigma_threshold,
            Some(0.0),
        );
        let dls_lambda_max = b.real(
            "dls_lambda_max",
            Parameter,
            Tunable,
            "Damped least squares: damping lambda at sigma_min = 0",
            None,
            crate::spec::DAMPING.lambda_max,
            Some(0.0),
        );
        let gravity_comp = b.boolean(
            "gravity_comp",
            Parameter,
            "Add gravity compensation g(q)",
            true,
        );
        let coriolis_comp = b.boolean(
            "coriolis_comp",
            Parameter,
            "Add Coriolis compensation c(q, dq)",
            true,
        );
        let tau = b.reals(
            "tau",
            Output,
            Continuous,
            "Commanded joint torque",
            &[0.0; DOF],
            |i| (joint(i), units(i)[3]),
            None,
        );
        for (slots, task) in tasks.iter_mut().zip(spec.tasks()) {
            let name = &task.name;
            match task.space.frame_axes() {
                Some((_, mask)) => {
                    if mask[..3].iter().any(|&m| m) {
                        slots.err_pos = Some(b.real(
                            &format!("{name}.err_pos"),
                            Output,
                            Continuous,
                            &format!("Position error norm of task {name} (controlled axes)"),
                            Some("m"),
                            0.0,
                            None,
                        ));
                    }
                    if mask[3..].iter().any(|&m| m) {
                        slots.err_ori = Some(b.real(
                            &format!("{name}.err_ori"),
                            Output,
                            Continuous,
                            &format!("Orientation error angle of task {name} (controlled axes)"),
                            Some("rad"),
                            0.0,
                            None,
                        ));
                    }
                    slots.p = Some(b.reals(
                        &format!("{name}.p"),
                        Output,
                        Continuous,
                        &format!("Measured position of the frame of task {name}"),
                        &[0.0; 3],
                        |i| (format!(", axis {}", AXES[i]), Some("m")),
                        None,
                    ));
                    slots.quat = Some(b.reals(
                        &format!("{name}.quat"),
                        Output,
                        Continuous,
                        &format!(
                            "Measured orientation (w, x, y, z; w >= 0) of the frame of task {name}"
                        ),
                        &[1.0, 0.0, 0.0, 0.0],
                        |i| (format!(", {}", ["w", "x", "y", "z"][i]), None),
                        None,
                    ));
                }
                None => {
                    slots.err_joint = Some(b.real(&format!("{name}.err"), Output, Continuous, &format!("Joint error norm of task {name} (posture) or deepest intrusion into a joint-limit margin"), None, 0.0, None));
                }
            }
        }
        let levels = spec.levels.len();
        let level_sigma_min = b.reals("level_sigma_min", Output, Continuous, "Smallest singular value of L^-1 J_k|prec^T (sqrt of the smallest eigenvalue of the inverse task inertia) of level", &vec![0.0; levels], |k| (format!(" {}", k + 1), None), None);
        let first_damped = b.table.slot_counts().2;
        for k in 0..levels {
            b.boolean(
                &format!("level_damped[{}]", k + 1),
                Output,
                &format!(
                    "Level {} is damped (rank lost: singular or conflicting with a higher level)",
                    k + 1
                ),
                false,
            );
        }
        let level_damped = SlotRange {
            start: first_damped,
            len: levels,
        };
        let saturated = b.boolean(
            "saturated",
            Output,
            "The torque-rate limit or the torque saturation was active",
            false,
        );
        let damped = b.boolean("damped", Output, "Some level with no more rows than the joints its higher levels leave is damped: singular, out of reach or in conflict with a higher level", false);
        let status = b.table.add_integer(
            "status",
            Output,
            Variability::Discrete,
            0,
            None,
            &Attributes {
                description: "0 ok; else the error code of the failed step (torque held): 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix not positive definite, 5 task inertia singular, 6 invalid time step, 7 non-finite model term".to_owned(),
                initial: Some(Initial::Calculated),
                ..Attributes::default()
            },
        );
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
        let inputs: Vec<u32> = t
            .variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Input)
            .filter_map(|(i, _)| u32::try_from(i).ok())
            .collect();
        let parameters: Vec<u32> = t
            .variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Parameter)
            .filter_map(|(i, _)| u32::try_from(i).ok())
            .collect();
        let q = t.value_references(BaseType::Real, self.q);
        let with_parameters: Vec<u32> = inputs.iter().chain(&parameters).copied().collect();
        let positions: Vec<SlotRange> = self
            .tasks
            .iter()
            .flat_map(|s| [s.p, s.quat])
            .flatten()
            .collect();
        let outputs: Vec<u32> = t
            .variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .filter_map(|(i, _)| u32::try_from(i).ok())
            .collect();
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
