"""A Python reference of operational-space inverse dynamics on a Pinocchio plant.

Not the product: it closes the same loop as the FMU co-simulation (1 kHz zero-order
hold, RK4 plant at 1e-4 s) with Pinocchio for both model and plant, to show that the
scenarios' references are trackable within the joint limits and what a straightforward
implementation of the law reaches. The law (lecture notes, operational space inverse
dynamics):
    a* = a_d + K_D (v_d − J q̇) + K_P e − J̇q̇,   Λ = (J M⁻¹ Jᵀ)⁻¹,
    τ = Jᵀ Λ a* + (I − Jᵀ J̄ᵀ) τ₀ + c + g,  J̄ = M⁻¹ Jᵀ Λ,  τ₀ = K_q (q₀ − q) − K_q̇ q̇,
with e = (p_d − p, 2·sgn(η)·vec(quat_d ⊗ quat⁻¹)).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pinocchio as pin

from pinocchio_oracle import PinocchioChain
from references import TaskReference
from rotations import quaternion_multiply


def quaternion_of(rotation: np.ndarray) -> np.ndarray:
    """(w, x, y, z) of a rotation matrix (via Pinocchio's Eigen quaternion)."""
    x, y, z, w = pin.Quaternion(rotation).coeffs()
    return np.array([w, x, y, z])


def pose_error(reference: TaskReference, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """e = (p_d − p, 2·sgn(η)·vec(quat_d ⊗ quat⁻¹)), the error in the base frame."""
    quaternion = quaternion_of(rotation)
    relative = quaternion_multiply(reference.quaternion, np.array([quaternion[0], *(-quaternion[1:])]))
    return np.concatenate([reference.position - position, 2.0 * np.sign(relative[0] or 1.0) * relative[1:]])


def osid_torque(oracle: PinocchioChain, q, dq, reference: TaskReference, kp: float, kd: float,
                posture: np.ndarray, kp_null: float = 10.0, kd_null: float = 5.0) -> np.ndarray:
    """τ of operational-space inverse dynamics with a dynamically consistent posture task."""
    terms = oracle.terms(q, dq)
    jacobian, mass = terms.jacobian, terms.mass_matrix
    error = pose_error(reference, terms.position, terms.rotation)
    command = reference.acceleration + kd * (reference.velocity - jacobian @ dq) + kp * error - terms.jacobian_dot_qdot
    mass_inverse = np.linalg.inv(mass)
    task_inertia = np.linalg.inv(jacobian @ mass_inverse @ jacobian.T)
    consistent_inverse = mass_inverse @ jacobian.T @ task_inertia
    projector = np.eye(oracle.dof) - jacobian.T @ consistent_inverse.T
    posture_torque = kp_null * (posture - q) - kd_null * dq
    return jacobian.T @ task_inertia @ command + projector @ posture_torque + terms.coriolis + terms.gravity


def simulate_reference(oracle: PinocchioChain, reference: Callable[[float], TaskReference], q0, duration: float,
                       step: float = 1e-3, integrator_step: float = 1e-4, kp: float = 400.0):
    """Closed-loop samples: time, q, tip position and quaternion, reference position and quaternion, τ."""
    kd = 2.0 * np.sqrt(kp)
    q, dq = np.array(q0, float), np.zeros(len(q0))
    substeps = int(round(step / integrator_step))
    h = step / substeps
    samples = {key: [] for key in ('time', 'q', 'position', 'quaternion', 'desired_position', 'desired_quaternion', 'tau')}

    def derivative(state, tau):
        n = len(q0)
        return np.concatenate([state[n:], oracle.forward_dynamics(state[:n], state[n:], tau)])

    for k in range(int(round(duration / step)) + 1):
        t = k * step
        wanted = reference(t)
        tau = osid_torque(oracle, q, dq, wanted, kp, kd, np.asarray(q0))
        terms = oracle.terms(q, dq)
        for key, value in [("time", t), ("q", q), ("position", terms.position),
                           ("quaternion", quaternion_of(terms.rotation)), ("desired_position", wanted.position),
                           ("desired_quaternion", wanted.quaternion), ("tau", tau)]:
            samples[key].append(value)
        state = np.concatenate([q, dq])
        for _ in range(substeps):
            k1 = derivative(state, tau)
            k2 = derivative(state + 0.5 * h * k1, tau)
            k3 = derivative(state + 0.5 * h * k2, tau)
            k4 = derivative(state + h * k3, tau)
            state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        q, dq = state[: len(q0)], state[len(q0) :]
    return {key: np.array(values) for key, values in samples.items()}
