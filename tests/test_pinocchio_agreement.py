"""The compiled generated code (through its C ABI) agrees with Pinocchio.

For every chain of robot_catalog.CHAINS: generate the crate with the `codegen` CLI,
build it, and compare FK (p, R), J, J̇, J̇q̇, M, c, g and the fused `<name>_terms` on
100 random states (q within the finite joint limits or ±π, q̇ ∈ [−2, 2]), elementwise
|ours − pinocchio| ≤ 1e-10 + 1e-9·|pinocchio|. Joints are matched by name. Every chain
must also sit ≥ 1000× inside that bound (worst scaled error ≤ 1e-12) and within 10× of
its own cell of the generated table of docs/validation.md §1: a model that is
merely "within tolerance" hides a modelling change such as over-eager constant snapping
(UR5's gravity was only 1.3× inside with the former 1e-9 snapping tolerance).
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest

from figures_table import SCALED_ERROR_FLOOR, assert_within_documented
from generated_model import GeneratedModel, build_crate, generate_crate, joint_names_of_crate
from pinocchio_oracle import PinocchioChain
from robot_catalog import CHAINS
from tracking_metrics import report

STATES = 100
RTOL, ATOL = 1e-9, 1e-10
# Required margin: worst scaled error ≤ RTOL / MARGIN on every chain and quantity.
MARGIN = 1000.0
QUANTITIES = ["position", "rotation", "jacobian", "jacobian_derivative", "jacobian_dot_qdot",
              "mass_matrix", "coriolis", "gravity"]


class Pair:
    """A generated model and its Pinocchio oracle, with the random states to compare on."""

    def __init__(self, case):
        self.name = case.name
        urdf = case.urdf()
        crate_dir = generate_crate(urdf, case.name, case.base, case.tip)
        names = joint_names_of_crate(crate_dir)
        self.ours = GeneratedModel(build_crate(crate_dir), names, case.name)
        self.oracle = PinocchioChain(urdf, case.resolved_base(), case.resolved_tip(), names)
        rng = np.random.default_rng(zlib.crc32(case.name.encode()))
        self.states = [self.oracle.random_state(rng) for _ in range(STATES)]

    def ours_by_function(self, q, dq) -> dict[str, np.ndarray]:
        position, rotation = self.ours.forward_kinematics(q)
        return {
            "position": position, "rotation": rotation,
            "jacobian": self.ours.jacobian(q),
            "jacobian_derivative": self.ours.jacobian_derivative(q, dq),
            "jacobian_dot_qdot": self.ours.jacobian_dot_qdot(q, dq),
            "mass_matrix": self.ours.mass_matrix(q),
            "coriolis": self.ours.coriolis(q, dq),
            "gravity": self.ours.gravity(q),
        }


@pytest.fixture(scope="module", params=CHAINS, ids=lambda case: case.name)
def pair(request) -> Pair:
    return Pair(request.param)


def worst_relative_error(ours: np.ndarray, reference: np.ndarray) -> float:
    """max |ours − ref| / (ATOL/RTOL + |ref|): ≤ RTOL exactly when assert_allclose passes."""
    return float(np.max(np.abs(ours - reference) / (ATOL / RTOL + np.abs(reference))))


def test_dof_and_joint_names_match(pair):
    assert pair.ours.dof == pair.oracle.dof
    assert len(set(pair.ours.joint_names)) == pair.ours.dof


@pytest.mark.parametrize("quantity", QUANTITIES)
def test_function_agrees_with_pinocchio(pair, quantity):
    worst = 0.0
    for q, dq in pair.states:
        ours = pair.ours_by_function(q, dq)[quantity]
        reference = getattr(pair.oracle.terms(q, dq), quantity)
        assert ours.shape == reference.shape
        assert np.all(np.isfinite(ours))
        np.testing.assert_allclose(ours, reference, rtol=RTOL, atol=ATOL, err_msg=f"{quantity} at q={q}, dq={dq}")
        worst = max(worst, worst_relative_error(ours, reference))
    report("pinocchio agreement", pair.name, quantity=quantity, worst_scaled_error=worst, states=len(pair.states))
    assert worst <= RTOL / MARGIN, f"{quantity}: worst scaled error {worst:.2e} is not {MARGIN:g}× inside {RTOL:g}"
    assert_documented(pair.name, quantity, worst)


def assert_documented(chain: str, quantity: str, value: float) -> None:
    """Within 10× of the chain's cell of the generated table pinocchio-agreement (docs/validation.md §1)."""
    assert_within_documented(value, "pinocchio agreement", chain, "worst_scaled_error", floor=SCALED_ERROR_FLOOR,
                             quantity=quantity)


