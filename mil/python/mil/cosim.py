"""A fixed-step co-simulation master for one controller FMU and one plant FMU (FMI 2.0 CS).

Two backends run the same loop: `backend="fmpy"` (the reference, on FMPy's low-level
`FMU2Slave`) and `backend="native"` (the Rust loop of `mil._native`, which calls the same
FMI functions in the same order without Python in the loop; it agrees with FMPy to 1e-12,
see tests/test_mil_native.py). At every communication point t:
  1. the plant's outputs at t are read,
  2. the controller's inputs are set (connected ones from the plant, by variable name,
     plus external inputs from a callable of t),
  3. the controller's outputs are read at the same t (direct feedthrough: τ(t) depends on q(t)),
  4. the plant's inputs are set from them (τ),
  5. both FMUs step from t to t + h.
Connections are made by name: every controller input that is also a plant output
(q[i], dq[i]) and every plant input that is also a controller output (tau[i]).
"""

from __future__ import annotations

import csv
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ExternalInputs = Callable[[float], Mapping[str, float]]
BACKENDS = ("fmpy", "native")


@dataclass(frozen=True)
class ExternalTable:
    """External controller inputs sampled at every communication point: values[k, j] is
    input names[j] at t_k = k h (for the native backend, which has no Python in the loop)."""

    names: tuple[str, ...]
    values: np.ndarray

    def __call__(self, time: float) -> dict[str, float]:
        raise CoSimulationError("ExternalTable is indexed by communication point, not called")


class CoSimulationError(RuntimeError):
    """Bad names, types or connections in a co-simulation set-up."""


def vector_names(name: str, length: int) -> list[str]:
    """Structured names of a 1-based vector variable: name[1] … name[length]."""
    return [f"{name}[{i}]" for i in range(1, length + 1)]


class Accessor:
    """Get or set a fixed list of variables of one FMU with one call per type."""

    def __init__(self, fmu: "FmuInstance", names: Sequence[str]):
        self.names = list(names)
        self.fmu = fmu
        self.groups: dict[str, tuple[list[int], list[int]]] = {}
        for position, name in enumerate(self.names):
            variable = fmu.variable(name)
            kind = "Integer" if variable.type == "Enumeration" else variable.type
            if kind not in ("Real", "Integer", "Boolean"):
                raise CoSimulationError(f"{fmu.name}.{name} has unsupported type {variable.type}")
            positions, references = self.groups.setdefault(kind, ([], []))
            positions.append(position)
            references.append(variable.valueReference)

    def get(self, out: np.ndarray) -> None:
        """Read the variables into out (as float)."""
        slave = self.fmu.slave
        for kind, (positions, references) in self.groups.items():
            if kind == "Real":
                out[positions] = slave.getReal(references)
            elif kind == "Integer":
                out[positions] = slave.getInteger(references)
            else:
                out[positions] = [1.0 if value else 0.0 for value in slave.getBoolean(references)]

    def set(self, values: Sequence[float]) -> None:
        """Write the variables from values (in the order of names)."""
        slave = self.fmu.slave
        for kind, (positions, references) in self.groups.items():
            chunk = [values[p] for p in positions]
            if kind == "Real":
                slave.setReal(references, [float(v) for v in chunk])
            elif kind == "Integer":
                slave.setInteger(references, [int(round(v)) for v in chunk])
            else:
                slave.setBoolean(references, [bool(v) for v in chunk])


class FmuInstance:
    """One instantiated co-simulation FMU, addressed by variable name."""

    def __init__(self, path: Path, name: str):
        self.name = name
        self.description = read_model_description(str(path))
        if self.description.coSimulation is None:
            raise CoSimulationError(f"{path} is not a co-simulation FMU")
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.unzip_dir = extract(str(path))
        self.slave = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.instantiated = False

    def variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            raise CoSimulationError(f"{self.name} has no variable {name!r}") from None

    def names_with(self, causality: str) -> list[str]:
        return [v.name for v in self.description.modelVariables if v.causality == causality]

    def set(self, values: Mapping[str, float]) -> None:
        """Set variables by name (parameters, inputs), converting to each variable's type."""
        if values:
            Accessor(self, list(values)).set(list(values.values()))

    def get(self, names: Sequence[str]) -> np.ndarray:
        out = np.zeros(len(names))
        Accessor(self, names).get(out)
        return out

    def start(self, start_time: float, parameters: Mapping[str, float]) -> None:
        """instantiate, setupExperiment, set parameters, enterInitializationMode."""
        self.slave.instantiate()
        self.instantiated = True
        self.slave.setupExperiment(startTime=start_time)
        self.set(parameters)
        self.slave.enterInitializationMode()

    def close(self) -> None:
        if self.instantiated:
            self.slave.terminate()
            self.slave.freeInstance()
            self.instantiated = False
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


