"""From a validated campaign to runs: the sweep expansion, each run's inputs and key, the
scenario → controller set-up, and the function a Dask worker executes for one run."""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mil.campaign_file import METRICS, Campaign
from mil.cosim import CoSimulation, CoSimulationError, ExternalTable, read_plant_pose, vector_names
from mil.metrics import run_metrics

FORMAT_VERSION = 1  # part of every run key: bump when a run's meaning changes


def expand_sweep(campaign: Campaign) -> list[dict[str, Any]]:
    """Every run's swept values, in a fixed order: grid product (first variable slowest) ×
    random draws. Draw s is the same for every grid point (common random numbers), from
    numpy's PCG64 seeded with campaign.seed, so the set of runs never depends on execution."""
    names = [name for name, _ in campaign.grid]
    grid_points = list(itertools.product(*(values for _, values in campaign.grid))) or [()]
    draws: list[dict[str, Any]] = [{} for _ in range(campaign.samples)]
    if campaign.random:
        rng = np.random.default_rng(campaign.seed)
        for variable in campaign.random:
            if variable.distribution == "uniform":
                column = rng.uniform(variable.low, variable.high, campaign.samples)
            elif variable.distribution == "normal":
                column = rng.normal(variable.mean, variable.std, campaign.samples)
            else:
                column = [variable.values[i] for i in rng.integers(0, len(variable.values), campaign.samples)]
            for sample, value in zip(draws, column):
                sample[variable.variable] = value.item() if hasattr(value, "item") else value
    runs = []
    for point in grid_points:
        for draw in draws:
            values = dict(zip(names, point))
            values.update(draw)
            runs.append(values)
    return runs


def _canonical(value):
    if isinstance(value, float):
        return float.hex(value)
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, dict):
        return {k: _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, Path):
        return str(value)
    return value


@dataclass
class RunContext:
    """Everything a worker needs besides the swept values; shipped once per worker."""

    controller_bytes: bytes
    plant_bytes: bytes
    controller_sha256: str
    plant_sha256: str
    controller: dict[str, float]
    plant: dict[str, float]
    scenario: dict[str, Any]
    metrics: dict[str, float]
    home: tuple[float, ...]
    home_position: tuple[float, ...]
    home_quaternion: tuple[float, ...]
    series_points: int = 400
    backend: str = "native"
    array_sweeps: dict[str, int] = field(default_factory=dict)

    def fingerprint(self) -> str:
        """Hash of the campaign-wide inputs (FMUs, fixed parameters, scenario, metrics settings)."""
        scenario = {k: v for k, v in self.scenario.items() if k not in ("trajectory", "file")}
        if "trajectory" in self.scenario:
            t, xyz, quat = self.scenario["trajectory"]
            digest = hashlib.sha256(np.ascontiguousarray(t).tobytes() + np.ascontiguousarray(xyz).tobytes())
            if quat is not None:
                digest.update(np.ascontiguousarray(quat).tobytes())
            scenario["trajectory"] = digest.hexdigest()
        payload = {"format": FORMAT_VERSION, "controller_fmu": self.controller_sha256,
                   "plant_fmu": self.plant_sha256, "controller": self.controller, "plant": self.plant,
                   "scenario": scenario, "metrics": self.metrics, "home": list(self.home),
                   "series_points": self.series_points}
        return hashlib.sha256(json.dumps(_canonical(payload), sort_keys=True).encode()).hexdigest()


