//! Output and input limits: torque saturation, torque-rate limit, task-error clipping
//! and the repulsive term near joint position limits.

mod error_clipping;
mod joint_limit_repulsion;
mod torque_rate_limit;
mod torque_saturation;

pub use error_clipping::clip_norm;
pub use joint_limit_repulsion::joint_limit_repulsion;
pub use torque_rate_limit::limit_torque_rate;
pub use torque_saturation::saturate_torque;
