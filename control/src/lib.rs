//! Task-space (operational-space) control of serial robots, generic over
//! [`robot_model::RobotModel`]; knows nothing of FMI.
//!
//! Equations cite the lecture notes in `shared/seeds/` by file and section title:
//! seed 000 (Haddadin, "Task Space Modeling and Control"), seed 001 ("Cartesian Space
//! Control"), seed 002 ("Operational Space PD / Inverse Dynamics Control"), seed 004
//! ("Operational Space Control", IK and resolved motion rate control). A newcomer's
//! overview is `docs/control.md`.
//!
//! The entry point is [`Controller`]: parameters [`Params`], signals [`Inputs`] /
//! [`Outputs`], one allocation-free [`Controller::step`] per sample. Several tasks in a
//! strict priority order (a task hierarchy on a whole tree): [`MultiTaskController`].

pub mod cholesky;
pub mod damped_least_squares;
pub mod damped_pseudo_inverse;
mod encoding;
pub mod error;
mod finite_values;
pub mod gram_matrix;
pub mod ik;
pub mod integrators;
pub mod io;
pub mod jacobi_eigen;
pub mod laws;
pub mod limits;
pub mod multi_task_controller;
pub mod nullspace_projection;
pub mod operational_space_inertia;
pub mod orientation_error;
pub mod params;
pub mod prioritized_operational_space;
pub mod quaternion;
pub mod reference;
pub mod single_frame_tree;
pub mod task_hierarchy;

mod controller;

pub use controller::{Controller, ControllerState, ControllerStateRecord, MotionStartRecord};
pub use error::ControlError;
pub use io::{Inputs, Outputs};
pub use multi_task_controller::{
    MultiTaskController, MultiTaskOutputs, MultiTaskParams, MultiTaskState, MultiTaskStateRecord,
    TaskError, TaskReference,
};
pub use params::{Law, NullProjector, Params, ReferenceKind, TaskKind};
pub use prioritized_operational_space::{LevelDamping, LevelReport, PrioritizedOperationalSpace};
pub use single_frame_tree::SingleFrameTree;
pub use task_hierarchy::{HierarchyError, HierarchySpec, TaskGains, TaskSpace, TaskSpec};
