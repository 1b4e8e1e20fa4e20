"""The co-simulation master (mil.cosim) on toy FMUs whose closed loop has a closed-form solution.

Plant: m q̈ = τ integrated exactly with τ held over a step; controller: τ = kp (p_d − q) − kd q̇
with direct feedthrough. With the master's ordering (plant outputs at t → controller
inputs → controller outputs at t → plant input → step) the sampled loop is
    τ_k = kp (p_d(t_k) − q_k) − kd q̇_k,  q_{k+1} = q_k + h q̇_k + h² τ_k / 2m,  q̇_{k+1} = q̇_k + h τ_k / m,
so any extra delay, a mis-connection or a parameter change at the wrong instant shows up.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from mil.cosim import CoSimulation, CoSimulationError, ParameterChange
from toy_fmu.build_toy_fmus import build_toy_fmu

MASS, Q0, H = 2.0, 0.3, 1e-3


@pytest.fixture(scope="module")
def toy_fmus(tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("toy_fmus")
    return build_toy_fmu("controller", out_dir), build_toy_fmu("plant", out_dir)


def desired(t: float) -> float:
    return 0.1 * np.sin(2 * np.pi * t)


def closed_form(points: int, kp_of_t) -> tuple[np.ndarray, np.ndarray]:
    """q_k and τ_k of the sampled loop (same floating-point operations as the toy FMUs)."""
    q, dq = Q0, 0.0
    qs, taus = np.zeros(points), np.zeros(points)
    for k in range(points):
        t = k * H
        tau = kp_of_t(t) * (desired(t) - q) - 20.0 * dq
        qs[k], taus[k] = q, tau
        acceleration = tau / MASS
        q += H * dq + 0.5 * H * H * acceleration
        dq += H * acceleration
    return qs, taus


def test_master_reproduces_the_sampled_closed_loop(toy_fmus, tmp_path):
    controller, plant = toy_fmus
    csv_path = tmp_path / "run.csv"
    result = CoSimulation(controller, plant, stop_time=1.0, step=H,
                          controller_parameters={"kp[1]": 100.0},
                          plant_parameters={"q0[1]": Q0, "mass": MASS},
                          external_inputs=lambda t: {"p_d[1]": desired(t)},
                          changes=(ParameterChange(0.5, "controller", {"kp[1]": 400.0}),),
                          csv_path=csv_path).run()
    q_expected, tau_expected = closed_form(1001, lambda t: 100.0 if t < 0.5 - H / 2 else 400.0)
    np.testing.assert_allclose(result.time, np.arange(1001) * H, rtol=0, atol=1e-15)
    np.testing.assert_allclose(result.signal("plant.q[1]"), q_expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(result.signal("controller.tau[1]"), tau_expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(result.signal("input.p_d[1]"), [desired(t) for t in result.time], atol=0)
    with csv_path.open() as file:
        rows = list(csv.reader(file))
    assert rows[0][0] == "time" and "plant.q[1]" in rows[0] and len(rows) == 1002
    column = rows[0].index("plant.q[1]")
    assert float(rows[-1][column]) == pytest.approx(q_expected[-1], rel=1e-12)


def test_a_one_step_delay_would_be_detected(toy_fmus):
    """The closed form with τ computed from the previous sample differs measurably (the test can fail)."""
    controller, plant = toy_fmus
    result = CoSimulation(controller, plant, stop_time=0.2, step=H, plant_parameters={"q0[1]": Q0},
                          external_inputs=lambda t: {"p_d[1]": desired(t)}).run()
    q, dq, delayed = Q0, 0.0, []
    tau_previous = 0.0
    for k in range(201):
        delayed.append(q)
        tau = 100.0 * (desired(k * H) - q) - 20.0 * dq
        q += H * dq + 0.5 * H * H * tau_previous / MASS
        dq += H * tau_previous / MASS
        tau_previous = tau
    assert np.max(np.abs(result.signal("plant.q[1]") - np.array(delayed))) > 1e-6


def test_unknown_external_input_is_an_error(toy_fmus):
    controller, plant = toy_fmus
    with pytest.raises(CoSimulationError, match="not controller inputs"):
        CoSimulation(controller, plant, stop_time=0.01, external_inputs=lambda t: {"no_such[1]": 0.0}).run()
    with pytest.raises(CoSimulationError, match="already connected"):
        CoSimulation(controller, plant, stop_time=0.01, external_inputs=lambda t: {"q[1]": 0.0}).run()


def test_unknown_parameter_is_an_error(toy_fmus):
    controller, plant = toy_fmus
    with pytest.raises(CoSimulationError, match="no variable"):
        CoSimulation(controller, plant, stop_time=0.01, controller_parameters={"kp[9]": 1.0}).run()


def test_toy_fmus_are_valid(toy_fmus):
    from fmpy.validation import validate_fmu

    for fmu in toy_fmus:
        assert validate_fmu(str(fmu)) == []


def test_ssp_packaging_runs_with_fmpy_ssp_master(toy_fmus, tmp_path):
    """The SSP path (ssp_system.py + fmpy.ssp) couples by name: the toy loop settles at p_d = 0."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    from ssp_system import write_ssp

    controller, plant = toy_fmus
    ssp = write_ssp(tmp_path / "toy.ssp", controller, plant)
    parameters = ParameterSet(name="toy", parameters=[Parameter(name="plant.q0[1]", value=Q0)])
    result = simulate_ssp(str(ssp), stop_time=2.0, step_size=H, parameter_set=parameters)
    q = result["plant.q[1]"]
    assert abs(q[0] - Q0) < 1e-3  # started at q0
    assert abs(q[-1]) < 1e-4  # kp = 100, kd = 20, m = 2: settled by t = 2 s