def test_fused_terms_agree_with_pinocchio(pair):
    for q, dq in pair.states:
        fused = pair.ours.terms(q, dq)
        reference = pair.oracle.terms(q, dq)
        for quantity, ours in fused.items():
            np.testing.assert_allclose(ours, getattr(reference, quantity), rtol=RTOL, atol=ATOL,
                                       err_msg=f"{pair.name}_terms.{quantity}")


def test_rotation_is_orthonormal(pair):
    for q, _ in pair.states[:10]:
        _, rotation = pair.ours.forward_kinematics(q)
        np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
        assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-12)


def test_inverse_and_forward_dynamics_agree_with_rnea_and_aba(pair):
    """ID vs pin.rnea (elementwise) and FD vs pin.aba on every chain, 100 states,
    q̈ ∈ [−5, 5], τ = rnea(q, q̇, q̈′). FD is compared with aba norm-wise,
    max|FD(τ) − aba(τ)| ≤ 1e-9·max(1, max|aba(τ)|) (two exact algorithms differ by about
    cond(M)·ε in the smallest entries of q̈; cond(M) reaches 1e6 on the UR and Kinova
    wrists), and by its residual in Pinocchio's equation of motion,
    max|rnea(q, q̇, FD(τ)) − τ| ≤ 1e-9·max(1, max|τ|). Since constants are snapped only
    within 1e-13 (the default), the generated robot is Pinocchio's robot and the direct
    comparison holds: each figure is in the generated table of docs/validation.md §1."""
    rng = np.random.default_rng(zlib.crc32(pair.name.encode()) + 1)
    worst = {"inverse_dynamics": 0.0, "forward_dynamics (norm-wise)": 0.0}
    for q, dq in pair.states:
        ddq = rng.uniform(-5.0, 5.0, pair.ours.dof)
        ours, reference = pair.ours.inverse_dynamics(q, dq, ddq), pair.oracle.inverse_dynamics(q, dq, ddq)
        np.testing.assert_allclose(ours, reference, rtol=RTOL, atol=ATOL, err_msg=f"inverse dynamics at q={q}")
        worst["inverse_dynamics"] = max(worst["inverse_dynamics"], worst_relative_error(ours, reference))
        tau = pair.oracle.inverse_dynamics(q, dq, rng.uniform(-5.0, 5.0, pair.ours.dof))
        ours, reference = pair.ours.forward_dynamics(q, dq, tau), pair.oracle.forward_dynamics(q, dq, tau)
        assert np.all(np.isfinite(ours))
        error = float(np.max(np.abs(ours - reference)) / max(1.0, np.max(np.abs(reference))))
        residual = pair.oracle.inverse_dynamics(q, dq, ours) - tau
        backward = float(np.max(np.abs(residual)) / max(1.0, np.max(np.abs(tau))))
        assert backward <= RTOL, f"rnea(FD(τ)) − τ: {backward:.3g} at q={q}"
        assert error <= RTOL, f"FD(τ) − aba(τ): {error:.3g} at q={q}"
        worst["forward_dynamics (norm-wise)"] = max(worst["forward_dynamics (norm-wise)"], error)
        worst["forward_dynamics residual"] = max(worst.get("forward_dynamics residual", 0.0), backward)
    for quantity, value in worst.items():
        report("pinocchio agreement", pair.name, quantity=quantity, worst_scaled_error=value, states=len(pair.states))
    for quantity, value in worst.items():
        # As for the kinematic terms: ≥ MARGIN inside the tolerance (docs/codegen.md: ≤ 1.3e-13).
        assert value <= RTOL / MARGIN, f"{quantity}: worst scaled error {value:.2e} is not {MARGIN:g}× inside {RTOL:g}"
        assert_documented(pair.name, quantity, value)
