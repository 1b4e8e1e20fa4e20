//! The description of a strict task hierarchy: tasks (frame pose, position or
//! orientation with an axis mask, joint posture, joint-limit avoidance), grouped into
//! levels of strict priority, each task with its own gains and weight. Validated once,
//! with errors naming the task; [`crate::MultiTaskController`] runs it.

use thiserror::Error;

/// What one task controls.
#[derive(Clone, Debug, PartialEq)]
pub enum TaskSpace {
    /// Position and orientation of frame `frame`; `mask` selects axes (x, y, z, rx, ry, rz).
    Pose {
        /// Index of the frame in the model's `FRAME_NAMES`.
        frame: usize,
        /// Controlled axes (linear first).
        mask: [bool; 6],
    },
    /// Position of frame `frame`; `mask` selects x, y, z.
    Position {
        /// Index of the frame in the model's `FRAME_NAMES`.
        frame: usize,
        /// Controlled axes.
        mask: [bool; 3],
    },
    /// Orientation of frame `frame`; `mask` selects rotation about x, y, z (base frame).
    Orientation {
        /// Index of the frame in the model's `FRAME_NAMES`.
        frame: usize,
        /// Controlled axes.
        mask: [bool; 3],
    },
    /// Joint posture q → q_d of the listed joints (indices into the model's joints).
    JointPosture {
        /// Controlled joints.
        joints: Vec<usize>,
    },
    /// Joint-limit avoidance: every listed joint with finite limits becomes an active row
    /// when it is within `margin` of a limit, commanded back towards the margin boundary.
    JointLimitAvoidance {
        /// Watched joints.
        joints: Vec<usize>,
        /// Distance from the limit at which a joint's row activates [rad or m].
        margin: f64,
    },
}

impl TaskSpace {
    /// Number of task rows (axes or joints).
    pub fn rows(&self) -> usize {
        match self {
            TaskSpace::Pose { mask, .. } => mask.iter().filter(|&&m| m).count(),
            TaskSpace::Position { mask, .. } | TaskSpace::Orientation { mask, .. } => {
                mask.iter().filter(|&&m| m).count()
            }
            TaskSpace::JointPosture { joints } | TaskSpace::JointLimitAvoidance { joints, .. } => {
                joints.len()
            }
        }
    }

    /// The six frame axes (x, y, z, rx, ry, rz) this task controls; None for joint tasks.
    pub fn frame_axes(&self) -> Option<(usize, [bool; 6])> {
        match self {
            TaskSpace::Pose { frame, mask } => Some((*frame, *mask)),
            TaskSpace::Position { frame, mask } => {
                Some((*frame, [mask[0], mask[1], mask[2], false, false, false]))
            }
            TaskSpace::Orientation { frame, mask } => {
                Some((*frame, [false, false, false, mask[0], mask[1], mask[2]]))
            }
            _ => None,
        }
    }
}

/// Gains of one task: ẍ_cmd = ẍ_d + K_D(ẋ_d − ẋ) + K_P e per axis. Frame tasks use all
/// six (linear x, y, z then angular); joint tasks use element 0 for every joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGains {
    /// Stiffness K_P [1/s²].
    pub kp: [f64; 6],
    /// Damping K_D [1/s].
    pub kd: [f64; 6],
}

impl TaskGains {
    /// Critically damped gains of stiffness `kp` on every axis (K_D = 2√K_P).
    pub fn critically_damped(kp: f64) -> Self {
        TaskGains {
            kp: [kp; 6],
            kd: [2.0 * kp.sqrt(); 6],
        }
    }
}

/// One task of the hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSpec {
    /// Name (FMU variables are prefixed with it: `left_tool.p_d[1]`).
    pub name: String,
    /// What it controls.
    pub space: TaskSpace,
    /// Gains.
    pub gains: TaskGains,
    /// Weight within its level (rows scaled by √weight; only matters when the level's
    /// tasks conflict, where the level then minimises the weighted error).
    pub weight: f64,
}

/// A strict hierarchy: `levels[0]` has the highest priority.
#[derive(Clone, Debug, PartialEq)]
pub struct HierarchySpec {
    /// Tasks of each level.
    pub levels: Vec<Vec<TaskSpec>>,
}

/// Why a hierarchy cannot be used, naming the task or level at fault.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum HierarchyError {
    /// No levels at all, or an empty level.
    #[error("level {level}: a level needs at least one task")]
    EmptyLevel {
        /// 1-based level.
        level: usize,
    },
    /// The hierarchy has no level.
    #[error("the hierarchy has no level")]
    NoLevels,
    /// Two tasks share a name.
    #[error("task `{0}`: the name is used twice")]
    DuplicateName(String),
    /// A name that cannot prefix FMU variables.
    #[error("task `{0}`: names use letters, digits and underscores and start with a letter")]
    BadName(String),
    /// A frame index beyond the model's frames.
    #[error("task `{task}`: frame {frame} does not exist (the model has {frames} frames)")]
    UnknownFrame {
        /// Task name.
        task: String,
        /// Frame index.
        frame: usize,
        /// Number of frames.
        frames: usize,
    },
    /// A joint index beyond the model's joints, or listed twice.
    #[error("task `{task}`: joint {joint} does not exist or is listed twice (the model has {joints} joints)")]
    BadJoint {
        /// Task name.
        task: String,
        /// Joint index.
        joint: usize,
        /// Number of joints.
        joints: usize,
    },
    /// A task with no row (empty mask or joint list).
    #[error("task `{0}`: controls no axis or joint")]
    NoRows(String),
    /// Gains, weight or margin out of range.
    #[error("task `{task}`: {what}")]
    BadValue {
        /// Task name.
        task: String,
        /// What is wrong.
        what: &'static str,
    },
}

