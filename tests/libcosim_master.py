"""The controller–plant loop through libcosim (the Open Simulation Platform's co-simulation
engine, PyPI `libcosimpy`), and the same coupling scheme written on FMPy for comparison.

libcosim's fixed-step algorithm is a Jacobi scheme: at every communication point both
FMUs step from t to t + h with the inputs they hold, then every connection is transferred
(the outputs read right after the steps, then the inputs set). In initialization mode the
connections are transferred once per FMU before leaving it, so the controller starts from
the plant's initial state and the plant from the controller's first torque. So the torque
applied over [t, t + h] is the controller's output after its own step to t, computed from
q(t − h): one communication step later than with the Gauss–Seidel master of mil.cosim.

`run_libcosim` and `run_fmpy_jacobi` run that scheme with the two engines and record the
Real outputs of both FMUs right after every step, t = h … stop_time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
from fmpy import read_model_description
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from mil.cosim import Accessor, CoSimulationError, FmuInstance, vector_names


@dataclass
class LoopRecord:
    """One row per communication point: time, then `names` (plant outputs, controller outputs)."""

    time: np.ndarray
    plant: np.ndarray  # (points, len(plant_names))
    controller: np.ndarray  # (points, len(controller_names))
    plant_names: list[str]
    controller_names: list[str]

    def plant_vector(self, name: str, length: int) -> np.ndarray:
        return self.plant[:, [self.plant_names.index(n) for n in vector_names(name, length)]]

    def controller_vector(self, name: str, length: int) -> np.ndarray:
        return self.controller[:, [self.controller_names.index(n) for n in vector_names(name, length)]]


def _connections(controller_fmu: Path, plant_fmu: Path):
    """(variables of each FMU by name, [(from FMU, output, to FMU, input)] connected by name)."""
    variables = {role: {v.name: v for v in read_model_description(str(path)).modelVariables}
                 for role, path in (("controller", controller_fmu), ("plant", plant_fmu))}
    links = []
    for source, target in (("plant", "controller"), ("controller", "plant")):
        for name, variable in variables[target].items():
            if variable.causality == "input" and name in variables[source] \
                    and variables[source][name].causality == "output":
                links.append((source, name, target, name))
    if not any(target == "plant" for _, _, target, _ in links):
        raise CoSimulationError("no controller output feeds a plant input")
    return variables, links


def _real_outputs(variables) -> list[str]:
    return [name for name, v in variables.items() if v.causality == "output" and v.type == "Real"]


def run_libcosim(controller_fmu: Path, plant_fmu: Path, stop_time: float, step: float,
                 controller_parameters: Mapping[str, float] = {},
                 plant_parameters: Mapping[str, float] = {}) -> LoopRecord:
    """The loop in a libcosim execution: two local slaves, connections by name, initial
    values for the parameters, a last-value observer read after each step."""
    variables, links = _connections(controller_fmu, plant_fmu)
    log_output_level(CosimLogLevel.ERROR)
    step_ns = int(round(step * 1e9))
    if step_ns <= 0 or abs(step_ns * 1e-9 - step) > 1e-15:
        raise CoSimulationError(f"step {step} s is not a whole number of nanoseconds")
    execution = CosimExecution.from_step_size(step_ns)
    index = {
        "controller": execution.add_local_slave(CosimLocalSlave(str(controller_fmu), "controller")),
        "plant": execution.add_local_slave(CosimLocalSlave(str(plant_fmu), "plant")),
    }
    for source, out_name, target, in_name in links:
        kind = variables[source][out_name].type
        if kind != "Real":
            raise CoSimulationError(f"{source}.{out_name}: only Real connections are used, got {kind}")
        status = execution.connect_real_variables(index[source], variables[source][out_name].valueReference,
                                                  index[target], variables[target][in_name].valueReference)
        if status != 0:  # libcosim's C status: 0 success, -1 failure
            raise CoSimulationError(f"libcosim refused {source}.{out_name} → {target}.{in_name}")
    for role, values in (("controller", controller_parameters), ("plant", plant_parameters)):
        for name, value in values.items():
            variable = variables[role].get(name)
            if variable is None:
                raise CoSimulationError(f"{role} has no variable {name!r}")
            reference = variable.valueReference
            if variable.type == "Real":
                ok = execution.real_initial_value(index[role], reference, float(value))
            elif variable.type in ("Integer", "Enumeration"):
                ok = execution.integer_initial_value(index[role], reference, int(round(value)))
            elif variable.type == "Boolean":
                ok = execution.boolean_initial_value(index[role], reference, bool(value))
            else:
                raise CoSimulationError(f"{role}.{name}: unsupported type {variable.type}")
            if not ok:
                raise CoSimulationError(f"libcosim refused the initial value {role}.{name} = {value}")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    names = {role: _real_outputs(variables[role]) for role in index}
    references = {role: [variables[role][n].valueReference for n in names[role]] for role in index}
    steps = int(round(stop_time / step))
    rows = {role: np.zeros((steps, len(names[role]))) for role in index}
    for k in range(steps):
        if not execution.step(1):
            raise CoSimulationError(f"libcosim step {k + 1} failed: {execution.status()}")
        for role in index:
            rows[role][k] = observer.last_real_values(index[role], references[role])
    status = execution.status()
    if status.current_time != steps * step_ns or status.error_code != 0:  # 0: success
        raise CoSimulationError(f"libcosim stopped at {status.current_time} ns: {status}")
    return LoopRecord(np.arange(1, steps + 1) * step, rows["plant"], rows["controller"],
                      names["plant"], names["controller"])


def run_fmpy_jacobi(controller_fmu: Path, plant_fmu: Path, stop_time: float, step: float,
                    controller_parameters: Mapping[str, float] = {},
                    plant_parameters: Mapping[str, float] = {}) -> LoopRecord:
    """libcosim's scheme with FMPy: transfer in initialization mode, then at each point step
    both FMUs and transfer (outputs read first, then inputs set)."""
    variables, links = _connections(controller_fmu, plant_fmu)
    controller = FmuInstance(controller_fmu, "controller")
    plant = FmuInstance(plant_fmu, "plant")
    instances = {"controller": controller, "plant": plant}
    try:
        names = {role: _real_outputs(variables[role]) for role in instances}
        readers = {role: Accessor(instances[role], names[role]) for role in instances}
        writers = {role: Accessor(instances[role], [i for _, _, t, i in links if t == role]) for role in instances}
        sources = {role: [(s, names[s].index(o)) for s, o, t, _ in links if t == role] for role in instances}
        values = {role: np.zeros(len(names[role])) for role in instances}

        def transfer() -> None:
            for role in instances:
                readers[role].get(values[role])
            for role in instances:
                writers[role].set([values[s][i] for s, i in sources[role]])

        plant.start(0.0, plant_parameters)
        controller.start(0.0, controller_parameters)
        for _ in instances:  # one transfer per FMU, as libcosim's initialization does
            transfer()
        controller.slave.exitInitializationMode()
        plant.slave.exitInitializationMode()
        steps = int(round(stop_time / step))
        rows = {role: np.zeros((steps, len(names[role]))) for role in instances}
        for k in range(steps):
            for instance in (controller, plant):
                instance.slave.doStep(currentCommunicationPoint=k * step, communicationStepSize=step)
            transfer()  # reads every output right after the steps: the recorded row
            for role in instances:
                rows[role][k] = values[role]
    finally:
        controller.close()
        plant.close()
    return LoopRecord(np.arange(1, steps + 1) * step, rows["plant"], rows["controller"],
                      names["plant"], names["controller"])


def worst_relative_difference(a: np.ndarray, b: np.ndarray, floor: float = 1.0) -> float:
    """max |a − b| / max(floor, |b|) (elementwise)."""
    return float(np.max(np.abs(a - b) / np.maximum(floor, np.abs(b))))

