//! Multi-task controller FMU: the strict task hierarchy of crate `control`
//! ([`control::MultiTaskController`]) on the whole-tree model generated for the frames
//! of a task file (build.rs), exported as an FMI 2.0 Co-Simulation FMU through the `fmu`
//! layer. The hierarchy is fixed at build time; its shape is the variable table
//! ([`hierarchy_variables`]), one group of variables per task, named after it.

pub mod hierarchy_model;
pub mod hierarchy_variables;

/// The generated robot module (`DOF`, `FRAMES`, `Model: TreeModel<DOF, FRAMES>`, …).
#[allow(clippy::all, missing_docs)]
pub mod robot {
    include!(concat!(env!("OUT_DIR"), "/robot.rs"));
}

/// The hierarchy of the task file (`hierarchy_spec()`, `FRAME_LINKS`, `DAMPING`).
#[allow(clippy::all, missing_docs)]
pub mod spec {
    include!(concat!(env!("OUT_DIR"), "/hierarchy_spec.rs"));
}

/// Model name, identifier, GUID and model source written by build.rs.
pub mod config {
    include!(concat!(env!("OUT_DIR"), "/hierarchy_config.rs"));
}

pub use hierarchy_model::HierarchyModel;

fmu::export_fmi2!(crate::hierarchy_model::HierarchyModel);
