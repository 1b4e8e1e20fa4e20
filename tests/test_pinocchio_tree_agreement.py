"""Whole-tree models (every movable joint, several task frames) agree with Pinocchio's full model.

For every tree of robot_catalog.TREES: generate the crate with the `codegen` CLI (no
--tip: the whole tree; --frame per task frame), build it, and compare on 100 random
states with Pinocchio's unreduced model (joints matched by name): every frame's pose,
J, J̇q̇ (through the C ABI's frames_* functions and, for frame 0, the single-frame ones),
M, c, g, inverse dynamics vs `rnea` and forward dynamics vs `aba` (at τ = rnea(q, q̇, q̈),
q̈ ∈ [−5, 5]: torques sized for every joint), elementwise
|ours − pinocchio| ≤ 1e-10 + 1e-9·|pinocchio|; forward dynamics norm-wise,
max|ours − aba| ≤ 1e-9·max(1, max|aba|).

The crates are generated with the default snapping (only literals within 1e-13 of an
exact constant snap). The mass matrices of these robots are ill-conditioned (cond(M) up
to 5e6 for iCub, light finger and wrist bodies), so FD is compared norm-wise: two exact
algorithms differ by about cond(M)·ε in the smallest entries of q̈.
"""

from __future__ import annotations

import ctypes
import re
import zlib

import numpy as np
import pytest

import figures_table
from figures_table import SCALED_ERROR_FLOOR
from generated_model import GeneratedModel, build_crate, generate_crate, joint_names_of_crate
from pinocchio_oracle import PinocchioTree
from robot_catalog import TREES
from tracking_metrics import report

STATES = 100
RTOL, ATOL = 1e-9, 1e-10
# Each worst scaled error is recorded and asserted within 10× of its cell of the generated
# table pinocchio-tree-agreement of docs/codegen.md (tests/figures_table.py), read from the
# docs themselves.
DOCUMENTED_FACTOR = 10.0


def assert_within_documented(tree: str, quantity: str, value: float) -> None:
    figures_table.assert_within_documented(value, "pinocchio tree agreement", tree, "worst_scaled_error",
                                           factor=DOCUMENTED_FACTOR, floor=SCALED_ERROR_FLOOR, quantity=quantity)


class TreePair:
    def __init__(self, case):
        self.name = case.name
        urdf = case.urdf()
        crate_dir = generate_crate(urdf, case.name, case.base, None, case.frames)
        names = joint_names_of_crate(crate_dir)
        self.crate_dir = crate_dir
        self.ours = GeneratedModel(build_crate(crate_dir), names, case.name)
        self.oracle = PinocchioTree(urdf, case.resolved_base(), list(case.frames), names)
        rng = np.random.default_rng(zlib.crc32(case.name.encode()))
        self.states = [self.oracle.random_state(rng) for _ in range(STATES)]
        self.accelerations = [rng.uniform(-5.0, 5.0, self.ours.dof) for _ in range(STATES)]


@pytest.fixture(scope="module", params=TREES, ids=lambda case: case.name)
def tree(request) -> TreePair:
    return TreePair(request.param)


def worst_relative_error(ours: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(ours - reference) / (ATOL / RTOL + np.abs(reference))))


def check(what: str, ours: np.ndarray, reference: np.ndarray, worst: dict[str, float]) -> None:
    assert ours.shape == reference.shape, what
    assert np.all(np.isfinite(ours)), what
    np.testing.assert_allclose(ours, reference, rtol=RTOL, atol=ATOL, err_msg=what)
    worst[what] = max(worst.get(what, 0.0), worst_relative_error(ours, reference))


def test_whole_tree_dof_and_frames(tree):
    assert tree.ours.dof == tree.oracle.dof
    assert tree.ours.frames == len(tree.oracle.frame_ids)
    assert tree.ours.dof > 6


def test_every_frame_agrees_with_pinocchio(tree):
    worst: dict[str, float] = {}
    for q, dq in tree.states:
        references = tree.oracle.frame_terms(q, dq)
        positions, rotations = tree.ours.frames_forward_kinematics(q)
        jacobians = tree.ours.frames_jacobian(q)
        accelerations = tree.ours.frames_jacobian_dot_qdot(q, dq)
        for f, reference in enumerate(references):
            check("position", positions[f], reference.position, worst)
            check("rotation", rotations[f], reference.rotation, worst)
            check("jacobian", jacobians[f], reference.jacobian, worst)
            check("jacobian_dot_qdot", accelerations[f], reference.jacobian_dot_qdot, worst)
        # The single-frame functions are frame 0.
        check("jacobian_derivative (frame 0)", tree.ours.jacobian_derivative(q, dq),
              references[0].jacobian_derivative, worst)
        position, _ = tree.ours.forward_kinematics(q)
        check("position (frame 0)", position, references[0].position, worst)
    for quantity, value in worst.items():
        report("pinocchio tree agreement", tree.name, quantity=quantity, worst_scaled_error=value,
               states=len(tree.states))
    for quantity, value in worst.items():
        assert_within_documented(tree.name, quantity, value)


