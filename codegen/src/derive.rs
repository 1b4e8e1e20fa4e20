//! Runs the rigid-body algorithms on a chain to fill every term of [`ModelExprs`]:
//! numerically with `f64`, or as expressions with symbolic scalars.

use crate::algorithm::jacobian_derivative::{
    tip_acceleration_with_checked_length, velocities_with_checked_length,
};
use crate::algorithm::rnea::newton_euler;
use crate::algorithm::{
    check_length, forward_kinematics, gravity as gravity_torques, jacobian, jacobian_derivative,
    mass_matrix, AlgorithmError, ChainModel, Configuration,
};
use crate::{ModelExprs, Scalar};
use symbolic::{with_graph, Expr, Graph};
use urdf_model::Chain;

/// All terms at (q, q̇): FK, J, J̇, J̇q̇, M (CRBA), c = RNEA(q, q̇, 0, 0), g from
/// composite first moments (equal to RNEA(q, 0, 0, g)).
pub fn derive<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    gravity: [f64; 3],
) -> Result<ModelExprs<S>, AlgorithmError> {
    check_length("q", q, chain.dof())?;
    check_length("dq", dq, chain.dof())?;
    Ok(derive_with_checked_lengths(chain, q, dq, gravity))
}

/// The symbolic model: a graph with variables `q[i]`, `dq[i]` and every term built in it.
pub fn derive_symbolic(chain: &Chain, gravity: [f64; 3]) -> (Graph, ModelExprs<Expr>) {
    let mut graph = Graph::new();
    let n = chain.dof();
    let q: Vec<Expr> = (0..n).map(|i| graph.variable(&format!("q[{i}]"))).collect();
    let dq: Vec<Expr> = (0..n)
        .map(|i| graph.variable(&format!("dq[{i}]")))
        .collect();
    let exprs = with_graph(&mut graph, || {
        derive_with_checked_lengths(chain, &q, &dq, gravity)
    });
    (graph, exprs)
}

/// [`derive`] for `q` and `dq` of the chain's length.
fn derive_with_checked_lengths<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    gravity: [f64; 3],
) -> ModelExprs<S> {
    let model = ChainModel::new(chain);
    let config = Configuration::with_checked_length(&model, q);
    let kinematics = forward_kinematics(&config);
    let velocities = velocities_with_checked_length(&config, &kinematics, dq);
    let zeros = vec![S::zero(); q.len()];
    let tip = kinematics.tip;
    ModelExprs {
        position: tip.translation.0,
        rotation: [0, 1, 2].map(|col| tip.rotation.column(col).0),
        jacobian: jacobian(&config, &kinematics),
        jacobian_derivative: jacobian_derivative(&config, &kinematics, &velocities),
        jacobian_dot_qdot: tip_acceleration_with_checked_length(&config, &kinematics, dq),
        mass_matrix: mass_matrix(&config),
        coriolis: newton_euler(&config, dq, &zeros, [0.0; 3]),
        gravity: gravity_torques(&config, &kinematics, gravity),
    }
}
