//! Plant FMU: the rigid-body dynamics of the robot generated from the URDF (build.rs),
//! q̈ = M⁻¹(τ − c − g − F q̇) with a point payload at the tip, integrated by RK4 sub-steps
//! inside `fmi2DoStep`, exported through the `fmu` layer.

pub mod forward_dynamics;
pub mod plant_model;
pub mod plant_variables;
pub mod rk4;
pub mod rotation_to_quaternion;

/// The generated robot module (`DOF`, `Model: RobotModel<DOF>`, …).
#[allow(clippy::all, missing_docs)]
pub mod robot {
    include!(concat!(env!("OUT_DIR"), "/robot.rs"));
}

/// Model identifier, GUID and model source written by build.rs.
pub mod config {
    include!(concat!(env!("OUT_DIR"), "/plant_config.rs"));
}

pub use plant_model::PlantModel;

fmu::export_fmi2!(crate::plant_model::PlantModel);
