//! Forward dynamics of the robot with viscous joint friction and a point payload at the tip:
//! q̈ = (M + m JₚᵀJₚ)⁻¹ (τ − c − g − F q̇ − m Jₚᵀ(J̇ₚq̇ − g₀)), solved by Cholesky; without
//! a payload, the model's own forward dynamics q̈ = FD(q, q̇, τ − F q̇).

use fmu::ModelError;
use nalgebra::{Cholesky, SMatrix, SVector};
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

/// q̈ of the robot `model` at (q, q̇) under τ, friction and payload (equation in the module doc).
pub fn forward_dynamics<const N: usize, R: RobotModel<N>>(
    model: &R,
    q: &[f64; N],
    dq: &[f64; N],
    tau: &[f64; N],
    friction: &[f64; N],
    payload: &Payload,
    qdd: &mut [f64; N],
) -> Result<(), ModelError> {
    if payload.mass == 0.0 {
        // No payload: the generated forward dynamics (sparse LᵀDL along the tree) with
        // the friction torque subtracted, q̈ = FD(q, q̇, τ − F q̇).
        let mut applied = *tau;
        for ((t, f), v) in applied.iter_mut().zip(friction).zip(dq) {
            *t -= f * v;
        }
        model.forward_dynamics(q, dq, &applied, qdd);
        return if qdd.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(ModelError::NonFinite {
                quantity: "joint acceleration",
            })
        };
    }
    let mut terms = Terms::<N>::default();
    model.terms(q, dq, &mut terms);
    let (mass, force) = mass_matrix_and_forces(&terms, R::GRAVITY, dq, tau, friction, payload);
    let cholesky = Cholesky::new(mass).ok_or(ModelError::Numerical {
        reason: "mass matrix is not positive definite",
    })?;
    let solution = cholesky.solve(&force);
    for (o, s) in qdd.iter_mut().zip(solution.iter()) {
        *o = *s;
    }
    if qdd.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            quantity: "joint acceleration",
        })
    }
}
