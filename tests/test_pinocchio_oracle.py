"""Self-checks of the Pinocchio oracle (independent routes to the same quantity).

These run without the generated code, so they guard the reference side of
test_pinocchio_agreement.py: if the oracle's conventions were wrong, these fail.
"""

from __future__ import annotations

import numpy as np
import pytest

from pinocchio_oracle import PinocchioChain
from robot_catalog import ORACLE_CHAINS

STATES = 20
TIGHT = dict(rtol=1e-9, atol=1e-10)
FINITE_DIFFERENCE_STEP = 1e-6
# Central differences with step h have truncation error O(h²)·|J'''| ≈ 1e-12 and
# rounding error O(ε/h) ≈ 1e-10 on unit-sized terms: 1e-7 keeps a 1000× margin.
FINITE_DIFFERENCE = dict(rtol=1e-7, atol=1e-7)


@pytest.fixture(scope="module", params=ORACLE_CHAINS, ids=lambda case: case.name)
def oracle(request) -> PinocchioChain:
    case = request.param
    return PinocchioChain(case.urdf(), case.resolved_base(), case.resolved_tip())


def states(oracle: PinocchioChain):
    rng = np.random.default_rng(20261212)
    return [oracle.random_state(rng) for _ in range(STATES)]


def test_coriolis_three_ways(oracle):
    """nonLinearEffects − g = rnea(q, q̇, 0) − g = C(q, q̇) q̇."""
    for q, dq in states(oracle):
        coriolis = oracle.terms(q, dq).coriolis
        np.testing.assert_allclose(coriolis, oracle.coriolis_by_rnea(q, dq), **TIGHT)
        np.testing.assert_allclose(coriolis, oracle.coriolis_by_matrix(q, dq), **TIGHT)


def test_classical_acceleration_is_jacobian_derivative_times_velocity(oracle):
    """J̇q̇ (classical acceleration at q̈ = 0) = getFrameJacobianTimeVariation · q̇."""
    for q, dq in states(oracle):
        terms = oracle.terms(q, dq)
        np.testing.assert_allclose(terms.jacobian_dot_qdot, terms.jacobian_derivative @ dq, **TIGHT)


def test_jacobian_derivative_is_time_derivative_of_jacobian(oracle):
    """J̇ = dJ/dt ≈ (J(q + h q̇) − J(q − h q̇)) / 2h."""
    h = FINITE_DIFFERENCE_STEP
    for q, dq in states(oracle):
        numeric = (oracle.jacobian_only(q + h * dq) - oracle.jacobian_only(q - h * dq)) / (2 * h)
        np.testing.assert_allclose(oracle.terms(q, dq).jacobian_derivative, numeric, **FINITE_DIFFERENCE)


def test_jacobian_is_derivative_of_forward_kinematics(oracle):
    """Linear rows: ∂p/∂qᵢ; angular rows: vee(∂R/∂qᵢ Rᵀ), by central differences."""
    h = FINITE_DIFFERENCE_STEP
    zero = np.zeros(oracle.dof)
    for q, _ in states(oracle)[:5]:
        jacobian = oracle.terms(q, zero).jacobian
        rotation = oracle.terms(q, zero).rotation
        for i in range(oracle.dof):
            step = np.zeros(oracle.dof)
            step[i] = h
            plus, minus = oracle.terms(q + step, zero), oracle.terms(q - step, zero)
            dp = (plus.position - minus.position) / (2 * h)
            skew = (plus.rotation - minus.rotation) / (2 * h) @ rotation.T
            omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
            np.testing.assert_allclose(jacobian[:3, i], dp, **FINITE_DIFFERENCE)
            np.testing.assert_allclose(jacobian[3:, i], omega, **FINITE_DIFFERENCE)


def test_equation_of_motion_closes(oracle):
    """M·aba(q, q̇, τ) + c + g = τ, and M is symmetric positive definite."""
    rng = np.random.default_rng(7)
    for q, dq in states(oracle):
        terms = oracle.terms(q, dq)
        tau = rng.uniform(-10, 10, oracle.dof)
        ddq = oracle.forward_dynamics(q, dq, tau)
        residual = terms.mass_matrix @ ddq + terms.coriolis + terms.gravity
        np.testing.assert_allclose(residual, tau, rtol=1e-9, atol=1e-9)
        np.testing.assert_array_equal(terms.mass_matrix, terms.mass_matrix.T)
        assert np.linalg.eigvalsh(terms.mass_matrix).min() > 0


def test_random_states_respect_finite_limits(oracle):
    lower, upper = oracle.position_limits()
    for q, dq in states(oracle):
        finite = np.isfinite(lower)
        assert np.all(q[finite] >= lower[finite]) and np.all(q[finite] <= upper[finite])
        assert np.all(np.abs(q[~finite]) <= np.pi) and np.all(np.abs(dq) <= 2.0)
