//! Shared helpers of the task-hierarchy tests: hierarchies, random states, task rows.
#![allow(dead_code)]

use control::{HierarchySpec, TaskGains, TaskReference, TaskSpace, TaskSpec};
use nalgebra::DMatrix;
use robot_model::TreeTerms;

/// A small deterministic generator (xorshift64*), so the tests need no extra crate.
pub struct XorShift(pub u64);

impl XorShift {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        let mut x = self.0 ^ 0x9e37_79b9_7f4a_7c15;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−a, a).
    pub fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.uniform() - 1.0)
    }
}

pub fn pose(frame: usize, mask: [bool; 6]) -> TaskSpace {
    TaskSpace::Pose { frame, mask }
}
pub fn position(frame: usize, mask: [bool; 3]) -> TaskSpace {
    TaskSpace::Position { frame, mask }
}
pub fn orientation(frame: usize, mask: [bool; 3]) -> TaskSpace {
    TaskSpace::Orientation { frame, mask }
}
pub fn posture(joints: &[usize]) -> TaskSpace {
    TaskSpace::JointPosture {
        joints: joints.to_vec(),
    }
}

/// A hierarchy of named tasks, K_P = 100 critically damped, weights 1, 2, 3, … within a level.
pub fn spec(levels: Vec<Vec<(&str, TaskSpace)>>) -> HierarchySpec {
    HierarchySpec {
        levels: levels
            .into_iter()
            .map(|level| {
                level
                    .into_iter()
                    .enumerate()
                    .map(|(i, (name, space))| TaskSpec {
                        name: name.to_owned(),
                        space,
                        gains: TaskGains::critically_damped(100.0),
                        weight: 1.0 + i as f64,
                    })
                    .collect()
            })
            .collect(),
    }
}

/// A random reference for any task kind.
pub fn random_reference<const N: usize>(rng: &mut XorShift) -> TaskReference<N> {
    let quat = [
        rng.symmetric(1.0),
        rng.symmetric(1.0),
        rng.symmetric(1.0),
        rng.symmetric(1.0),
    ];
    TaskReference {
        position: std::array::from_fn(|_| rng.symmetric(1.0)),
        quat: if quat.iter().map(|v| v * v).sum::<f64>() > 1e-3 {
            quat
        } else {
            [1.0, 0.0, 0.0, 0.0]
        },
        twist: std::array::from_fn(|_| rng.symmetric(0.5)),
        acceleration: std::array::from_fn(|_| rng.symmetric(2.0)),
        joint_position: std::array::from_fn(|_| rng.symmetric(1.0)),
        joint_velocity: std::array::from_fn(|_| rng.symmetric(0.5)),
        joint_acceleration: std::array::from_fn(|_| rng.symmetric(2.0)),
    }
}

/// The unscaled task rows of one level (rows × N), rebuilt from the model terms.
pub fn task_rows<const N: usize, const F: usize>(
    level: &[TaskSpec],
    terms: &TreeTerms<N, F>,
) -> DMatrix<f64> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for task in level {
        match &task.space {
            TaskSpace::JointPosture { joints } | TaskSpace::JointLimitAvoidance { joints, .. } => {
                for &joint in joints {
                    let mut row = vec![0.0; N];
                    row[joint] = 1.0;
                    rows.push(row);
                }
            }
            space => {
                let (frame, mask) = space.frame_axes().expect("a frame task");
                for axis in (0..6).filter(|&a| mask[a]) {
                    rows.push((0..N).map(|j| terms.jacobians[frame][j][axis]).collect());
                }
            }
        }
    }
    DMatrix::from_fn(rows.len(), N, |r, c| rows[r][c])
}
