"""The generated Python module (`codegen generate … --python DIR`, pip-installed) is right.

For the Panda (→ panda_hand_tcp), the UR5 (→ tool0) and arm7:
- `terms` and every single-term function agree with Pinocchio on 100 random states,
  elementwise |ours − pinocchio| ≤ 1e-10 + 1e-9·|pinocchio| (the C-ABI tolerance);
- every `<f>_batch` equals the loop of single calls bit for bit (np.array_equal);
- `terms_batch` releases the GIL: a Python thread keeps running during the batch;
- wrong shapes, dtypes, types and non-finite values raise ValueError naming the problem.
"""

from __future__ import annotations

import threading
import time
import weakref
import zlib

import numpy as np
import pytest

from figures_table import SCALED_ERROR_FLOOR, documented
from pinocchio_oracle import PinocchioChain
from python_module import build_module
from pinocchio_oracle import PinocchioTree
from robot_catalog import CHAINS, TREES
from tracking_metrics import report

STATES = 100
RTOL, ATOL = 1e-9, 1e-10
PYTHON_CHAINS = [case for case in CHAINS if case.name in ("panda_tcp", "ur5", "arm7")]
# Every worst scaled error is asserted within 10× of what the generated table of
# docs/python.md shows for that model and term (tests/figures_table.py writes it from the
# figures recorded below).
def assert_within_documented(scenario: str, model: str, term: str, value: float) -> None:
    shown = documented(scenario, model, "worst_scaled_error", term=term)
    assert value <= 10.0 * max(shown, SCALED_ERROR_FLOOR), (
        f"{model} {term}: worst {value:.2e} > 10× the documented {shown:.1e}")


# terms key → ModelTerms field of the oracle.
TERM_FIELDS = {"M": "mass_matrix", "c": "coriolis", "g": "gravity", "J": "jacobian",
               "jdqd": "jacobian_dot_qdot", "pos": "position", "rot": "rotation"}


class Module:
    """One robot's generated Python module, its Pinocchio oracle and random states."""

    def __init__(self, case):
        self.name = case.name
        urdf = case.urdf()
        self.module = build_module(urdf, case.name, case.base, case.tip)
        self.oracle = PinocchioChain(urdf, case.resolved_base(), case.resolved_tip(),
                                     list(self.module.JOINT_NAMES))
        rng = np.random.default_rng(zlib.crc32(("python" + case.name).encode()))
        self.states = [self.oracle.random_state(rng) for _ in range(STATES)]
        self.Q = np.array([q for q, _ in self.states])
        self.DQ = np.array([dq for _, dq in self.states])
        self.DDQ = rng.uniform(-5.0, 5.0, self.Q.shape)


class TreeModule:
    """The generated Python module of a whole tree with several task frames (snap
    tolerance 0, as tests/test_pinocchio_tree_agreement.py), its oracle and states."""

    def __init__(self, case):
        self.name = case.name
        urdf = case.urdf()
        extra = ["--snap-tolerance", "0"]
        for frame in case.frames:
            extra += ["--frame", frame]
        self.module = build_module(urdf, case.name, case.base, None, tuple(extra))
        self.oracle = PinocchioTree(urdf, case.resolved_base(), list(case.frames), list(self.module.JOINT_NAMES))
        rng = np.random.default_rng(zlib.crc32(("python" + case.name).encode()))
        self.states = [self.oracle.random_state(rng) for _ in range(STATES)]
        self.Q = np.array([q for q, _ in self.states])
        self.DQ = np.array([dq for _, dq in self.states])
        self.DDQ = rng.uniform(-5.0, 5.0, self.Q.shape)


@pytest.fixture(scope="module", params=PYTHON_CHAINS, ids=lambda case: case.name)
def robot(request) -> Module:
    return Module(request.param)


PYTHON_TREES = [case for case in TREES if case.name == "tiago_tree"]


