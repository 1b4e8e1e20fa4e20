//! Every model term as scalars: the output of `derive` and the input of `emit`.
//!
//! Generic over the scalar so the same derivation yields symbolic expressions (for
//! code generation) or numbers (for cross-checks).

/// The kinematic terms of one task frame, column-major.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameExprs<S> {
    /// Frame origin p(q) in the base frame.
    pub position: [S; 3],
    /// Frame rotation R(q), `rotation[col][row]`.
    pub rotation: [[S; 3]; 3],
    /// Geometric Jacobian, `jacobian[col][row]`, linear rows first (n columns; columns of
    /// joints not supporting the frame are zero).
    pub jacobian: Vec<[S; 6]>,
    /// J̇(q, q̇), `jacobian_derivative[col][row]`.
    pub jacobian_derivative: Vec<[S; 6]>,
    /// J̇q̇: the frame's classical acceleration at q̈ = 0.
    pub jacobian_dot_qdot: [S; 6],
}

/// All kinematic and dynamic terms of a tree with `n` joints, column-major. The
/// single-frame fields (`position` … `jacobian_dot_qdot`) are those of the primary
/// frame, `frames[0]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelExprs<S> {
    /// Tip position p(q) in the base frame.
    pub position: [S; 3],
    /// Tip rotation R(q), column-major: `rotation[col][row]`.
    pub rotation: [[S; 3]; 3],
    /// Geometric Jacobian, `jacobian[col][row]`, linear rows first (n columns).
    pub jacobian: Vec<[S; 6]>,
    /// J̇(q, q̇), `jacobian_derivative[col][row]`.
    pub jacobian_derivative: Vec<[S; 6]>,
    /// J̇q̇: tip classical acceleration at q̈ = 0.
    pub jacobian_dot_qdot: [S; 6],
    /// Mass matrix M(q), `mass_matrix[col][row]`, n×n.
    pub mass_matrix: Vec<Vec<S>>,
    /// c(q, q̇) = C(q, q̇) q̇.
    pub coriolis: Vec<S>,
    /// g(q).
    pub gravity: Vec<S>,
    /// Every task frame's terms (the first is the primary frame above).
    pub frames: Vec<FrameExprs<S>>,
    /// Inverse dynamics τ = M q̈ + c + g at the inputs' q̈ (RNEA).
    pub inverse_dynamics: Vec<S>,
    /// Forward dynamics q̈ = M⁻¹(τ − c − g) at the inputs' τ (sparse LᵀDL of M).
    pub forward_dynamics: Vec<S>,
}
