//! Forward dynamics of the plant: q̈ = (M + diag(armature) + m JₚᵀJₚ)⁻¹ (τ − c − g − F q̇ −
//! m Jₚᵀ(J̇ₚq̇ − g₀)), solved by Cholesky, with M, c, g from the generated model of the URDF
//! or, under model mismatch, from numeric CRBA/RNEA on the scaled bodies (payload lumped in).

use crate::body_parameters::{ChainBody, OriginInertia};
use control::cholesky::CholeskyFactor;
use fmu::ModelError;
use nalgebra::{SMatrix, SVector};
use robot_model::{RobotModel, Terms};

/// A point mass rigidly attached to the tip frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Payload {
    /// Mass [kg] (0: no payload).
    pub mass: f64,
    /// Centre of mass in the tip frame [m].
    pub com: [f64; 3],
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Payload point Jacobian Jₚ = J_v + J_ω × r (r = R c, columns `[col][row]`, 3×N) and its
/// bias acceleration J̇ₚq̇ = a + α × r + ω × (ω × r) at q̈ = 0, from the tip terms.
pub fn payload_jacobian<const N: usize>(
    terms: &Terms<N>,
    dq: &[f64; N],
    com: [f64; 3],
) -> ([[f64; 3]; N], [f64; 3]) {
    let rot = &terms.rotation;
    let r = [0, 1, 2].map(|row| (0..3).map(|col| rot[col][row] * com[col]).sum::<f64>());
    let mut jp = [[0.0; 3]; N];
    let mut omega = [0.0; 3];
    for (k, column) in terms.jacobian.iter().enumerate() {
        let w = [column[3], column[4], column[5]];
        let wr = cross(w, r);
        jp[k] = [column[0] + wr[0], column[1] + wr[1], column[2] + wr[2]];
        for i in 0..3 {
            omega[i] += w[i] * dq[k];
        }
    }
    let jdqd = &terms.jacobian_dot_qdot;
    let alpha_r = cross([jdqd[3], jdqd[4], jdqd[5]], r);
    let centripetal = cross(omega, cross(omega, r));
    let bias = [0, 1, 2].map(|i| jdqd[i] + alpha_r[i] + centripetal[i]);
    (jp, bias)
}

/// Joint-space mass matrix and generalised forces with the payload (M + m JₚᵀJₚ,
/// τ − c − g − F q̇ − m Jₚᵀ(J̇ₚq̇ − g₀)), at the state whose `terms` are given.
pub fn mass_matrix_and_forces<const N: usize>(
    terms: &Terms<N>,
    gravity: [f64; 3],
    dq: &[f64; N],
    tau: &[f64; N],
    friction: &[f64; N],
    payload: &Payload,
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    let mut mass = SMatrix::<f64, N, N>::from_fn(|row, col| terms.mass_matrix[col][row]);
    let mut force = SVector::<f64, N>::from_fn(|i, _| {
        tau[i] - terms.coriolis[i] - terms.gravity[i] - friction[i] * dq[i]
    });
    if payload.mass != 0.0 {
        let (jp, bias) = payload_jacobian(terms, dq, payload.com);
        let a = [0, 1, 2].map(|i| bias[i] - gravity[i]);
        for row in 0..N {
            for col in 0..N {
                mass[(row, col)] +=
                    payload.mass * (0..3).map(|i| jp[row][i] * jp[col][i]).sum::<f64>();
            }
            force[row] -= payload.mass * (0..3).map(|i| jp[row][i] * a[i]).sum::<f64>();
        }
    }
    (mass, force)
}

/// What the plant's equation of motion depends on besides (q, q̇, τ).
#[derive(Clone, Copy, Debug)]
pub struct DynamicsParameters<'a, const N: usize> {
    /// Reflected rotor inertia added to M's diagonal (`armature[i]`) [kg·m²].
    pub armature: [f64; N],
    /// Viscous friction coefficients F (`friction[i]`).
    pub viscous: [f64; N],
    /// Tip payload (used by the generated path; already lumped into `bodies` otherwise).
    pub payload: Payload,
    /// `Some`: scaled bodies (model mismatch) → numeric CRBA and RNEA on them with the
    /// payload lumped in; `None`: the generated model of the URDF.
    pub bodies: Option<(&'a [ChainBody; N], &'a [OriginInertia; N])>,
}