@pytest.fixture(scope="module", params=PYTHON_TREES, ids=lambda case: case.name)
def tree(request) -> TreeModule:
    return TreeModule(request.param)


def scaled_error(ours: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(ours - reference) / (ATOL / RTOL + np.abs(reference))))


def test_module_describes_the_robot(robot):
    m = robot.module
    assert m.DOF == robot.oracle.dof == len(m.JOINT_NAMES)
    assert m.GRAVITY == (0.0, 0.0, -9.81)
    lower, upper = robot.oracle.position_limits()
    np.testing.assert_array_equal(np.array(m.LOWER_LIMITS), lower)
    np.testing.assert_array_equal(np.array(m.UPPER_LIMITS), upper)


def test_terms_agree_with_pinocchio(robot):
    worst = dict.fromkeys(TERM_FIELDS, 0.0)
    for q, dq in robot.states:
        ours = robot.module.terms(q, dq)
        assert set(ours) == set(TERM_FIELDS)
        reference = robot.oracle.terms(q, dq)
        for key, field in TERM_FIELDS.items():
            expected = getattr(reference, field)
            assert ours[key].shape == expected.shape and ours[key].dtype == np.float64
            np.testing.assert_allclose(ours[key], expected, rtol=RTOL, atol=ATOL, err_msg=f"terms[{key!r}]")
            worst[key] = max(worst[key], scaled_error(ours[key], expected))
    for key, value in worst.items():
        report("python module vs pinocchio", robot.name, term=key, worst_scaled_error=value,
               states=len(robot.states))
    for key, value in worst.items():  # after every figure is recorded
        assert_within_documented("python module vs pinocchio", robot.name, key, value)


def test_terms_are_separate_arrays(robot):
    q, dq = robot.states[0]
    ours = robot.module.terms(q, dq)
    for key, array in ours.items():
        assert array.flags.c_contiguous and array.flags.owndata and array.flags.writeable, key


def test_single_results_are_refilled_only_once_nothing_holds_them(robot):
    """Single calls keep the arrays of their last two results and refill one only when
    nothing else references it: a held result (or one kept alive by a view) keeps its
    values, a dropped one is reused, and one whose shape, dtype or flags were changed
    before it was dropped is replaced, never refilled."""
    module = robot.module
    (q1, dq1), (q2, dq2) = robot.states[0], robot.states[1]
    expected = {key: value.copy() for key, value in module.terms(q1, dq1).items()}
    held = module.terms(q1, dq1)
    view = module.terms(q1, dq1)["M"][1:, :]  # the dict is dropped, M lives on as a base
    for _ in range(2 * len(expected)):
        other = module.terms(q2, dq2)
    for key in expected:
        np.testing.assert_array_equal(held[key], expected[key], err_msg=key)
        assert held[key] is not other[key], key
    np.testing.assert_array_equal(view, expected["M"][1:, :])
    # A dropped result's arrays are kept (alive in the pool) and handed out again.
    del held, view, other
    dropped = module.terms(q2, dq2)
    kept = {key: weakref.ref(value) for key, value in dropped.items()}
    del dropped
    again = module.terms(q1, dq1)
    assert all(again[key] is kept[key]() for key in again), "a dropped result was not reused"
    for key in expected:
        np.testing.assert_array_equal(again[key], expected[key], err_msg=key)
    # Changed before being dropped: never refilled, the next results are as documented.
    changed = module.terms(q2, dq2)
    changed["M"].shape = (module.DOF * module.DOF,)
    changed["c"].flags.writeable = False
    changed["g"].dtype = np.int64
    changed_refs = [weakref.ref(changed[key]) for key in ("M", "c", "g")]
    del changed, again
    for _ in range(3):
        result = module.terms(q1, dq1)
        assert all(result[key] is not ref() for key, ref in zip(("M", "c", "g"), changed_refs))
        for key, value in result.items():
            assert value.dtype == np.float64 and value.flags.c_contiguous and value.flags.writeable, key
            np.testing.assert_array_equal(value, expected[key], err_msg=key)


