"""The one Python RK4 of the tests: a Pinocchio chain's joint dynamics integrated by classical
Runge–Kutta, the independent plant the FMUs are compared with (test_plant_effects.py,
test_fmu_interop.py, reference_osid.py)."""

from __future__ import annotations

from typing import Callable

import numpy as np

from pinocchio_oracle import PinocchioChain

# τ at a state (q, q̇), or one τ held over the whole integration.
Torque = Callable[[np.ndarray, np.ndarray], np.ndarray]


def integrate_joint_dynamics(chain: PinocchioChain, q0, dq0, duration: float, step: float,
                             torque: Torque | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(q, q̇) after `duration` of (q, q̇)' = (q̇, aba(q, q̇, τ)) by classical RK4 at `step`
    (round(duration / step) steps): k₁ = f(x), k₂ = f(x + h/2 k₁), k₃ = f(x + h/2 k₂),
    k₄ = f(x + h k₃), x ← x + h/6 (k₁ + 2k₂ + 2k₃ + k₄). τ = 0 unless `torque` is given, either a
    fixed array (a zero-order hold) or a function of the state (e.g. viscous friction −f q̇)."""
    q0, dq0 = np.asarray(q0, float), np.asarray(dq0, float)
    n = len(q0)
    if torque is None:
        torque = np.zeros(n)
    if callable(torque):
        torque_at = torque
    else:
        held = np.asarray(torque, float)

        def torque_at(q, dq):
            return held

    def derivative(x: np.ndarray) -> np.ndarray:
        q, dq = x[:n], x[n:]
        return np.concatenate([dq, chain.forward_dynamics(q, dq, torque_at(q, dq))])

    state = np.concatenate([q0, dq0])
    for _ in range(int(round(duration / step))):
        k1 = derivative(state)
        k2 = derivative(state + 0.5 * step * k1)
        k3 = derivative(state + 0.5 * step * k2)
        k4 = derivative(state + step * k3)
        state = state + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return state[:n], state[n:]