/// True if `name` can prefix FMU variable names (`[A-Za-z][A-Za-z0-9_]*`).
pub fn is_valid_task_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl TaskSpec {
    /// Check gains and weight of this task (also used when gains are tuned at run time).
    pub fn validate_values(&self) -> Result<(), HierarchyError> {
        let bad = |what| {
            Err(HierarchyError::BadValue {
                task: self.name.clone(),
                what,
            })
        };
        let gains = self.gains.kp.iter().chain(&self.gains.kd);
        if gains.clone().any(|g| !g.is_finite() || *g < 0.0) {
            return bad("gains kp and kd must be finite and non-negative");
        }
        if !(self.weight.is_finite() && self.weight > 0.0) {
            return bad("weight must be positive and finite");
        }
        if let TaskSpace::JointLimitAvoidance { margin, .. } = self.space {
            if !(margin.is_finite() && margin > 0.0) {
                return bad("margin must be positive and finite");
            }
        }
        Ok(())
    }
}

impl HierarchySpec {
    /// Row count of each level.
    pub fn level_rows(&self) -> Vec<usize> {
        self.levels
            .iter()
            .map(|level| level.iter().map(|task| task.space.rows()).sum())
            .collect()
    }

    /// Every task, level by level.
    pub fn tasks(&self) -> impl Iterator<Item = &TaskSpec> {
        self.levels.iter().flatten()
    }

    /// Check the hierarchy against a model with `joints` joints and `frames` frames.
    pub fn validate(&self, joints: usize, frames: usize) -> Result<(), HierarchyError> {
        if self.levels.is_empty() {
            return Err(HierarchyError::NoLevels);
        }
        let mut names: Vec<&str> = Vec::new();
        for (index, level) in self.levels.iter().enumerate() {
            if level.is_empty() {
                return Err(HierarchyError::EmptyLevel { level: index + 1 });
            }
            for task in level {
                if !is_valid_task_name(&task.name) {
                    return Err(HierarchyError::BadName(task.name.clone()));
                }
                if names.contains(&task.name.as_str()) {
                    return Err(HierarchyError::DuplicateName(task.name.clone()));
                }
                names.push(&task.name);
                if let Some((frame, _)) = task.space.frame_axes() {
                    if frame >= frames {
                        return Err(HierarchyError::UnknownFrame {
                            task: task.name.clone(),
                            frame,
                            frames,
                        });
                    }
                }
                if let TaskSpace::JointPosture { joints: list }
                | TaskSpace::JointLimitAvoidance { joints: list, .. } = &task.space
                {
                    for (position, &joint) in list.iter().enumerate() {
                        if joint >= joints || list[..position].contains(&joint) {
                            return Err(HierarchyError::BadJoint {
                                task: task.name.clone(),
                                joint,
                                joints,
                            });
                        }
                    }
                }
                if task.space.rows() == 0 {
                    return Err(HierarchyError::NoRows(task.name.clone()));
                }
                task.validate_values()?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(name: &str, space: TaskSpace) -> TaskSpec {
        TaskSpec {
            name: name.to_owned(),
            space,
            gains: TaskGains::critically_damped(100.0),
            weight: 1.0,
        }
    }

    #[test]
    fn validation_names_the_task_at_fault() {
        let good = HierarchySpec {
            levels: vec![
                vec![task(
                    "hand",
                    TaskSpace::Pose {
                        frame: 0,
                        mask: [true; 6],
                    },
                )],
                vec![task(
                    "posture",
                    TaskSpace::JointPosture {
                        joints: vec![0, 1, 2],
                    },
                )],
            ],
        };
        assert_eq!(good.validate(3, 1), Ok(()));
        assert_eq!(good.level_rows(), vec![6, 3]);
        let error = good.validate(3, 0).expect_err("no frame");
        assert!(error.to_string().contains("`hand`"), "{error}");
        let error = good.validate(2, 1).expect_err("joint 2 missing");
        assert!(error.to_string().contains("`posture`"), "{error}");
        let mut duplicate = good.clone();
        duplicate.levels[1][0].name = "hand".to_owned();
        assert_eq!(
            duplicate.validate(3, 1),
            Err(HierarchyError::DuplicateName("hand".to_owned()))
        );
        let mut bad_gain = good.clone();
        bad_gain.levels[0][0].gains.kp[2] = f64::NAN;
        assert!(bad_gain.validate(3, 1).is_err());
        let mut empty = good.clone();
        empty.levels.push(Vec::new());
        assert_eq!(
            empty.validate(3, 1),
            Err(HierarchyError::EmptyLevel { level: 3 })
        );
        let mut bad_name = good;
        bad_name.levels[0][0].name = "left tool".to_owned();
        assert!(bad_name.validate(3, 1).is_err());
    }
}
