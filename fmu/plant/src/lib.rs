//! Plant FMU: the robot generated from the URDF (build.rs) as a real robot for
//! model-in-the-loop validation — (M + armature) q̈ = sat(τ) − c − g − friction (viscous,
//! Coulomb/stiction) with optional hard stops, body mass/inertia mismatch and a tip payload,
//! integrated by Dormand–Prince 5 sub-steps inside `fmi2DoStep`; q, q̇ measured with Gaussian noise,
//! encoder quantisation and delays; exported through the `fmu` layer.

pub mod body_parameters;
pub mod coulomb_friction;
pub mod crba;
pub mod delay_line;
pub mod forward_dynamics;
pub mod joint_transform;
pub mod plant_model;
pub mod plant_variables;
pub mod rnea;
pub mod sensor_noise;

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