/// M_tot = M(q) + diag(armature) (+ m JₚᵀJₚ) and f = −c − g − F q̇ (− m Jₚᵀ(J̇ₚq̇ − g₀)) at (q, q̇):
/// the single place the rigid-body model is evaluated (the swap point for another
/// dynamics implementation, e.g. generated forward dynamics). The generated path calls the
/// fused `terms` (J, J̇q̇, FK come along but share the trigonometry: 190 ns against 253 ns
/// for separate M, c, g calls, docs/benchmarks.md).
pub fn joint_space_dynamics<const N: usize, R: RobotModel<N>>(
    model: &R,
    parameters: &DynamicsParameters<'_, N>,
    q: &[f64; N],
    dq: &[f64; N],
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    let zero = [0.0; N];
    let (mut mass, mut force) = match parameters.bodies {
        Some((bodies, inertias)) => {
            let transforms = crate::joint_transform::joint_transforms(bodies, q);
            let mass = crate::crba::mass_matrix(bodies, inertias, &transforms);
            let bias = crate::rnea::bias_forces(bodies, inertias, &transforms, R::GRAVITY, dq);
            (mass, SVector::<f64, N>::from_fn(|i, _| -bias[i]))
        }
        None => {
            // The fused terms (one sin/cos per joint, shared subexpressions) beat separate
            // mass_matrix + coriolis + gravity calls even with J, J̇q̇, FK thrown away
            // (docs/benchmarks.md, plant step breakdown).
            let mut terms = Terms::<N>::default();
            model.terms(q, dq, &mut terms);
            mass_matrix_and_forces(&terms, R::GRAVITY, dq, &zero, &zero, &parameters.payload)
        }
    };
    for i in 0..N {
        mass[(i, i)] += parameters.armature[i];
        force[i] -= parameters.viscous[i] * dq[i];
    }
    (mass, force)
}

/// q̈ = M_tot⁻¹ (τ + f) at (q, q̇) (equation of [`joint_space_dynamics`]), by the fixed-size
/// Cholesky of `control::cholesky` (about 4× faster than nalgebra's at 7×7);
/// joints with `held[i]` are locked (q̈_i = 0, the rest solved with M_FF): the stick phase
/// of Coulomb friction. Returns the holding torques (M_tot q̈ − τ − f)_i of the held joints
/// (0 for the others): what friction must supply to keep them still.
pub fn forward_dynamics<const N: usize, R: RobotModel<N>>(
    model: &R,
    parameters: &DynamicsParameters<'_, N>,
    q: &[f64; N],
    dq: &[f64; N],
    tau: &[f64; N],
    held: &[bool; N],
    qdd: &mut [f64; N],
) -> Result<[f64; N], ModelError> {
    let (mass, mut force) = joint_space_dynamics(model, parameters, q, dq);
    for i in 0..N {
        force[i] += tau[i];
    }
    let any_held = held.iter().any(|h| *h);
    let mut reduced = mass;
    let mut rhs = force;
    if any_held {
        for i in (0..N).filter(|i| held[*i]) {
            for k in 0..N {
                reduced[(i, k)] = 0.0;
                reduced[(k, i)] = 0.0;
            }
            reduced[(i, i)] = 1.0;
            rhs[i] = 0.0;
        }
    }
    let cholesky = CholeskyFactor::new(&reduced).ok_or(ModelError::Numerical {
        reason: "mass matrix is not positive definite",
    })?;
    let solution = cholesky.solve(&rhs);
    for (o, s) in qdd.iter_mut().zip(solution.iter()) {
        *o = *s;
    }
    if !qdd.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite {
            quantity: "joint acceleration",
        });
    }
    let mut holding = [0.0; N];
    if any_held {
        let m_qdd = mass * solution;
        for i in (0..N).filter(|i| held[*i]) {
            holding[i] = m_qdd[i] - force[i];
        }
    }
    Ok(holding)
}