def test_single_term_functions_agree_with_pinocchio(robot):
    m = robot.module
    for q, dq in robot.states:
        reference = robot.oracle.terms(q, dq)
        position, rotation = m.forward_kinematics(q)
        checks = {
            "position": position, "rotation": rotation, "jacobian": m.jacobian(q),
            "jacobian_derivative": m.jacobian_derivative(q, dq),
            "jacobian_dot_qdot": m.jacobian_dot_qdot(q, dq), "mass_matrix": m.mass_matrix(q),
            "coriolis": m.coriolis(q, dq), "gravity": m.gravity(q),
        }
        for field, ours in checks.items():
            np.testing.assert_allclose(ours, getattr(reference, field), rtol=RTOL, atol=ATOL, err_msg=field)


def test_terms_accepts_sequences_and_strided_arrays(robot):
    q, dq = robot.states[1]
    expected = robot.module.terms(q, dq)
    strided_q = np.repeat(q, 2)[::2]
    assert not strided_q.flags.c_contiguous
    for args in [(list(q), tuple(dq)), (strided_q, dq)]:
        got = robot.module.terms(*args)
        for key in expected:
            np.testing.assert_array_equal(got[key], expected[key])


def test_terms_reads_any_float64_vector_layout(robot):
    """Reversed (negative stride), unaligned, a float64 dtype with metadata (an equivalent
    descriptor that is another object) and a read-only array give the contiguous result."""
    q, dq = robot.states[2]
    expected = robot.module.terms(q, dq)
    buffer = np.zeros(8 * len(q) + 1, dtype=np.uint8)
    unaligned = buffer[1:].view(np.float64)
    unaligned[:] = q
    assert not unaligned.flags.aligned
    with_metadata = q.astype(np.dtype(np.float64, metadata={"unit": "rad"}))
    assert with_metadata.dtype.metadata
    read_only = q.copy()
    read_only.flags.writeable = False
    reversed_q = q[::-1].copy()[::-1]
    assert reversed_q.strides[0] < 0
    for q_layout in [reversed_q, unaligned, with_metadata, read_only]:
        np.testing.assert_array_equal(q_layout, q)
        got = robot.module.terms(q_layout, dq)
        for key in expected:
            np.testing.assert_array_equal(got[key], expected[key])


TAKES_DQ = ("terms", "jacobian_derivative", "jacobian_dot_qdot", "coriolis", "frames_terms")
TAKES_THREE = ("inverse_dynamics", "forward_dynamics")


def single_results(module, function: str, q, dq, x=None):
    """One single call, normalised to a dict of arrays."""
    takes_dq = function in TAKES_DQ
    if function in TAKES_THREE:
        result = getattr(module, function)(q, dq, x)
    else:
        result = getattr(module, function)(q, dq) if takes_dq else getattr(module, function)(q)
    if isinstance(result, dict):
        return result, takes_dq
    if isinstance(result, tuple):
        return dict(enumerate(result)), takes_dq
    return {0: result}, takes_dq


FUNCTIONS = ["terms", "forward_kinematics", "jacobian", "jacobian_derivative", "jacobian_dot_qdot",
             "mass_matrix", "coriolis", "gravity", "inverse_dynamics", "forward_dynamics", "frames_terms",
             "frames_forward_kinematics", "frames_jacobian"]


def assert_batch_equals_single_calls(m, function: str, Q, DQ, X) -> None:
    singles = [single_results(m, function, q, dq, x)[0] for q, dq, x in zip(Q, DQ, X)]
    if function in TAKES_THREE:
        batch = getattr(m, f"{function}_batch")(Q, DQ, X)
    elif function in TAKES_DQ:
        batch = getattr(m, f"{function}_batch")(Q, DQ)
    else:
        batch = getattr(m, f"{function}_batch")(Q)
    batch = batch if isinstance(batch, dict) else dict(enumerate(batch)) if isinstance(batch, tuple) else {0: batch}
    assert set(batch) == set(singles[0])
    for key, stacked in batch.items():
        assert stacked.shape == (len(Q),) + singles[0][key].shape
        for b, single in enumerate(singles):
            assert np.array_equal(stacked[b], single[key]), f"{function}[{key!r}] row {b}"