def run_key(fingerprint: str, values: dict[str, Any]) -> str:
    """A run's identity: hash of the campaign-wide inputs and its swept values."""
    text = json.dumps({"campaign": fingerprint, "values": _canonical(values)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def make_context(campaign: Campaign, backend: str = "native") -> RunContext:
    from mil.native_loop import file_sha256
    from fmpy import read_model_description

    plant_description = read_model_description(str(campaign.plant_fmu))
    q0 = {v.name: float(v.start) for v in plant_description.modelVariables if v.name.startswith("q0[")}
    dof = len(q0)
    home = campaign.home or tuple(q0[f"q0[{i}]"] for i in range(1, dof + 1))
    position, quaternion = read_plant_pose(campaign.plant_fmu, home)
    return RunContext(
        controller_bytes=Path(campaign.controller_fmu).read_bytes(),
        plant_bytes=Path(campaign.plant_fmu).read_bytes(),
        controller_sha256=file_sha256(campaign.controller_fmu), plant_sha256=file_sha256(campaign.plant_fmu),
        controller=dict(campaign.controller), plant=dict(campaign.plant), scenario=dict(campaign.scenario),
        metrics=dict(campaign.metrics), home=tuple(home), home_position=tuple(map(float, position)),
        home_quaternion=tuple(map(float, quaternion)), backend=backend, array_sweeps=dict(campaign.array_sweeps))


def _quaternion_rate_to_omega(quat: np.ndarray, step: float) -> np.ndarray:
    """ω ≈ 2 (q̇ ⊗ q*) (vector part), q̇ by central differences; quaternions (w, x, y, z)."""
    dq = np.gradient(quat, step, axis=0)
    w, v = quat[:, :1], -quat[:, 1:]
    dw, dv = dq[:, :1], dq[:, 1:]
    vector = dw * v + w * dv + np.cross(dv, v)
    return 2.0 * vector


def simulation_for(context: RunContext, values: dict[str, Any], controller_fmu: Path,
                   plant_fmu: Path) -> CoSimulation:
    """The CoSimulation of one run: fixed parameters, then the swept values on top."""
    scenario = dict(context.scenario)
    controller = dict(context.controller)
    plant = dict(zip(vector_names("q0", len(context.home)), context.home))
    plant.update(context.plant)
    offset = list(scenario.get("offset", (0.0, 0.0, 0.0)))
    for name, value in values.items():
        target, _, variable = name.partition(".")
        if name in context.array_sweeps:
            entries = {f"{variable}[{i}]": value for i in range(1, context.array_sweeps[name] + 1)}
            (controller if target == "controller" else plant).update(entries)
        elif target == "controller":
            controller[variable] = value
        elif target == "plant":
            plant[variable] = value
        elif variable.startswith("offset["):
            offset[int(variable[7:-1]) - 1] = float(value)
        else:
            scenario[variable] = float(value)
    home_p, home_quat = np.asarray(context.home_position), np.asarray(context.home_quaternion)
    step, duration = scenario["step"], scenario["duration"]
    points = int(round(duration / step)) + 1
    kind = scenario["type"]
    external = None
    quat_parameters = dict(zip(vector_names("ref_quat", 4), map(float, home_quat)))
    if kind == "regulation":
        controller["reference"] = 0
        row = np.concatenate([home_p + offset, home_quat, np.zeros(12)])
        external = ExternalTable(tuple(vector_names("p_d", 3) + vector_names("quat_d", 4) + vector_names("v_d", 6)
                                       + vector_names("a_d", 6)), np.tile(row, (points, 1)))
    elif kind == "minimum_jerk":
        controller.update(reference=1, ref_duration=scenario["move_time"], **quat_parameters)
        controller.update(zip(vector_names("ref_p", 3), map(float, home_p + offset)))
    elif kind in ("circle", "figure_eight"):
        # Circle: p = c + r(cos ωt, sin ωt, 0) starts at the home tip when c = p_home − r e_x;
        # figure-eight: p(0) = c.
        center = home_p - [scenario["radius"], 0.0, 0.0] if kind == "circle" else home_p
        controller.update(reference=2 if kind == "circle" else 3, ref_radius=scenario["radius"],
                          ref_frequency=scenario["frequency"], **quat_parameters)
        controller.update(zip(vector_names("ref_center", 3), map(float, center)))
        if kind == "figure_eight":
            controller["ref_ori_amplitude"] = scenario.get("tilt", 0.0)
    else:  # csv: positions relative to the home tip, sampled at every communication point
        t, xyz, quat = scenario["trajectory"]
        times = np.arange(points) * step
        position = home_p + np.column_stack([np.interp(times, t, xyz[:, i]) for i in range(3)])
        velocity = np.gradient(position, step, axis=0)
        acceleration = np.gradient(velocity, step, axis=0)
        if scenario.get("orientation") == "file":
            q = np.column_stack([np.interp(times, t, quat[:, i]) for i in range(4)])
            q /= np.linalg.norm(q, axis=1, keepdims=True)
            omega = _quaternion_rate_to_omega(q, step)
            alpha = np.gradient(omega, step, axis=0)
        else:
            q = np.tile(home_quat, (points, 1))
            omega = alpha = np.zeros((points, 3))
        controller["reference"] = 0
        table = np.column_stack([position, q, velocity, omega, acceleration, alpha])
        external = ExternalTable(tuple(vector_names("p_d", 3) + vector_names("quat_d", 4) + vector_names("v_d", 6)
                                       + vector_names("a_d", 6)), table)
    return CoSimulation(controller_fmu, plant_fmu, stop_time=duration, step=step,
                        controller_parameters=controller, plant_parameters=plant,
                        external_inputs=external, backend=context.backend)


_worker_files: dict[str, Path] = {}


def _materialise(data: bytes, sha256: str, suffix: str) -> Path:
    """Write shipped FMU bytes once per process, named by their hash."""
    if sha256 not in _worker_files:
        directory = Path(tempfile.gettempdir()) / f"mil-fmus-{os.getuid()}"
        directory.mkdir(exist_ok=True)
        path = directory / f"{sha256[:16]}_{suffix}.fmu"
        if not path.is_file():
            temporary = path.with_suffix(f".{os.getpid()}.tmp")
            temporary.write_bytes(data)
            os.replace(temporary, path)
        _worker_files[sha256] = path
    return _worker_files[sha256]


def execute_run(context: RunContext, index: int, key: str, values: dict[str, Any]) -> dict[str, Any]:
    """One campaign run (on a Dask worker): co-simulate, compute the metrics and the
    downsampled error series. The FMUs are written and loaded once per worker process."""
    started = time.perf_counter()
    controller_fmu = _materialise(context.controller_bytes, context.controller_sha256, "controller")
    plant_fmu = _materialise(context.plant_bytes, context.plant_sha256, "plant")
    simulation = simulation_for(context, values, controller_fmu, plant_fmu)
    error = ""
    try:
        if context.backend == "native":
            from mil.native_loop import loaded_fmu, run_native

            result = run_native(simulation, loaded_fmu(controller_fmu, context.controller_sha256),
                                loaded_fmu(plant_fmu, context.plant_sha256))
        else:
            result = simulation.run()
        metrics, series = run_metrics(result, context.metrics, context.series_points)
    except (RuntimeError, CoSimulationError) as failure:
        # An FMU that rejects a swept value or fails mid-run makes a failed run, not a failed
        # campaign: every metric is unbounded and the FMU's message is kept.
        error = str(failure).splitlines()[0][:500]
        metrics = {name: math.inf for name in METRICS}
        series = {"time": [], "err_pos": [], "err_ori": []}
    return {"run_index": index, "run_key": key, "values": values, "metrics": metrics, "series": series,
            "error": error, "wall_time": time.perf_counter() - started,
            "worker": f"{os.uname().nodename}:{os.getpid()}"}
