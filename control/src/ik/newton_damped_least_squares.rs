//! Numerical inverse kinematics by Newton iterations with the damped pseudo-inverse
//! and step halving (seed 004 "Numerical inverse kinematics"):
//! e_i = x_d − x(q_i), Δq = Jᵀ(JJᵀ + λI)⁻¹ e_i, q_test = q_i + βΔq with β = 1, ½, ¼, …
//! halved while ‖e_test‖ ≥ ‖e_i‖ (so the error decreases at every accepted step).

use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3, Vector6};
use robot_model::{Pose, RobotModel};

use crate::damped_pseudo_inverse::DampedPseudoInverse;
use crate::error::ControlError;
use crate::orientation_error::orientation_error;
use crate::quaternion::from_column_major_rotation;

/// Desired tip pose and which axes (x, y, z, rx, ry, rz) must be met.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkTarget {
    /// Desired position [m].
    pub position: Vector3<f64>,
    /// Desired orientation.
    pub orientation: UnitQuaternion<f64>,
    /// 1 = axis constrained, 0 = free (e.g. position-only IK: [1, 1, 1, 0, 0, 0]).
    pub selection: [f64; 6],
}

/// Iteration limits and tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Converged when ‖e_pos‖ ≤ this [m] …
    pub position_tolerance: f64,
    /// … and ‖e_ori‖ ≤ this [rad].
    pub orientation_tolerance: f64,
    /// DLS damping λ² of Jᵀ(JJᵀ + λ²I)⁻¹.
    pub damping_squared: f64,
    /// Most step halvings before declaring the iteration stuck.
    pub max_halvings: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iterations: 200,
            position_tolerance: 1e-9,
            orientation_tolerance: 1e-9,
            damping_squared: 1e-6,
            max_halvings: 30,
        }
    }
}

/// How the iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkStatus {
    /// Both tolerances met.
    Converged,
    /// `max_iterations` reached without meeting them.
    MaxIterations,
    /// No step size reduced the error (local minimum, singularity or unreachable target).
    Stuck,
}

/// Result of [`newton_damped_least_squares`]: the best q found and how it ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOutcome<const N: usize> {
    /// Best joint configuration found (the last accepted iterate).
    pub q: [f64; N],
    /// Converged / iterations exhausted / stuck.
    pub status: IkStatus,
    /// Newton iterations performed.
    pub iterations: usize,
    /// Final ‖e_pos‖ [m].
    pub position_error: f64,
    /// Final ‖e_ori‖ [rad].
    pub orientation_error: f64,
}

/// Selected task error e = S(p_d − p, log(q_d q⁻¹)) and the selected Jacobian at q.
fn task_error_and_jacobian<R: RobotModel<N>, const N: usize>(
    model: &R,
    q: &[f64; N],
    target: &IkTarget,
) -> (Vector6<f64>, SMatrix<f64, 6, N>) {
    let mut pose = Pose::default();
    model.forward_kinematics(q, &mut pose);
    let mut columns = [[0.0; 6]; N];
    model.jacobian(q, &mut columns);
    let position_error = target.position - Vector3::from(pose.position);
    let rotation_error = orientation_error(
        &target.orientation,
        &from_column_major_rotation(&pose.rotation),
    );
    let selection = Vector6::from(target.selection);
    let error = crate::reference::stack(position_error, rotation_error).component_mul(&selection);
    let jacobian =
        SMatrix::<f64, 6, N>::from_fn(|row, col| columns[col][row] * target.selection[row]);
    (error, jacobian)
}

/// The error norm minimised: ‖e‖ over the selected axes (m and rad mixed, as in the seed).
fn error_norms(error: &Vector6<f64>) -> (f64, f64) {
    (
        error.fixed_rows::<3>(0).norm(),
        error.fixed_rows::<3>(3).norm(),
    )
}

/// Newton + DLS + step halving from `q_start` towards `target` (the algorithm above).
pub fn newton_damped_least_squares<R: RobotModel<N>, const N: usize>(
    model: &R,
    q_start: &[f64; N],
    target: &IkTarget,
    options: &IkOptions,
) -> Result<IkOutcome<N>, ControlError> {
    if !q_start.iter().all(|v| v.is_finite())
        || !target.position.iter().all(|v| v.is_finite())
        || !target.orientation.coords.iter().all(|v| v.is_finite())
    {
        return Err(ControlError::NonFiniteInput("ik target / start"));
    }
    let mut q = SVector::<f64, N>::from(*q_start);
    let (mut error, mut jacobian) = task_error_and_jacobian(model, &q.into(), target);
    let converged = |error: &Vector6<f64>| {
        let (position, orientation) = error_norms(error);
        position <= options.position_tolerance && orientation <= options.orientation_tolerance
    };
    let mut iterations = 0;
    let mut status = IkStatus::MaxIterations;
    while iterations < options.max_iterations {
        if converged(&error) {
            status = IkStatus::Converged;
            break;
        }
        iterations += 1;
        let gram = jacobian * jacobian.transpose();
        let pseudo_inverse =
            DampedPseudoInverse::new(&gram, &target.selection, options.damping_squared)?;
        let step = pseudo_inverse.apply(&jacobian, &error);
        let error_norm = error.norm();
        let mut beta = 1.0;
        let mut accepted = None;
        for _ in 0..=options.max_halvings {
            let q_test = q + step * beta;
            let (error_test, jacobian_test) =
                task_error_and_jacobian(model, &q_test.into(), target);
            if error_test.norm() < error_norm {
                accepted = Some((q_test, error_test, jacobian_test));
                break;
            }
            beta *= 0.5;
        }
        match accepted {
            Some((q_next, error_next, jacobian_next)) => {
                q = q_next;
                error = error_next;
                jacobian = jacobian_next;
            }
            None => {
                status = IkStatus::Stuck;
                break;
            }
        }
    }
    if status == IkStatus::MaxIterations && converged(&error) {
        status = IkStatus::Converged;
    }
    let (position_error, orientation_error) = error_norms(&error);
    Ok(IkOutcome {
        q: q.into(),
        status,
        iterations,
        position_error,
        orientation_error,
    })
}
