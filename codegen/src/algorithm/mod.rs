//! Rigid-body algorithms on a kinematic tree ([`urdf_model::Chain`]), generic over
//! [`crate::Scalar`]: run on `f64` they evaluate the model, run on symbolic scalars they
//! build the expressions that `emit` turns into code.
//!
//! Start from [`ChainModel::new`] (the chain's constants as scalars) and
//! [`Configuration::new`] (the joint transforms at q); every algorithm takes these.

pub mod aba;
pub mod base_parameters;
pub mod body_accelerations;
pub mod chain_model;
pub mod crba;
pub mod forward_dynamics;
pub mod forward_kinematics;
pub mod gravity;
pub mod jacobian;
pub mod jacobian_derivative;
pub mod joint_transform;
pub mod rnea;
pub mod spatial;

pub use aba::{articulated_body_forward_dynamics, ArticulatedInertia};
pub use chain_model::{ChainModel, Configuration, FrameModel, JointModel};
pub use crba::mass_matrix;
pub use forward_dynamics::{forward_dynamics, solve_mass_matrix};
pub use forward_kinematics::{forward_kinematics, Kinematics};
pub use gravity::gravity;
pub use jacobian::jacobian;
pub use jacobian_derivative::{
    chain_velocities, jacobian_derivative, jacobian_dot_qdot, ChainVelocities,
};
pub use rnea::{coriolis, inverse_dynamics};

use thiserror::Error;

/// Why an algorithm could not run on its inputs.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum AlgorithmError {
    /// A joint-space vector does not have one entry per degree of freedom.
    #[error("{what} has {found} entries but the chain has {expected} degrees of freedom")]
    Length {
        /// Which input (`q`, `dq`, `ddq`).
        what: &'static str,
        /// The chain's number of degrees of freedom.
        expected: usize,
        /// The input's length.
        found: usize,
    },
}

/// Checks that a joint-space vector has `expected` entries (else [`AlgorithmError::Length`]).
pub fn check_length<T>(
    what: &'static str,
    values: &[T],
    expected: usize,
) -> Result<(), AlgorithmError> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(AlgorithmError::Length {
            what,
            expected,
            found: values.len(),
        })
    }
}
