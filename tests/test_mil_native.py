"""The native stepping loop (mil._native, Rust) against the FMPy reference master: the same
co-simulation, the same numbers to 1e-12 — on the toy FMUs with a closed-form loop, and on
the arm7 FMUs with external inputs, an internal reference, payload and friction."""

from __future__ import annotations

import numpy as np
import pytest

from figures_table import SCALED_ERROR_FLOOR, assert_within_documented
from mil.cosim import CoSimulation, CoSimulationError, ExternalTable, read_plant_pose, vector_names
from repo_paths import fmu_path
from scenarios import PANDA_READY
from toy_fmu.build_toy_fmus import build_toy_fmu
from tracking_metrics import report

SCENARIO = "native loop vs fmpy"


def assert_same(native, reference, run: str, tolerance=1e-12):
    """Every signal within `tolerance` (relative to max(1, its range)); the worst relative
    difference is recorded as `run` and held within 10× of the generated table mil-native of
    docs/validation.md §2 (round-off below 1e-15 always passes)."""
    assert list(native.signals) == list(reference.signals)
    np.testing.assert_array_equal(native.time, reference.time)
    worst = 0.0
    for key in reference.signals:
        scale = max(1.0, float(np.max(np.abs(reference.signals[key]))))
        difference = float(np.max(np.abs(native.signals[key] - reference.signals[key])))
        assert difference <= tolerance * scale, f"{key}: native and FMPy differ by {difference:.3e}"
        worst = max(worst, difference / scale)
    report(SCENARIO, run, signals=len(reference.signals), steps=len(reference.time), worst_relative_difference=worst)
    assert_within_documented(worst, SCENARIO, run, "worst_relative_difference", floor=SCALED_ERROR_FLOOR)


def both(**kwargs):
    return (CoSimulation(backend="native", **kwargs).run(), CoSimulation(backend="fmpy", **kwargs).run())


def test_toy_closed_loop_agrees(tmp_path):
    controller, plant = build_toy_fmu("controller", tmp_path), build_toy_fmu("plant", tmp_path)
    times = np.arange(501) * 1e-3
    table = ExternalTable(("p_d[1]",), (0.1 * np.sin(2 * np.pi * times))[:, None])
    native, reference = both(controller_fmu=controller, plant_fmu=plant, stop_time=0.5, step=1e-3,
                             controller_parameters={"kp[1]": 100.0},
                             plant_parameters={"q0[1]": 0.3, "mass": 2.0}, external_inputs=table)
    assert_same(native, reference, "toy closed loop")
    assert np.ptp(native.signal("plant.q[1]")) > 0.1  # it moved


def arm7_home():
    position, quaternion = read_plant_pose(fmu_path("arm7", "plant"), PANDA_READY)
    return position, quaternion, dict(zip(vector_names("q0", 7), PANDA_READY))


def test_arm7_regulation_with_external_inputs_agrees():
    position, quaternion, plant = arm7_home()
    plant.update({"payload_mass": 0.7, "friction[2]": 0.4})
    row = np.concatenate([position + [0.03, -0.02, 0.01], quaternion, np.zeros(12)])
    names = tuple(vector_names("p_d", 3) + vector_names("quat_d", 4) + vector_names("v_d", 6) + vector_names("a_d", 6))
    native, reference = both(controller_fmu=fmu_path("arm7", "controller"), plant_fmu=fmu_path("arm7", "plant"),
                             stop_time=0.4, step=1e-3, controller_parameters={"law": 4, "reference": 0},
                             plant_parameters=plant, external_inputs=ExternalTable(names, np.tile(row, (401, 1))))
    assert_same(native, reference, "arm7 regulation, external inputs, payload, friction")
    assert np.linalg.norm(native.vector("plant.p", 3)[-1] - position) > 0.01  # it moved toward the target


def test_arm7_internal_circle_agrees_and_callable_inputs_are_sampled():
    position, quaternion, plant = arm7_home()
    controller = {"law": 2, "reference": 2, "ref_radius": 0.05, "ref_frequency": 1.0, "use_damping_ratio": False,
                  **dict(zip(vector_names("ref_center", 3), position - [0.05, 0.0, 0.0])),
                  **dict(zip(vector_names("ref_quat", 4), quaternion)),
                  **{f"kp[{i}]": 1000.0 for i in (1, 2, 3)}, **{f"kd[{i}]": 100.0 for i in (1, 2, 3)},
                  **{f"kp[{i}]": 50.0 for i in (4, 5, 6)}, **{f"kd[{i}]": 3.0 for i in (4, 5, 6)}}
    native, reference = both(controller_fmu=fmu_path("arm7", "controller"), plant_fmu=fmu_path("arm7", "plant"),
                             stop_time=0.3, step=2e-3, controller_parameters=controller, plant_parameters=plant,
                             external_inputs=lambda t: dict(zip(vector_names("q_null", 7), PANDA_READY)))
    assert_same(native, reference, "arm7 internal circle")


def test_native_backend_reports_bad_set_ups():
    with pytest.raises(CoSimulationError, match="parameter changes"):
        from mil.cosim import ParameterChange

        CoSimulation(fmu_path("arm7", "controller"), fmu_path("arm7", "plant"), stop_time=0.01, backend="native",
                     changes=(ParameterChange(0.0, "plant", {"payload_mass": 1.0}),)).run()
    with pytest.raises(CoSimulationError, match="no variable 'no_such'"):
        CoSimulation(fmu_path("arm7", "controller"), fmu_path("arm7", "plant"), stop_time=0.01, backend="native",
                     plant_parameters={"no_such": 1.0}).run()
    with pytest.raises(CoSimulationError, match="external table has shape"):
        CoSimulation(fmu_path("arm7", "controller"), fmu_path("arm7", "plant"), stop_time=0.01, backend="native",
                     external_inputs=ExternalTable(("p_d[1]",), np.zeros((3, 1)))).run()


def test_fmi_error_from_the_fmu_is_raised_with_its_message():
    # payload_mass < 0 is outside the FMU's declared minimum: the FMU rejects it in fmi2SetReal.
    with pytest.raises(RuntimeError, match="fmi2SetReal"):
        CoSimulation(fmu_path("arm7", "controller"), fmu_path("arm7", "plant"), stop_time=0.01, backend="native",
                     plant_parameters={"payload_mass": -1.0}).run()
