//! Runs the rigid-body algorithms on a tree to fill every term of [`ModelExprs`]:
//! numerically with `f64`, or as expressions with symbolic scalars.

use crate::algorithm::jacobian_derivative::{
    frame_accelerations_with_checked_length, velocities_with_checked_length,
};
use crate::algorithm::rnea::newton_euler;
use crate::algorithm::{
    articulated_body_forward_dynamics, check_length, forward_dynamics, forward_kinematics,
    gravity as gravity_torques, jacobian, jacobian_derivative, mass_matrix, solve_mass_matrix,
    AlgorithmError, ChainModel, Configuration,
};
use crate::{FrameExprs, ModelExprs, Scalar};
use symbolic::{with_graph, Expr, Graph};
use urdf_model::Chain;

/// All terms at (q, q̇), with inverse dynamics at q̈ = 0 and forward dynamics at τ = 0
/// (see [`derive_dynamics`] for other q̈, τ).
pub fn derive<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    gravity: [f64; 3],
) -> Result<ModelExprs<S>, AlgorithmError> {
    let zeros = vec![S::zero(); chain.dof()];
    derive_dynamics(chain, q, dq, &zeros, &zeros, gravity)
}

/// All terms at (q, q̇): every frame's FK, J, J̇, J̇q̇; M (CRBA), c = RNEA(q, q̇, 0, 0),
/// g from composite first moments (equal to RNEA(q, 0, 0, g)); ID = RNEA(q, q̇, q̈, g) and
/// FD = M⁻¹(τ − RNEA(q, q̇, 0, g)).
pub fn derive_dynamics<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    ddq: &[S],
    tau: &[S],
    gravity: [f64; 3],
) -> Result<ModelExprs<S>, AlgorithmError> {
    check_length("q", q, chain.dof())?;
    check_length("dq", dq, chain.dof())?;
    check_length("ddq", ddq, chain.dof())?;
    check_length("tau", tau, chain.dof())?;
    Ok(derive_with_checked_lengths(chain, q, dq, ddq, tau, gravity))
}

/// The symbolic model: a graph with variables `q[i]`, `dq[i]`, `ddq[i]` (inverse
/// dynamics), `tau[i]` (forward dynamics) and every term built in it.
pub fn derive_symbolic(chain: &Chain, gravity: [f64; 3]) -> (Graph, ModelExprs<Expr>) {
    let mut graph = Graph::new();
    let n = chain.dof();
    let mut variables = |name: &str| -> Vec<Expr> {
        (0..n)
            .map(|i| graph.variable(&format!("{name}[{i}]")))
            .collect()
    };
    let q = variables("q");
    let dq = variables("dq");
    let ddq = variables("ddq");
    let tau = variables("tau");
    let mut exprs = with_graph(&mut graph, || {
        derive_with_checked_lengths(chain, &q, &dq, &ddq, &tau, gravity)
    });
    // FD by whichever algorithm costs fewer operations for this robot (docs/codegen.md):
    // CRBA + LᵀDL (built above) or ABA, both in the same graph (shared sin/cos).
    let aba = with_graph(&mut graph, || {
        let model = ChainModel::new(chain);
        let config = Configuration::with_checked_length(&model, &q);
        articulated_body_forward_dynamics(&config, &dq, &tau, gravity)
    });
    if let Ok(aba) = aba {
        let cost = |outputs: &[Expr]| graph.schedule(outputs).op_count().total;
        if cost(&aba) < cost(&exprs.forward_dynamics) {
            exprs.forward_dynamics = aba;
        }
    }
    (graph, exprs)
}

