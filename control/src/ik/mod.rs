//! Inverse kinematics: the closed-form planar 2-link solution, Newton iterations with
//! the damped pseudo-inverse and step halving, and resolved motion rate control.

mod newton_damped_least_squares;
mod resolved_motion_rate;
mod two_link_closed_form;

pub use newton_damped_least_squares::{
    newton_damped_least_squares, IkOptions, IkOutcome, IkStatus, IkTarget,
};
pub use resolved_motion_rate::resolved_motion_rate;
pub use two_link_closed_form::{two_link_inverse_kinematics, Elbow};
