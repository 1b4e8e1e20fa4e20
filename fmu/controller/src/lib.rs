//! Controller FMU: the task-space controller of crate `control` on the robot model
//! generated from the URDF (build.rs), exported as an FMI 2.0 Co-Simulation FMU through
//! the `fmu` layer. This crate is only the variable table ([`controller_variables`]),
//! the codecs mapping FMU values to `control` types ([`signal_mapping`]), and the
//! model that evaluates the controller at communication points ([`controller_model`]),
//! whose FMU state is the controller's own `control::ControllerState`.

pub mod controller_model;
pub mod controller_variables;
pub mod signal_mapping;

/// The generated robot module (`DOF`, `Model: RobotModel<DOF>`, …).
#[allow(clippy::all, missing_docs)]
pub mod robot {
    include!(concat!(env!("OUT_DIR"), "/robot.rs"));
}

/// Model name, identifier, GUID and model source written by build.rs.
pub mod config {
    include!(concat!(env!("OUT_DIR"), "/controller_config.rs"));
}

pub use controller_model::ControllerModel;

fmu::export_fmi2!(crate::controller_model::ControllerModel);