@pytest.mark.parametrize("function", FUNCTIONS)
def test_batch_equals_single_calls_bit_for_bit(robot, function):
    assert_batch_equals_single_calls(robot.module, function, robot.Q, robot.DQ, robot.DDQ)


def test_large_fresh_batch_equals_single_calls(robot):
    """A fresh batch whose outputs are 1 MiB or more (prefaulted with MADV_POPULATE_WRITE on
    Linux) is still written entirely: every row equals the single call bit for bit."""
    rng = np.random.default_rng(7)
    B = 4000  # M: 4000·N²·8 bytes ≥ 1 MiB for N ≥ 6
    assert B * robot.module.DOF ** 2 * 8 >= 1 << 20
    rows = rng.integers(0, len(robot.Q), B)
    Q = robot.Q[rows] + rng.uniform(-0.01, 0.01, (B, robot.module.DOF))
    DQ = robot.DQ[rows]
    assert_batch_equals_single_calls(robot.module, "terms", Q, DQ, Q)  # X unused by terms


def batch_call(m, function: str, Q, DQ, X, **options):
    """`<function>_batch` with the inputs it takes (its own result type)."""
    if function in TAKES_THREE:
        return getattr(m, f"{function}_batch")(Q, DQ, X, **options)
    if function in TAKES_DQ:
        return getattr(m, f"{function}_batch")(Q, DQ, **options)
    return getattr(m, f"{function}_batch")(Q, **options)


def as_dict(result) -> dict:
    return result if isinstance(result, dict) else dict(enumerate(result)) if isinstance(result, tuple) else {0: result}


@pytest.mark.parametrize("function", FUNCTIONS)
def test_batch_threads_give_the_same_rows(robot, function):
    """Split over 2, 3 or one thread per core (0), a 1,111-row batch (parts of at least 256
    rows, the lane kernel's chunks of 4 not a divisor of every part) is the one-thread
    result bit for bit, fresh and with `out=`."""
    rng = np.random.default_rng(11)
    B = 1111
    rows = rng.integers(0, len(robot.Q), B)
    Q = robot.Q[rows] + rng.uniform(-0.01, 0.01, (B, robot.module.DOF))
    DQ, X = robot.DQ[rows], robot.DDQ[rows]
    one = as_dict(batch_call(robot.module, function, Q, DQ, X))
    for threads in (2, 3, 0):
        split = as_dict(batch_call(robot.module, function, Q, DQ, X, threads=threads))
        other = batch_call(robot.module, function, Q[::-1].copy(), DQ, X)
        refilled = as_dict(batch_call(robot.module, function, Q, DQ, X, threads=threads, out=other))
        for key, expected in one.items():
            assert np.array_equal(split[key], expected), f"{function}[{key!r}], threads={threads}"
            assert np.array_equal(refilled[key], expected), f"{function}[{key!r}], threads={threads}, out="


