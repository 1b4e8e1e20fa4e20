//! Fixed-step integrators of the second-order system q̈ = a(t, q, q̇), one method per
//! file: the plant FMU's Dormand–Prince 5 and the classical RK4 of the closed-loop tests.
//! Generic over the error the acceleration may return, so the plant passes its FMI model
//! errors through and a test plant an infallible closure.

pub mod dormand_prince;
pub mod rk4;

pub use dormand_prince::dormand_prince_step;
pub use rk4::{rk4_step, rk4_step_in_time};
