//! Test helpers: an analytic planar n-R robot model and a fixed-step RK4 plant.
#![allow(dead_code)]

pub mod closed_loop;
pub mod energy;
pub mod planar_chain;
pub mod rk4_plant;