def test_fresh_batches_reuse_only_released_memory(robot):
    """A fresh batch takes its outputs' memory from released batch outputs of the same size
    (`batch_cache_bytes`): never from a result still held, or one a view still keeps alive;
    `clear_batch_cache` empties the cache, and it never holds more than 64 MiB."""
    m = robot.module
    rng = np.random.default_rng(5)
    B = 600

    def batch():
        rows = rng.integers(0, len(robot.Q), B)
        Q = robot.Q[rows] + rng.uniform(-0.01, 0.01, (B, m.DOF))
        return Q, robot.DQ[rows]

    m.clear_batch_cache()
    assert m.batch_cache_bytes() == 0
    Q1, DQ1 = batch()
    first = m.terms_batch(Q1, DQ1)
    kept = {key: value.copy() for key, value in first.items()}
    Q2, DQ2 = batch()
    second = m.terms_batch(Q2, DQ2)
    assert m.batch_cache_bytes() == 0  # both results are held: nothing was released
    for key, value in kept.items():
        assert np.array_equal(first[key], value), f"held result {key!r} changed"
    expected_bytes = sum(value.nbytes for value in second.values())
    del second
    assert m.batch_cache_bytes() == expected_bytes
    Q3, DQ3 = batch()
    third = m.terms_batch(Q3, DQ3)  # reuses the memory of `second`
    assert m.batch_cache_bytes() == 0
    for b in range(B):
        single = m.terms(Q3[b], DQ3[b])
        for key in single:
            assert np.array_equal(third[key][b], single[key]), f"reused {key!r} row {b}"
    row = third["M"][7]  # a view: keeps the whole M buffer of `third` alive
    row_copy = row.copy()
    del third
    assert m.batch_cache_bytes() == expected_bytes - Q3.shape[0] * m.DOF * m.DOF * 8
    fourth = m.terms_batch(*batch())
    assert np.array_equal(row, row_copy), "a view's memory was reused"
    del fourth, row
    assert m.batch_cache_bytes() > 0
    m.clear_batch_cache()
    assert m.batch_cache_bytes() == 0
    huge = np.zeros((100_000, m.DOF))  # outputs of ~100 MB in all
    result = m.terms_batch(huge, huge)
    del result
    assert 0 < m.batch_cache_bytes() <= 64 << 20
    m.clear_batch_cache()


def test_a_batch_too_large_to_allocate_raises_memory_error(robot):
    """2⁴⁰ rows (a zero-stride view of one state): copying them cannot be allocated, which
    is a MemoryError as NumPy would raise, not an abort of the process."""
    m = robot.module
    huge = np.broadcast_to(robot.Q[0], (1 << 40, m.DOF))
    with pytest.raises(MemoryError, match=r"Q has 1099511627776 rows: cannot allocate"):
        m.terms_batch(huge, huge)
    with pytest.raises(MemoryError, match=r"Q has 1099511627776 rows"):
        m.forward_kinematics_batch(huge)
    assert m.terms_batch(robot.Q[:3], robot.DQ[:3])["M"].shape == (3, m.DOF, m.DOF)


def test_bad_batch_threads_raise_value_error(robot):
    m = robot.module
    Q = robot.Q[:5]
    for threads in (-1, 1025):
        with pytest.raises(ValueError, match=f"threads must be between 0 .* and 1024, got {threads}"):
            m.terms_batch(Q, Q, threads=threads)
        with pytest.raises(ValueError, match="threads must be"):
            m.forward_kinematics_batch(Q, threads=threads)
    with pytest.raises(TypeError, match="threads"):
        m.terms_batch(Q, Q, threads="2")


def test_dynamics_agree_with_pinocchio(robot):
    """inverse_dynamics vs rnea elementwise; forward_dynamics vs aba norm-wise (at the τ that
    rnea gives for q̈ ∈ [−5, 5]), max|ours − aba| ≤ 1e-9·max(1, max|aba|)."""
    m = robot.module
    worst = {"inverse_dynamics": 0.0, "forward_dynamics (norm-wise)": 0.0}
    for (q, dq), ddq in zip(robot.states, robot.DDQ):
        reference = robot.oracle.inverse_dynamics(q, dq, ddq)
        ours = m.inverse_dynamics(q, dq, ddq)
        np.testing.assert_allclose(ours, reference, rtol=RTOL, atol=ATOL, err_msg="inverse_dynamics")
        worst["inverse_dynamics"] = max(worst["inverse_dynamics"], scaled_error(ours, reference))
        ddq_fd = m.forward_dynamics(q, dq, reference)
        expected = robot.oracle.forward_dynamics(q, dq, reference)
        error = float(np.max(np.abs(ddq_fd - expected)) / max(1.0, np.max(np.abs(expected))))
        assert error <= RTOL, f"forward dynamics vs aba: {error:.3g}"
        worst["forward_dynamics (norm-wise)"] = max(worst["forward_dynamics (norm-wise)"], error)
    for key, value in worst.items():
        report("python module vs pinocchio", robot.name, term=key, worst_scaled_error=value,
               states=len(robot.states))
    for key, value in worst.items():  # after every figure is recorded
        assert_within_documented("python module vs pinocchio", robot.name, key, value)


