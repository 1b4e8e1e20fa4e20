"""A Python reference of operational-space inverse dynamics on a Pinocchio plant.

Not the product: it closes the same loop as the FMU co-simulation (1 kHz zero-order
hold, RK4 plant at 1e-4 s) with Pinocchio for both model and plant, to show that the
scenarios' references are trackable within the joint limits and what a straightforward
implementation of the law reaches. The law (lecture notes, operational space inverse
dynamics):
    a* = a_d + K_D (v_d − J q̇) + K_P e − J̇q̇,   Λ = (J M⁻¹ Jᵀ)⁻¹,
    τ = Jᵀ Λ a* + (I − Jᵀ J̄ᵀ) τ₀ + c + g,  J̄ = M⁻¹ Jᵀ Λ,  τ₀ = K_q (q₀ − q) − K_q̇ q̇,
with e = (p_d − p, log(R_d Rᵀ)) (the rotation vector of the error rotation).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pinocchio as pin

from pinocchio_oracle import PinocchioChain
from references import TaskReference
from rk4 import integrate_joint_dynamics


def quaternion_of(rotation: np.ndarray) -> np.ndarray:
    """(w, x, y, z) of a rotation matrix (via Pinocchio's Eigen quaternion)."""
    x, y, z, w = pin.Quaternion(rotation).coeffs()
    return np.array([w, x, y, z])


def pose_error(reference: TaskReference, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """e = (p_d − p, log(R_d Rᵀ)), the error in the base frame: the orientation part is the
    rotation vector θk of the error rotation (docs/control.md, the controller's law), by
    Pinocchio's log3."""
    w, x, y, z = np.asarray(reference.quaternion, float) / np.linalg.norm(reference.quaternion)
    desired_rotation = pin.Quaternion(w, x, y, z).toRotationMatrix()
    return np.concatenate([reference.position - position, pin.log3(desired_rotation @ rotation.T)])


def osid_torque(oracle: PinocchioChain, q, dq, reference: TaskReference, kp, kd,
                posture: np.ndarray, kp_null: float = 10.0, kd_null: float = 5.0,
                coriolis_in_task_space: bool = False) -> np.ndarray:
    """τ of operational-space inverse dynamics with a dynamically consistent posture task.

    `kp`, `kd`: scalars or per-axis 6-vectors. With `coriolis_in_task_space` the law is the
    controller's law 4 as docs/control.md writes it (Khatib's form): F = Λ a* + μ with
    μ = Λ(J M⁻¹ c − J̇q̇), τ = Jᵀ F + (I − Jᵀ J̄ᵀ) τ₀ + g — c enters only through μ;
    otherwise c is compensated in full, τ = Jᵀ Λ (a* − J̇q̇) + (I − Jᵀ J̄ᵀ) τ₀ + c + g. The two
    differ by the nullspace component of c only, so the task-space error dynamics agree.
    """
    terms = oracle.terms(q, dq)
    jacobian, mass = terms.jacobian, terms.mass_matrix
    error = pose_error(reference, terms.position, terms.rotation)
    command = reference.acceleration + kd * (reference.velocity - jacobian @ dq) + kp * error - terms.jacobian_dot_qdot
    mass_inverse = np.linalg.inv(mass)
    task_inertia = np.linalg.inv(jacobian @ mass_inverse @ jacobian.T)
    consistent_inverse = mass_inverse @ jacobian.T @ task_inertia
    projector = np.eye(oracle.dof) - jacobian.T @ consistent_inverse.T
    posture_torque = kp_null * (posture - q) - kd_null * dq
    if coriolis_in_task_space:
        mu = task_inertia @ (jacobian @ mass_inverse @ terms.coriolis)
        return jacobian.T @ (task_inertia @ command + mu) + projector @ posture_torque + terms.gravity
    return jacobian.T @ task_inertia @ command + projector @ posture_torque + terms.coriolis + terms.gravity


# A controller of the loop: (t, q, q̇, reference at t) → τ, held over the step.
Controller = Callable[[float, np.ndarray, np.ndarray, TaskReference], np.ndarray]


def simulate_reference(oracle: PinocchioChain, reference: Callable[[float], TaskReference], q0, duration: float,
                       step: float = 1e-3, integrator_step: float = 1e-4, kp: float = 400.0,
                       controller: Controller | None = None):
    """Closed-loop samples: time, q, tip position and quaternion, reference position and quaternion, τ.

    The plant is Pinocchio's `aba` on the URDF, integrated by RK4 at `integrator_step`
    under a zero-order hold of τ; the controller is this module's OSID unless
    `controller` is given (e.g. the controller FMU through FMPy: test_independent_plant.py).
    """
    kd = 2.0 * np.sqrt(kp)
    q, dq = np.array(q0, float), np.zeros(len(q0))
    substeps = int(round(step / integrator_step))
    h = step / substeps
    samples = {key: [] for key in ('time', 'q', 'position', 'quaternion', 'desired_position', 'desired_quaternion', 'tau')}

    for k in range(int(round(duration / step)) + 1):
        t = k * step
        wanted = reference(t)
        if controller is None:
            tau = osid_torque(oracle, q, dq, wanted, kp, kd, np.asarray(q0))
        else:
            tau = np.asarray(controller(t, q, dq, wanted), float)
        terms = oracle.terms(q, dq)
        for key, value in [("time", t), ("q", q), ("position", terms.position),
                           ("quaternion", quaternion_of(terms.rotation)), ("desired_position", wanted.position),
                           ("desired_quaternion", wanted.quaternion), ("tau", tau)]:
            samples[key].append(value)
        q, dq = integrate_joint_dynamics(oracle, q, dq, step, h, torque=tau)
    return {key: np.array(values) for key, values in samples.items()}