def test_dynamics_agree_with_pinocchio(tree):
    worst: dict[str, float] = {}
    for (q, dq), ddq in zip(tree.states, tree.accelerations):
        reference = tree.oracle.frame_terms(q, dq)[0]
        mass = tree.ours.mass_matrix(q)
        check("mass_matrix", mass, reference.mass_matrix, worst)
        check("coriolis", tree.ours.coriolis(q, dq), reference.coriolis, worst)
        check("gravity", tree.ours.gravity(q), reference.gravity, worst)
        check("inverse_dynamics", tree.ours.inverse_dynamics(q, dq, ddq),
              tree.oracle.inverse_dynamics(q, dq, ddq), worst)
        # τ that Pinocchio says accelerates at q̈ ∈ [−5, 5]: physically sized torques for
        # every joint (light fingers included), then FD(τ) vs aba(τ).
        tau = tree.oracle.inverse_dynamics(q, dq, ddq[::-1].copy())
        ours, reference = tree.ours.forward_dynamics(q, dq, tau), tree.oracle.forward_dynamics(q, dq, tau)
        assert np.all(np.isfinite(ours))
        error = float(np.max(np.abs(ours - reference)) / max(1.0, np.max(np.abs(reference))))
        assert error <= RTOL, f"forward dynamics vs aba: {error:.3g} at q={q}"
        worst["forward_dynamics (norm-wise)"] = max(worst.get("forward_dynamics (norm-wise)", 0.0), error)
    for quantity, value in worst.items():
        report("pinocchio tree agreement", tree.name, quantity=quantity, worst_scaled_error=value,
               states=len(tree.states))
    for quantity, value in worst.items():
        assert_within_documented(tree.name, quantity, value)


def tree_terms_offsets(header: str, prefix: str) -> dict[str, int]:
    """`<PREFIX>_TREE_TERMS_<FIELD>` offsets (in doubles) declared by the C header."""
    pattern = rf"#define {prefix.upper()}_TREE_TERMS_([A-Z_0-9]+) (\d+)"
    return {field.lower(): int(offset) for field, offset in re.findall(pattern, header)}


def test_fused_c_tree_terms_match_the_separate_functions_at_the_header_offsets(tree):
    """`<prefix>_tree_terms` writes the caller's buffer in the layout its header declares:
    every field, read at its `#define` offset, equals the separate C functions bit for bit
    (the layout is robot_model::TreeTerms' own, so the Rust library writes it in place)."""
    header = (tree.crate_dir / "include" / f"{tree.name}.h").read_text()
    offsets = tree_terms_offsets(header, tree.name)
    n, frames = tree.ours.dof, tree.ours.frames
    assert offsets["size"] == frames * (12 + 6 * n + 6) + n * n + 2 * n
    function = getattr(tree.ours.library, f"{tree.name}_tree_terms")
    function.restype = ctypes.c_int
    function.argtypes = [ctypes.POINTER(ctypes.c_double)] * 3
    pointer = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
    for q, dq in tree.states[:10]:
        flat = np.full(offsets["size"], np.nan)
        assert function(pointer(q), pointer(dq), pointer(flat)) == 0
        field = lambda name, size: flat[offsets[name] : offsets[name] + size]  # noqa: E731
        positions, rotations = tree.ours.frames_forward_kinematics(q)
        jacobians = tree.ours.frames_jacobian(q)
        accelerations = tree.ours.frames_jacobian_dot_qdot(q, dq)
        for f in range(frames):
            assert np.array_equal(field(f"position_{f}", 3), positions[f])
            assert np.array_equal(field(f"rotation_{f}", 9), rotations[f].ravel(order="F"))
            assert np.array_equal(field(f"jacobian_{f}", 6 * n), jacobians[f].ravel(order="F"))
            assert np.array_equal(field(f"jacobian_dot_qdot_{f}", 6), accelerations[f])
        assert np.array_equal(field("mass_matrix", n * n), tree.ours.mass_matrix(q).ravel(order="F"))
        assert np.array_equal(field("coriolis", n), tree.ours.coriolis(q, dq))
        assert np.array_equal(field("gravity", n), tree.ours.gravity(q))
        # Misaligned output: refused, nothing written.
        raw = np.full(offsets["size"] + 1, np.nan)
        misaligned = ctypes.cast(raw.ctypes.data + 4, ctypes.POINTER(ctypes.c_double))
        assert function(pointer(q), pointer(dq), misaligned) == -1
        assert np.all(np.isnan(raw))


def test_mass_matrix_has_structural_zeros_between_branches(tree):
    """M_ij is exactly zero when neither of joints i, j supports the other (Pinocchio's topology)."""
    supports = [set(tree.oracle.model.supports[j]) for j in range(tree.oracle.model.njoints)]
    ids = tree.oracle.joint_ids
    unrelated = np.array([[ids[i] not in supports[ids[j]] and ids[j] not in supports[ids[i]]
                           for j in range(len(ids))] for i in range(len(ids))])
    assert unrelated.any(), "a tree has joints on different branches"
    for q, _ in tree.states[:10]:
        mass = tree.ours.mass_matrix(q)
        assert np.all(mass[unrelated] == 0.0)
        assert np.all(np.diag(mass) > 0.0)


def test_mass_matrix_is_symmetric_positive_definite(tree):
    """M = Mᵀ exactly and its smallest eigenvalue > 0 on every state (the allegro hand too,
    whose finger links break the triangle inequality: docs/codegen.md)."""
    for q, _ in tree.states:
        mass = tree.ours.mass_matrix(q)
        assert np.array_equal(mass, mass.T)
        smallest = np.linalg.eigvalsh(mass)[0]
        assert smallest > 1e-12 * np.max(np.abs(mass)), f"{tree.name}: λmin(M) = {smallest:.3g}"
        np.linalg.cholesky(mass)