def test_frames_terms_of_a_chain_are_its_terms(robot):
    """A chain's only frame is its tip: frames_terms holds terms' arrays with a frame axis."""
    m = robot.module
    assert m.FRAMES == 1 and len(m.FRAME_NAMES) == 1
    q, dq = robot.states[3]
    single, frames = m.terms(q, dq), m.frames_terms(q, dq)
    for key in ("M", "c", "g"):
        np.testing.assert_allclose(frames[key], single[key], rtol=1e-14, atol=1e-14)
    for key in ("J", "jdqd", "pos", "rot"):
        np.testing.assert_allclose(frames[key][0], single[key], rtol=1e-14, atol=1e-14)


def test_tree_module_describes_the_tree(tree):
    m = tree.module
    assert m.DOF == tree.oracle.dof > 6
    assert m.FRAMES == len(tree.oracle.frame_ids) == len(m.FRAME_NAMES) > 1
    assert len(m.JOINT_PARENTS) == m.DOF and m.JOINT_PARENTS[0] == -1


def test_tree_frames_agree_with_pinocchio(tree):
    """Every frame's pose, J, J̇q̇ and M, c, g of frames_terms, the per-frame single functions,
    inverse dynamics vs rnea and forward dynamics vs aba, on 100 random states."""
    m = tree.module
    worst: dict[str, float] = {}

    def check(key, ours, expected):
        assert ours.shape == expected.shape, key
        np.testing.assert_allclose(ours, expected, rtol=RTOL, atol=ATOL, err_msg=key)
        worst[key] = max(worst.get(key, 0.0), scaled_error(ours, expected))

    for (q, dq), ddq in zip(tree.states, tree.DDQ):
        references = tree.oracle.frame_terms(q, dq)
        ours = m.frames_terms(q, dq)
        positions, rotations = m.frames_forward_kinematics(q)
        jacobians = m.frames_jacobian(q)
        for f, reference in enumerate(references):
            check("pos", ours["pos"][f], reference.position)
            check("rot", ours["rot"][f], reference.rotation)
            check("J", ours["J"][f], reference.jacobian)
            check("jdqd", ours["jdqd"][f], reference.jacobian_dot_qdot)
            np.testing.assert_array_equal(positions[f], ours["pos"][f])
            np.testing.assert_array_equal(rotations[f], ours["rot"][f])
            np.testing.assert_allclose(jacobians[f], reference.jacobian, rtol=RTOL, atol=ATOL)
        check("M", ours["M"], references[0].mass_matrix)
        check("c", ours["c"], references[0].coriolis)
        check("g", ours["g"], references[0].gravity)
        check("inverse_dynamics", m.inverse_dynamics(q, dq, ddq), tree.oracle.inverse_dynamics(q, dq, ddq))
        tau = tree.oracle.inverse_dynamics(q, dq, ddq[::-1].copy())
        ddq_fd, expected = m.forward_dynamics(q, dq, tau), tree.oracle.forward_dynamics(q, dq, tau)
        error = float(np.max(np.abs(ddq_fd - expected)) / max(1.0, np.max(np.abs(expected))))
        assert error <= RTOL, f"forward dynamics vs aba: {error:.3g}"
        worst["forward_dynamics (norm-wise)"] = max(worst.get("forward_dynamics (norm-wise)", 0.0), error)
    for key, value in worst.items():
        report("python module vs pinocchio (tree)", tree.name, term=key, worst_scaled_error=value,
               states=len(tree.states))
    for key, value in worst.items():  # after every figure is recorded
        assert_within_documented("python module vs pinocchio (tree)", tree.name, key, value)