@dataclass(frozen=True)
class ParameterChange:
    """Set `values` on `target` ('controller' or 'plant') at communication point `time`."""

    time: float
    target: str
    values: Mapping[str, float]


@dataclass
class CoSimulationResult:
    """Recorded signals, one row per communication point; keys 'controller.x', 'plant.x', 'input.x'."""

    time: np.ndarray
    signals: dict[str, np.ndarray]
    step: float

    def signal(self, key: str) -> np.ndarray:
        try:
            return self.signals[key]
        except KeyError:
            raise CoSimulationError(f"no recorded signal {key!r}") from None

    def vector(self, key: str, length: int) -> np.ndarray:
        """(points, length) array of the vector signal key[1..length], e.g. vector('plant.q', 7)."""
        return np.column_stack([self.signal(name) for name in vector_names(key, length)])

    def write_csv(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        keys = list(self.signals)
        with path.open("w", newline="") as file:
            writer = csv.writer(file)
            writer.writerow(["time", *keys])
            columns = np.column_stack([self.time, *(self.signals[k] for k in keys)])
            writer.writerows(columns.tolist())


@dataclass
class CoSimulation:
    """Controller FMU + plant FMU coupled at a fixed communication step."""

    controller_fmu: Path
    plant_fmu: Path
    stop_time: float
    step: float = 1e-3
    controller_parameters: Mapping[str, float] = field(default_factory=dict)
    plant_parameters: Mapping[str, float] = field(default_factory=dict)
    external_inputs: ExternalInputs | None = None
    changes: Iterable[ParameterChange] = ()
    csv_path: Path | None = None
    backend: str = "fmpy"

    @property
    def points(self) -> int:
        return int(round(self.stop_time / self.step)) + 1

    def run(self) -> CoSimulationResult:
        if not (self.step > 0 and np.isfinite(self.step)) or not (self.stop_time >= 0 and np.isfinite(self.stop_time)):
            raise CoSimulationError(f"need step > 0 and stop_time ≥ 0, got {self.step}, {self.stop_time}")
        if self.backend not in BACKENDS:
            raise CoSimulationError(f"unknown backend {self.backend!r} (one of {', '.join(BACKENDS)})")
        if isinstance(self.external_inputs, ExternalTable) and self.external_inputs.values.shape != (
                self.points, len(self.external_inputs.names)):
            raise CoSimulationError(f"external table has shape {self.external_inputs.values.shape}, "
                                    f"need ({self.points}, {len(self.external_inputs.names)})")
        if self.backend == "native":
            from mil.native_loop import run_native

            result = run_native(self)
            if self.csv_path is not None:
                result.write_csv(self.csv_path)
            return result
        controller = FmuInstance(self.controller_fmu, "controller")
        plant = FmuInstance(self.plant_fmu, "plant")
        try:
            result = self._run(controller, plant)
        finally:
            controller.close()
            plant.close()
        if self.csv_path is not None:
            result.write_csv(self.csv_path)
        return result

    def _run(self, controller: FmuInstance, plant: FmuInstance) -> CoSimulationResult:
        plant_outputs = plant.names_with("output")
        controller_outputs = controller.names_with("output")
        controller_inputs = controller.names_with("input")
        from_plant = [name for name in controller_inputs if name in plant_outputs]
        to_plant = [name for name in plant.names_with("input")]
        unconnected = [name for name in to_plant if name not in controller_outputs]
        if unconnected:
            raise CoSimulationError(f"plant inputs without a controller output: {unconnected}")
        external_names = self._external_names(controller_inputs, from_plant)

        read_plant = Accessor(plant, plant_outputs)
        read_controller = Accessor(controller, controller_outputs)
        write_controller = Accessor(controller, from_plant + external_names)
        write_plant = Accessor(plant, to_plant)
        plant_index = {name: i for i, name in enumerate(plant_outputs)}
        controller_index = {name: i for i, name in enumerate(controller_outputs)}
        feed_controller = [plant_index[name] for name in from_plant]
        feed_plant = [controller_index[name] for name in to_plant]

        points = self.points
        plant_values = np.zeros(len(plant_outputs))
        controller_values = np.zeros(len(controller_outputs))
        controller_in = np.zeros(len(from_plant) + len(external_names))
        record = np.zeros((points, len(plant_outputs) + len(controller_outputs) + len(external_names)))
        pending = sorted(self.changes, key=lambda change: change.time)
        instances = {"controller": controller, "plant": plant}
        for change in pending:
            if change.target not in instances:
                raise CoSimulationError(f"parameter change for unknown FMU {change.target!r}")

        plant.start(0.0, self.plant_parameters)
        plant.slave.exitInitializationMode()
        controller.start(0.0, self.controller_parameters)

        def set_controller_inputs(time: float) -> None:
            read_plant.get(plant_values)
            controller_in[: len(from_plant)] = plant_values[feed_controller]
            if external_names:
                if isinstance(self.external_inputs, ExternalTable):
                    controller_in[len(from_plant) :] = self.external_inputs.values[int(round(time / self.step))]
                else:
                    inputs = self.external_inputs(time)
                    controller_in[len(from_plant) :] = [inputs[name] for name in external_names]
            write_controller.set(controller_in)

        def exchange(time: float) -> None:
            set_controller_inputs(time)
            read_controller.get(controller_values)
            write_plant.set(controller_values[feed_plant])

        set_controller_inputs(0.0)  # the controller initializes from the plant's initial state
        controller.slave.exitInitializationMode()
        for k in range(points):
            time = k * self.step
            while pending and pending[0].time <= time + 0.5 * self.step:
                change = pending.pop(0)
                instances[change.target].set(change.values)
            exchange(time)
            record[k, : len(plant_values)] = plant_values
            record[k, len(plant_values) : len(plant_values) + len(controller_values)] = controller_values
            record[k, len(plant_values) + len(controller_values) :] = controller_in[len(from_plant) :]
            if k + 1 < points:
                controller.slave.doStep(currentCommunicationPoint=time, communicationStepSize=self.step)
                plant.slave.doStep(currentCommunicationPoint=time, communicationStepSize=self.step)

        keys = ([f"plant.{n}" for n in plant_outputs] + [f"controller.{n}" for n in controller_outputs]
                + [f"input.{n}" for n in external_names])
        signals = {key: record[:, i].copy() for i, key in enumerate(keys)}
        return CoSimulationResult(time=np.arange(points) * self.step, signals=signals, step=self.step)

    def _external_names(self, controller_inputs: list[str], from_plant: list[str]) -> list[str]:
        if self.external_inputs is None:
            return []
        if isinstance(self.external_inputs, ExternalTable):
            offered = list(self.external_inputs.names)
        else:
            offered = list(self.external_inputs(0.0))
        unknown = [name for name in offered if name not in controller_inputs]
        if unknown:
            raise CoSimulationError(f"external inputs that are not controller inputs: {unknown}")
        clash = [name for name in offered if name in from_plant]
        if clash:
            raise CoSimulationError(f"external inputs already connected to the plant: {clash}")
        return offered


def read_plant_pose(plant_fmu: Path, q: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The plant's tip position and quaternion (w, x, y, z) at configuration q (at t = 0)."""
    plant = FmuInstance(plant_fmu, "pose")
    try:
        plant.start(0.0, dict(zip(vector_names("q0", len(q)), q)))
        plant.slave.exitInitializationMode()
        return plant.get(vector_names("p", 3)), plant.get(vector_names("quat", 4))
    finally:
        plant.close()


def fmu_dof(fmu_path: Path) -> int:
    """Number of joints of a controller or plant FMU (count of its q/tau vector entries)."""
    names = {v.name for v in read_model_description(str(fmu_path)).modelVariables}
    dof = 0
    while f"tau[{dof + 1}]" in names:
        dof += 1
    if dof == 0:
        raise CoSimulationError(f"{fmu_path} has no tau[1]")
    return dof
