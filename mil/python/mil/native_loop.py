"""The native backend of `CoSimulation`: the Rust loop of `mil._native`.

Each FMU is extracted and its shared library loaded once per process (`loaded_fmu`, keyed
by the archive's SHA-256), then instantiated afresh for every run. Connections, parameters
and recorded signals are resolved here from the model descriptions by name, exactly as the
FMPy master does, and handed to Rust as value references.
"""

from __future__ import annotations

import atexit
import hashlib
import shutil
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
from fmpy import extract, read_model_description

from mil.cosim import CoSimulation, CoSimulationError, CoSimulationResult, ExternalTable

KIND_CODES = {"Real": 0, "Integer": 1, "Enumeration": 1, "Boolean": 2}


@dataclass
class LoadedFmu:
    """An extracted FMU: its model description, variables by name, and the loaded binary."""

    path: Path
    sha256: str
    description: object
    variables: dict
    unzip_dir: str
    binary: object

    def names_with(self, causality: str) -> list[str]:
        return [v.name for v in self.description.modelVariables if v.causality == causality]

    def variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            raise CoSimulationError(f"{self.path.name} has no variable {name!r}") from None

    def typed(self, names) -> list[tuple[int, int]]:
        out = []
        for name in names:
            variable = self.variable(name)
            if variable.type not in KIND_CODES:
                raise CoSimulationError(f"{self.path.name}: {name} has unsupported type {variable.type}")
            out.append((KIND_CODES[variable.type], variable.valueReference))
        return out

    def parameters(self, values: Mapping[str, float]) -> list[tuple[int, int, float]]:
        return [(kind, reference, float(value))
                for (kind, reference), value in zip(self.typed(values), values.values())]


_cache: dict[str, LoadedFmu] = {}
_lock = threading.Lock()


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with Path(path).open("rb") as file:
        for chunk in iter(lambda: file.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def loaded_fmu(path: Path, sha256: str | None = None) -> LoadedFmu:
    """The process-wide loaded copy of the FMU at `path` (extracted and dlopen'ed once)."""
    from mil import _native

    path = Path(path)
    key = sha256 or file_sha256(path)
    with _lock:
        if key in _cache:
            return _cache[key]
        description = read_model_description(str(path))
        if description.coSimulation is None:
            raise CoSimulationError(f"{path} is not a co-simulation FMU")
        unzip_dir = extract(str(path))
        atexit.register(shutil.rmtree, unzip_dir, True)
        identifier = description.coSimulation.modelIdentifier
        library = Path(unzip_dir) / "binaries" / "linux64" / f"{identifier}.so"
        if not library.is_file():
            raise CoSimulationError(f"{path} has no binaries/linux64/{identifier}.so")
        binary = _native.FmuBinary(str(library), description.guid, (Path(unzip_dir) / "resources").as_uri())
        loaded = LoadedFmu(path, key, description, {v.name: v for v in description.modelVariables},
                           unzip_dir, binary)
        _cache[key] = loaded
        return loaded


def loaded_fmus() -> list[str]:
    """File names of the FMUs this process has loaded (each once), sorted."""
    with _lock:
        return sorted(fmu.path.name for fmu in _cache.values())


def run_native(simulation: CoSimulation, controller: LoadedFmu | None = None,
               plant: LoadedFmu | None = None) -> CoSimulationResult:
    """Run `simulation` in the Rust loop (same call order as the FMPy master)."""
    from mil import _native

    if tuple(simulation.changes):
        raise CoSimulationError("the native backend does not apply parameter changes; use backend='fmpy'")
    controller = controller or loaded_fmu(simulation.controller_fmu)
    plant = plant or loaded_fmu(simulation.plant_fmu)
    plant_outputs = plant.names_with("output")
    controller_outputs = controller.names_with("output")
    controller_inputs = controller.names_with("input")
    from_plant = [name for name in controller_inputs if name in plant_outputs]
    to_plant = plant.names_with("input")
    unconnected = [name for name in to_plant if name not in controller_outputs]
    if unconnected:
        raise CoSimulationError(f"plant inputs without a controller output: {unconnected}")
    external_names = simulation._external_names(controller_inputs, from_plant)
    points = simulation.points
    table = simulation.external_inputs
    if not external_names:
        external = np.zeros((points, 0))
    elif isinstance(table, ExternalTable):
        external = np.asarray(table.values, dtype=float)
    else:
        external = np.array([[table(k * simulation.step)[name] for name in external_names] for k in range(points)],
                            dtype=float)
    plant_index = {name: i for i, name in enumerate(plant_outputs)}
    controller_index = {name: i for i, name in enumerate(controller_outputs)}
    raw, columns = _native.run_coupled(
        controller.binary, plant.binary,
        controller.parameters(dict(simulation.controller_parameters)),
        plant.parameters(dict(simulation.plant_parameters)),
        plant.typed(plant_outputs), controller.typed(controller_outputs),
        controller.typed(from_plant + external_names),
        [plant_index[name] for name in from_plant],
        plant.typed(to_plant), [controller_index[name] for name in to_plant],
        np.ascontiguousarray(external, dtype=float).ravel().tolist(), points, float(simulation.step))
    record = np.frombuffer(raw, dtype=np.float64).reshape(points, columns)
    keys = ([f"plant.{n}" for n in plant_outputs] + [f"controller.{n}" for n in controller_outputs]
            + [f"input.{n}" for n in external_names])
    signals = {key: record[:, i].copy() for i, key in enumerate(keys)}
    return CoSimulationResult(time=np.arange(points) * simulation.step, signals=signals, step=simulation.step)