@pytest.mark.parametrize("function", ["frames_terms", "frames_forward_kinematics", "frames_jacobian",
                                      "inverse_dynamics", "forward_dynamics", "terms"])
def test_tree_batch_equals_single_calls_bit_for_bit(tree, function):
    assert_batch_equals_single_calls(tree.module, function, tree.Q, tree.DQ, tree.DDQ)


def test_batch_rows_do_not_depend_on_their_neighbours(robot):
    """`terms_batch` evaluates several states per kernel call (one per SIMD lane): a batch
    whose size is no multiple of the lane count, with one joint angle beyond the range of
    the lane sine polynomial (|q| > 1e5, evaluated by libm in that lane only), still equals
    the single calls bit for bit, and the far angle agrees with Pinocchio."""
    m = robot.module
    Q, DQ = robot.Q[:7].copy(), robot.DQ[:7].copy()
    Q[2, 0] = 3.0e5 + 0.25
    batch = m.terms_batch(Q, DQ)
    for b in range(len(Q)):
        single = m.terms(Q[b], DQ[b])
        for key, value in single.items():
            assert np.array_equal(batch[key][b], value), f"terms[{key!r}] row {b}"
    reference = robot.oracle.terms(Q[2], DQ[2])
    for key, field in TERM_FIELDS.items():
        np.testing.assert_allclose(batch[key][2], getattr(reference, field), rtol=RTOL, atol=ATOL, err_msg=key)


def test_batch_out_arrays_are_filled_in_place(robot):
    """`out=` a previous result: the same arrays come back, holding what a fresh call returns."""
    m = robot.module
    fresh = m.terms_batch(robot.Q, robot.DQ)
    out = m.terms_batch(robot.Q[::-1].copy(), robot.DQ)
    again = m.terms_batch(robot.Q, robot.DQ, out=out)
    assert set(again) == set(fresh)
    for key in fresh:
        assert again[key] is out[key]
        assert np.array_equal(again[key], fresh[key]), key
    jacobians = m.jacobian_batch(robot.Q)
    assert m.jacobian_batch(robot.Q, out=np.zeros_like(jacobians)).tobytes() == jacobians.tobytes()
    pose = m.forward_kinematics_batch(robot.Q)
    filled = m.forward_kinematics_batch(robot.Q, out=tuple(np.zeros_like(a) for a in pose))
    assert all(np.array_equal(a, b) for a, b in zip(filled, pose))


def test_bad_batch_out_raises_value_error(robot):
    m = robot.module
    Q = robot.Q[:5]
    good = m.terms_batch(Q, Q)
    cases = [
        ([], "out must be a dict of arrays"),
        ({k: v for k, v in good.items() if k != "M"}, "out has no key 'M'"),
        (dict(good, M=1), r"out\['M'\] must be a float64 NumPy array, got int"),
        (dict(good, M=good["M"].astype(np.float32)), r"out\['M'\] has dtype float32"),
        (dict(good, M=np.zeros((4,) + good["M"].shape[1:])), r"out\['M'\] has shape \(4,"),
        (dict(good, J=np.zeros(good["J"].shape[:1] + good["J"].shape[:0:-1]).transpose(0, 2, 1)),
         r"out\['J'\] must be C-contiguous"),
        (dict(good, c=good["g"]), r"out\['g'\]: .*borrowed"),
    ]
    for out, message in cases:
        with pytest.raises(ValueError, match=message):
            m.terms_batch(Q, Q, out=out)
    with pytest.raises(ValueError, match="out must be a tuple of 2 arrays"):
        m.forward_kinematics_batch(Q, out=good["pos"])


