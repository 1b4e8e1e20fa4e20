"""A second co-simulation engine and an independent checker on the built FMUs.

- libcosim (Open Simulation Platform, PyPI `libcosimpy`) closes the controller–plant loop
  of arm7 and the Panda (circle reference, operational-space inverse dynamics, 1 s at
  1 ms); FMPy running libcosim's coupling scheme (libcosim_master.run_fmpy_jacobi) gives
  the same plant state and torques to ≤ 2e-11 (relative, floor 1; issue 13 asks ≤ 1e-9). The project's
  Gauss–Seidel master (mil.cosim) applies each torque one step earlier: its run differs by
  far more than that, so the comparison would catch a shifted or wrongly wired loop, and
  both track the circle equally well.
- `fmutool -check` (PyPI fmu-manipulation-toolbox: XSD and semantic checks) reports no
  error on any built FMU, and does report one on an FMU whose modelDescription lacks guid.
"""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mil.cosim import CoSimulation
from libcosim_master import run_fmpy_jacobi, run_libcosim, worst_relative_difference
from repo_paths import fmu_path
from figures_table import SCALED_ERROR_FLOOR, assert_within_documented
from tracking_metrics import report

STOP_TIME, STEP = 1.0, 1e-3
CIRCLE = {"reference": 2}
# Issue 13 asks for ≤ 1e-9; measured worst 2.3e-12 (arm7 τ), so the test holds it to 10× that.
TOLERANCE = 2e-11
FMUS = [(robot, role) for robot in ("arm7", "panda", "ur5") for role in ("controller", "plant")]


def dof_of(record) -> int:
    return sum(1 for name in record.controller_names if name.startswith("tau["))


@pytest.fixture(scope="module", params=["arm7", "panda"])
def loops(request):
    robot = request.param
    controller, plant = fmu_path(robot, "controller"), fmu_path(robot, "plant")
    libcosim = run_libcosim(controller, plant, STOP_TIME, STEP, CIRCLE)
    fmpy = run_fmpy_jacobi(controller, plant, STOP_TIME, STEP, CIRCLE)
    return robot, libcosim, fmpy


def test_libcosim_closed_loop_equals_fmpy(loops):
    robot, libcosim, fmpy = loops
    n = dof_of(libcosim)
    assert n > 0 and libcosim.plant_names == fmpy.plant_names
    assert libcosim.controller_names == fmpy.controller_names
    np.testing.assert_array_equal(libcosim.time, fmpy.time)
    worst = {}
    for label, ours, theirs in [
        ("q", libcosim.plant_vector("q", n), fmpy.plant_vector("q", n)),
        ("dq", libcosim.plant_vector("dq", n), fmpy.plant_vector("dq", n)),
        ("tau", libcosim.controller_vector("tau", n), fmpy.controller_vector("tau", n)),
        ("all outputs", np.hstack([libcosim.plant, libcosim.controller]), np.hstack([fmpy.plant, fmpy.controller])),
    ]:
        assert np.all(np.isfinite(ours))
        worst[label] = worst_relative_difference(ours, theirs)
        assert worst[label] <= TOLERANCE, f"{robot} {label}: {worst[label]:.3g}"
    # The loop really moved: the arm left its initial configuration and tracked.
    q = libcosim.plant_vector("q", n)
    assert np.max(np.abs(q[-1] - q[0])) > 0.05
    report("libcosim vs fmpy", robot, steps=len(libcosim.time), **{f"worst_{k}": v for k, v in worst.items()})
    # Within 10× of the generated table libcosim of docs/validation.md.
    for label in ("all outputs", "tau", "q"):
        assert_within_documented(worst[label], "libcosim vs fmpy", robot, f"worst_{label}", floor=SCALED_ERROR_FLOOR)


def test_gauss_seidel_master_differs_but_tracks_alike(loops):
    robot, libcosim, _ = loops
    n = dof_of(libcosim)
    result = CoSimulation(fmu_path(robot, "controller"), fmu_path(robot, "plant"), stop_time=STOP_TIME, step=STEP,
                          controller_parameters=CIRCLE).run()
    q_gs = result.vector("plant.q", n)[1:]  # rows at t = h … stop_time, as libcosim records them
    shift = worst_relative_difference(libcosim.plant_vector("q", n), q_gs)
    assert shift > 1e3 * TOLERANCE, f"Gauss–Seidel and Jacobi loops agree to {shift:.3g}: comparison is blind"
    # Tracking over the second half (after the approach to the circle): RMS position error.
    tail = libcosim.time >= 0.5 * STOP_TIME
    err_libcosim = libcosim.controller[tail, libcosim.controller_names.index("err_pos")]
    err_gs = result.signal("controller.err_pos")[1:][tail]
    rms_libcosim, rms_gs = (float(np.sqrt(np.mean(e ** 2))) for e in (err_libcosim, err_gs))
    report("libcosim vs gauss-seidel", robot, q_difference=shift, rms_err_pos_libcosim=rms_libcosim,
           rms_err_pos_gauss_seidel=rms_gs)
    assert rms_libcosim <= 2.0 * rms_gs + 1e-5
    for field, value in (("rms_err_pos_libcosim", rms_libcosim), ("rms_err_pos_gauss_seidel", rms_gs)):
        assert_within_documented(value, "libcosim vs gauss-seidel", robot, field)


def fmutool_check(path: Path) -> tuple[int, str]:
    fmutool = Path(sys.executable).parent / "fmutool"
    result = subprocess.run([str(fmutool), "-input", str(path), "-check"], capture_output=True, text=True,
                            timeout=120)
    return result.returncode, result.stdout + result.stderr


def problems_in(output: str) -> list[str]:
    return [line for line in output.splitlines() if re.match(r"\s*(WARNING|ERROR|CRITICAL)\b", line)]


@pytest.mark.parametrize(("robot", "role"), FMUS, ids=lambda value: str(value))
def test_fmutool_check_finds_no_problem(robot, role):
    code, output = fmutool_check(fmu_path(robot, role))
    assert code == 0, output
    assert problems_in(output) == [], output
    assert "This FMU seems to be compliant with FMI-2.0" in output, output
    assert "No semantic error against the FMI-2 standard" in output, output


def test_fmutool_check_reports_a_broken_fmu(tmp_path):
    source = fmu_path("arm7", "controller")
    broken = tmp_path / "arm7_controller.fmu"
    with zipfile.ZipFile(source) as original, zipfile.ZipFile(broken, "w") as copy:
        for item in original.infolist():
            data = original.read(item)
            if item.filename == "modelDescription.xml":
                data = re.sub(rb'\sguid="[^"]*"', b"", data, count=1)
            copy.writestr(item, data)
    _, output = fmutool_check(broken)
    assert any("guid" in line for line in problems_in(output)), output