/// Which algorithm [`derive_symbolic`] chose for forward dynamics, with both operation
/// counts: (`"aba"` or `"crba+ltdl"`, LᵀDL ops, ABA ops).
pub fn forward_dynamics_choice(chain: &Chain, gravity: [f64; 3]) -> (&'static str, usize, usize) {
    let n = chain.dof();
    let mut graph = Graph::new();
    let mut variables = |name: &str| -> Vec<Expr> {
        (0..n)
            .map(|i| graph.variable(&format!("{name}[{i}]")))
            .collect()
    };
    let (q, dq, tau) = (variables("q"), variables("dq"), variables("tau"));
    let (ltdl, aba) = with_graph(&mut graph, || {
        let model = ChainModel::new(chain);
        let config = Configuration::with_checked_length(&model, &q);
        (
            forward_dynamics(&config, &dq, &tau, gravity),
            articulated_body_forward_dynamics(&config, &dq, &tau, gravity),
        )
    });
    let cost = |outputs: &[Expr]| graph.schedule(outputs).op_count().total;
    match (ltdl, aba) {
        (Ok(ltdl), Ok(aba)) => {
            let (l, a) = (cost(&ltdl), cost(&aba));
            (if a < l { "aba" } else { "crba+ltdl" }, l, a)
        }
        _ => ("crba+ltdl", 0, 0),
    }
}

/// [`derive_dynamics`] for inputs of the chain's length.
fn derive_with_checked_lengths<S: Scalar>(
    chain: &Chain,
    q: &[S],
    dq: &[S],
    ddq: &[S],
    tau: &[S],
    gravity: [f64; 3],
) -> ModelExprs<S> {
    let model = ChainModel::new(chain);
    let config = Configuration::with_checked_length(&model, q);
    let kinematics = forward_kinematics(&config);
    let velocities = velocities_with_checked_length(&config, &kinematics, dq);
    let accelerations = frame_accelerations_with_checked_length(&config, &kinematics, dq);
    let zeros = vec![S::zero(); q.len()];
    let frames: Vec<FrameExprs<S>> = kinematics
        .frames
        .iter()
        .zip(accelerations)
        .enumerate()
        .map(|(f, (pose, acceleration))| FrameExprs {
            position: pose.translation.0,
            rotation: [0, 1, 2].map(|col| pose.rotation.column(col).0),
            jacobian: jacobian(&config, &kinematics, f),
            jacobian_derivative: jacobian_derivative(&config, &kinematics, &velocities, f),
            jacobian_dot_qdot: acceleration,
        })
        .collect();
    let primary = frames.first().cloned().unwrap_or_else(|| FrameExprs {
        position: [S::zero(); 3],
        rotation: std::array::from_fn(|c| {
            std::array::from_fn(|r| S::constant(f64::from(u8::from(r == c))))
        }),
        jacobian: vec![[S::zero(); 6]; q.len()],
        jacobian_derivative: vec![[S::zero(); 6]; q.len()],
        jacobian_dot_qdot: [S::zero(); 6],
    });
    // c before M: the emitter writes nodes in the order they are built, and c's body
    // forces read each body's velocity-product operator, which the forward pass (built
    // with J̇q̇ just above) computes; building M in between kept those values live across
    // all of M's statements (iCub's tree_terms: 24,508 instructions per call with M built
    // first, 22,686 with c first; docs/benchmarks.md).
    let coriolis = newton_euler(&config, dq, &zeros, [0.0; 3]);
    let mass = mass_matrix(&config);
    let bias = newton_euler(&config, dq, &zeros, gravity);
    let rhs: Vec<S> = tau.iter().zip(&bias).map(|(&t, &b)| t - b).collect();
    let parents: Vec<Option<usize>> = chain.joints.iter().map(|j| j.parent).collect();
    ModelExprs {
        position: primary.position,
        rotation: primary.rotation,
        jacobian: primary.jacobian,
        jacobian_derivative: primary.jacobian_derivative,
        jacobian_dot_qdot: primary.jacobian_dot_qdot,
        forward_dynamics: solve_mass_matrix(&parents, mass.clone(), rhs),
        mass_matrix: mass,
        coriolis,
        gravity: gravity_torques(&config, &kinematics, gravity),
        inverse_dynamics: newton_euler(&config, dq, ddq, gravity),
        frames,
    }
}