def test_empty_batch_has_the_right_shapes(robot):
    n = robot.module.DOF
    empty = np.zeros((0, n))
    out = robot.module.terms_batch(empty, empty)
    assert out["M"].shape == (0, n, n) and out["J"].shape == (0, 6, n) and out["pos"].shape == (0, 3)


def test_terms_batch_releases_the_gil(robot):
    """A Python thread counting while terms_batch runs in another one: with the GIL held
    through the batch it could not run at all; here it keeps running throughout."""
    states = 20_000
    rng = np.random.default_rng(7)
    Q = rng.uniform(-1, 1, (states, robot.module.DOF))
    started = time.perf_counter()
    robot.module.terms_batch(Q, Q)
    one_batch = time.perf_counter() - started
    stamps: list[float] = []
    window: list[float] = []

    def worker():
        window.append(time.perf_counter())
        for _ in range(5):
            robot.module.terms_batch(Q, Q)
        window.append(time.perf_counter())

    thread = threading.Thread(target=worker)
    thread.start()
    while thread.is_alive():
        stamps.append(time.perf_counter())
    thread.join()
    inside = np.array([t for t in stamps if window[0] <= t <= window[1]])
    assert len(inside) > 2, "the counting thread never ran during the batches"
    longest_gap = float(np.max(np.diff(np.concatenate([[window[0]], inside, [window[1]]]))))
    report("python module GIL release", robot.name, batch_seconds=one_batch, longest_gap_seconds=longest_gap)
    # Held GIL: one gap ≥ the whole batch (5 × one_batch). Released: gaps of a switch interval.
    assert longest_gap < 0.5 * (window[1] - window[0]), (longest_gap, window[1] - window[0])


def bad_inputs(n: int):
    good = np.zeros(n)
    nan, inf = good.copy(), good.copy()
    nan[1], inf[n - 1] = np.nan, -np.inf
    return [
        ((np.zeros(n + 1), good), f"q has shape ({n + 1},), expected ({n},)"),
        ((good, np.zeros(n - 1)), f"dq has shape ({n - 1},), expected ({n},)"),
        ((np.zeros((n, 1)), good), "q has shape"),
        ((np.zeros(n, dtype=np.float32), good), "q has dtype float32, expected float64"),
        ((np.zeros(n, dtype=np.int64), good), "q has dtype int64, expected float64"),
        ((good, nan), "dq[1] is NaN"),
        ((inf, good), f"q[{n - 1}] is -inf"),
        (("not a state", good), "q must be a float64 NumPy array or a sequence"),
        (([0.0] * (n + 2), good), f"q has {n + 2} values, expected {n}"),
        ((None, good), "q must be"),
    ]


def test_bad_single_input_raises_value_error(robot):
    for args, message in bad_inputs(robot.module.DOF):
        with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
            robot.module.terms(*args)
    with pytest.raises(ValueError, match="q must be"):
        robot.module.gravity({"q": 1})


def test_bad_batch_input_raises_value_error(robot):
    n = robot.module.DOF
    Q = np.zeros((4, n))
    nan = Q.copy()
    nan[2, 3] = np.nan
    cases = [
        ((np.zeros((4, n + 1)), Q), rf"Q has shape \(4, {n + 1}\), expected \(B, {n}\)"),
        ((Q, np.zeros((3, n))), "DQ has 3 rows but Q has 4"),
        ((np.zeros(n), Q), "Q has shape"),
        ((np.zeros((2, 2, n)), Q), "expected 2 dimension"),
        ((Q.astype(np.float32), Q), "Q has dtype float32"),
        ((Q, nan), r"DQ\[2, 3\] is NaN"),
        ((Q.tolist(), Q), "Q must be a float64 NumPy array"),
    ]
    for args, message in cases:
        with pytest.raises(ValueError, match=message):
            robot.module.terms_batch(*args)
