//! The control laws, one per file. Each returns the joint torque of its law *without*
//! the nullspace, joint-limit and saturation stages, which the controller adds.
//! Gravity g and Coriolis c arrive already switched off (zero) when compensation is off.

mod cartesian_pd_gravity;
mod cartesian_pd_joint_damping;
mod joint_computed_torque;
mod joint_pd_gravity;
mod operational_space_inverse_dynamics;
mod resolved_acceleration;

pub use cartesian_pd_gravity::cartesian_pd_gravity;
pub use cartesian_pd_joint_damping::cartesian_pd_joint_damping;
pub use joint_computed_torque::joint_computed_torque;
pub use joint_pd_gravity::joint_pd_gravity;
pub use operational_space_inverse_dynamics::{
    operational_space_inverse_dynamics, operational_space_inverse_dynamics_with_posture,
};
pub use resolved_acceleration::resolved_acceleration;

use nalgebra::Vector6;

/// Task acceleration command v = ẍ_d + K_D ė + K_P e (seed 001 "Computed torque in
/// Cartesian space": v = p̈ᵈ + K_p(pᵈ − p) + K_d(ṗᵈ − ṗ)), per axis.
pub fn task_acceleration_command(
    desired_acceleration: &Vector6<f64>,
    error: &Vector6<f64>,
    error_rate: &Vector6<f64>,
    kp: &Vector6<f64>,
    kd: &Vector6<f64>,
) -> Vector6<f64> {
    desired_acceleration + kd.component_mul(error_rate) + kp.component_mul(error)
}
