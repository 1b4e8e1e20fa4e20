//! Runs the rigid-body algorithms on a chain to fill every term of [`ModelExprs`]:
//! numerically with `f64`, or as expressions with symbolic scalars.

use crate::algorithm::{
    chain_velocities, coriolis, forward_kinematics, gravity as gravity_torques, jacobian,
    jacobian_derivative, jacobian_dot_qdot, mass_matrix, AlgorithmError, ChainModel, Configuration,
};
use crate::{ModelExprs, Scalar};
use urdf_model::Chain;

/// All terms at (q, q̇): FK, J, J̇, J̇q̇, M (CRBA), c = RNEA(q, q̇, 0, 0), g = RNEA(q, 0, 0, g).
pub fn derive<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    gravity: [f64; 3],
) -> Result<ModelExprs<S>, AlgorithmError> {
    let model = ChainModel::new(chain);
    let config = Configuration::new(&model, q)?;
    let kinematics = forward_kinematics(&config);
    let velocities = chain_velocities(&config, &kinematics, dq)?;
    let tip = kinematics.tip;
    Ok(ModelExprs {
        position: tip.translation.0,
        rotation: [0, 1, 2].map(|col| tip.rotation.column(col).0),
        jacobian: jacobian(&config, &kinematics),
        jacobian_derivative: jacobian_derivative(&config, &kinematics, &velocities),
        jacobian_dot_qdot: jacobian_dot_qdot(&config, &velocities),
        mass_matrix: mass_matrix(&config),
        coriolis: coriolis(&config, dq)?,
        gravity: gravity_torques(&config, gravity),
    })
}
