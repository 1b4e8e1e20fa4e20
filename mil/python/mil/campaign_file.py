"""Campaign files (TOML): strict parsing and validation into a `Campaign`.

Every problem raises `CampaignError` naming the key (dotted path) and the line of the
file it is on; nothing is written before a file validated. The format is documented in
docs/campaigns.md; `mil/examples/` and docs/ hold example files.
"""

from __future__ import annotations

import math
import re
import tomllib
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fmpy import read_model_description

SCENARIO_TYPES = ("regulation", "minimum_jerk", "circle", "figure_eight", "csv")
DISTRIBUTIONS = ("uniform", "normal", "choice")
# Metric name → what it measures (computed by mil.metrics over the evaluation window).
METRICS = {
    "rms_pos": "RMS tip position error [m]",
    "max_pos": "maximum tip position error [m]",
    "rms_ori": "RMS tip orientation error [rad]",
    "max_ori": "maximum tip orientation error [rad]",
    "final_pos": "tip position error at the end of the run [m]",
    "settling_time": "time after which the position error stays within metrics.settling_band [s]",
    "peak_torque": "largest |τ_i| over the run [N·m]",
    "peak_torque_rate": "largest |Δτ_i|/h over the run [N·m/s]",
    "saturation_time": "time the controller reported torque saturation [s]",
    "min_sigma": "smallest σ_min of the task Jacobian [-]",
    "status": "largest controller status code (0 = ok) [-]",
}
SWEEP_TARGETS = ("controller", "plant", "scenario")
# Scenario keys a sweep may vary (numbers only).
SWEEPABLE_SCENARIO_KEYS = ("radius", "frequency", "move_time", "tilt", "offset[1]", "offset[2]", "offset[3]")


class CampaignError(ValueError):
    """A campaign file problem: the message names the file, the key and its line."""

    def __init__(self, message: str, key: str | None = None, line: int | None = None, path: Path | None = None):
        where = ""
        if key is not None:
            where = f"key '{key}'"
            if line is not None:
                where += f" (line {line})"
            where += ": "
        prefix = f"{path}: " if path is not None else ""
        super().__init__(f"{prefix}{where}{message}")
        self.key, self.line = key, line


# ---------------------------------------------------------------------------------------
# Line numbers: tomllib gives none, so the raw text is scanned for table headers and keys.

_BARE = r"[A-Za-z0-9_-]+"
_KEY_PART = rf'(?:{_BARE}|"(?:[^"\\]|\\.)*"|\'[^\']*\')'
_DOTTED = rf"{_KEY_PART}(?:\s*\.\s*{_KEY_PART})*"
_HEADER = re.compile(rf"^\s*(\[\[?)\s*({_DOTTED})\s*\]\]?")
_ASSIGN = re.compile(rf"^\s*({_DOTTED})\s*=")
_INLINE_KEY = re.compile(rf"(?:\{{|,)\s*({_DOTTED})\s*=")


def _split_key(text: str) -> list[str]:
    parts = re.findall(_KEY_PART, text)
    return [p[1:-1] if p[0] in "\"'" else p for p in parts]


def key_lines(text: str) -> dict[str, int]:
    """Dotted key path → line (1-based); array-of-tables entries as name[i] (0-based)."""
    lines: dict[str, int] = {}
    table: list[str] = []
    counters: dict[str, int] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0] if '"' not in raw and "'" not in raw else raw
        header = _HEADER.match(line)
        if header:
            path = _split_key(header.group(2))
            if header.group(1) == "[[":
                base = ".".join(path)
                index = counters.get(base, -1) + 1
                counters[base] = index
                table = path[:-1] + [f"{path[-1]}[{index}]"]
                lines.setdefault(base, number)
            else:
                table = path
            lines.setdefault(".".join(table), number)
            continue
        assign = _ASSIGN.match(line)
        if assign:
            key = table + _split_key(assign.group(1))
            dotted = ".".join(key)
            lines.setdefault(dotted, number)
            rest = line[assign.end():]
            for inner in _INLINE_KEY.finditer(rest):
                lines.setdefault(".".join(key + _split_key(inner.group(1))), number)
    return lines


class Located:
    """Looks up the line of a key path, falling back to its closest parent."""

    def __init__(self, text: str, path: Path):
        self.lines = key_lines(text)
        self.path = path

    def line(self, key: str) -> int | None:
        while key:
            if key in self.lines:
                return self.lines[key]
            if "." not in key and "[" not in key:
                return None
            cut = max(key.rfind("."), key.rfind("["))
            key = key[:cut]
        return None

    def error(self, key: str, message: str) -> CampaignError:
        return CampaignError(message, key, self.line(key), self.path)


# ---------------------------------------------------------------------------------------
# The validated campaign.

@dataclass(frozen=True)
class Criterion:
    metric: str
    min: float | None = None
    max: float | None = None

    def passes(self, value: float) -> bool:
        if value is None or not math.isfinite(value):
            return False
        return (self.min is None or value >= self.min) and (self.max is None or value <= self.max)

    def describe(self) -> str:
        parts = []
        if self.min is not None:
            parts.append(f"≥ {self.min:g}")
        if self.max is not None:
            parts.append(f"≤ {self.max:g}")
        return f"{self.metric} " + " and ".join(parts)


@dataclass(frozen=True)
class RandomVariable:
    variable: str
    distribution: str
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = None
    values: tuple | None = None


@dataclass
class Campaign:
    path: Path
    text: str
    name: str
    description: str
    seed: int
    pass_fraction: float
    worst_runs: int
    controller_fmu: Path
    plant_fmu: Path
    urdf: Path | None
    base: str | None
    tip: str | None
    home: tuple[float, ...] | None
    controller: dict[str, float]
    plant: dict[str, float]
    scenario: dict[str, Any]
    metrics: dict[str, float]
    acceptance: list[Criterion]
    grid: list[tuple[str, tuple]]
    random: list[RandomVariable]
    samples: int
    workers: int | None = None
    scheduler: str | None = None
    located: Located | None = field(default=None, repr=False)
    # Swept array parameters ("controller.kp": every kp[i] takes the value) → their length.
    array_sweeps: dict[str, int] = field(default_factory=dict)

    @property
    def swept_variables(self) -> list[str]:
        return [name for name, _ in self.grid] + [r.variable for r in self.random]


_ALLOWED = {
    "": {"campaign", "robot", "controller", "plant", "scenario", "metrics", "acceptance", "sweep", "execution"},
    "campaign": {"name", "description", "seed", "pass_fraction", "worst_runs"},
    "robot": {"controller_fmu", "plant_fmu", "urdf", "base", "tip", "name", "home"},
    "scenario": {"type", "duration", "step", "offset", "move_time", "radius", "frequency", "tilt", "file",
                 "orientation"},
    "metrics": {"window_start", "settling_band"},
    "sweep": {"grid", "random", "samples"},
    "execution": {"workers", "scheduler"},
}
_SCENARIO_KEYS = {
    "regulation": {"offset"},
    "minimum_jerk": {"offset", "move_time"},
    "circle": {"radius", "frequency"},
    "figure_eight": {"radius", "frequency", "tilt"},
    "csv": {"file", "orientation"},
}


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


class _Reader:
    def __init__(self, located: Located):
        self.at = located

    def table(self, data: dict, key: str, required: bool = False) -> dict:
        value = data.get(key.rsplit(".", 1)[-1])
        if value is None:
            if required:
                raise self.at.error(key, "is required (a table)")
            return {}
        if not isinstance(value, dict):
            raise self.at.error(key, f"must be a table, got {type(value).__name__}")
        return value

    def unknown(self, data: dict, section: str, allowed: set[str]) -> None:
        for name in data:
            if name not in allowed:
                full = f"{section}.{name}" if section else name
                raise self.at.error(full, f"unknown key (allowed: {', '.join(sorted(allowed))})")

    def number(self, data: dict, key: str, default=None, *, required=False, positive=False,
               nonnegative=False, integer=False, low=None, high=None):
        name = key.rsplit(".", 1)[-1]
        if name not in data:
            if required:
                raise self.at.error(key, "is required")
            return default
        return self.check_number(data[name], key, positive=positive, nonnegative=nonnegative,
                                 integer=integer, low=low, high=high)

    def check_number(self, value, key, *, positive=False, nonnegative=False, integer=False, low=None, high=None):
        if integer:
            if not isinstance(value, int) or isinstance(value, bool):
                raise self.at.error(key, f"must be an integer, got {value!r}")
        elif not _is_number(value):
            raise self.at.error(key, f"must be a number, got {type(value).__name__} {value!r}")
        if not math.isfinite(value):
            raise self.at.error(key, f"must be finite, got {value!r}")
        if positive and not value > 0:
            raise self.at.error(key, f"must be > 0, got {value!r}")
        if nonnegative and value < 0:
            raise self.at.error(key, f"must be ≥ 0, got {value!r}")
        if low is not None and value < low or high is not None and value > high:
            raise self.at.error(key, f"must be in [{low}, {high}], got {value!r}")
        return value

    def string(self, data: dict, key: str, default=None, *, required=False):
        name = key.rsplit(".", 1)[-1]
        if name not in data:
            if required:
                raise self.at.error(key, "is required")
            return default
        if not isinstance(data[name], str) or not data[name].strip():
            raise self.at.error(key, f"must be a non-empty string, got {data[name]!r}")
        return data[name]

    def vector(self, data: dict, key: str, length: int | None = None, default=None):
        name = key.rsplit(".", 1)[-1]
        if name not in data:
            return default
        value = data[name]
        if not isinstance(value, list) or not value:
            raise self.at.error(key, f"must be a non-empty array of numbers, got {value!r}")
        for i, item in enumerate(value):
            self.check_number(item, f"{key}[{i}]")
        if length is not None and len(value) != length:
            raise self.at.error(key, f"must have {length} entries, got {len(value)}")
        return tuple(float(v) for v in value)


class FmuParameters:
    """The tunable/fixed parameters of one FMU by name, with type and bounds."""

    def __init__(self, path: Path, role: str):
        description = read_model_description(str(path))
        self.role = role
        self.variables = {v.name: v for v in description.modelVariables}
        self.parameters = {v.name: v for v in description.modelVariables if v.causality == "parameter"}
        self.inputs = {v.name for v in description.modelVariables if v.causality == "input"}
        self.outputs = {v.name for v in description.modelVariables if v.causality == "output"}

    def array_length(self, name: str) -> int:
        length = 0
        while f"{name}[{length + 1}]" in self.parameters:
            length += 1
        return length

    def check(self, name: str, value, key: str, at: Located) -> float:
        variable = self.parameters.get(name)
        if variable is None:
            similar = sorted(n for n in self.parameters if n.split("[")[0] == name.split("[")[0])[:3]
            hint = f" (did you mean {', '.join(similar)}?)" if similar else ""
            raise at.error(key, f"the {self.role} FMU has no parameter {name!r}{hint}")
        if variable.type == "Boolean":
            if not isinstance(value, bool):
                raise at.error(key, f"{self.role} parameter {name} is Boolean, got {value!r}")
            return float(value)
        if variable.type in ("Integer", "Enumeration"):
            if not isinstance(value, int) or isinstance(value, bool):
                raise at.error(key, f"{self.role} parameter {name} is an Integer, got {value!r}")
        elif not _is_number(value):
            raise at.error(key, f"{self.role} parameter {name} is Real, got {type(value).__name__} {value!r}")
        if not math.isfinite(value):
            raise at.error(key, f"must be finite, got {value!r}")
        low = None if variable.min in (None, "") else float(variable.min)
        high = None if variable.max in (None, "") else float(variable.max)
        unit = f" {variable.unit}" if getattr(variable, "unit", None) else ""
        if low is not None and value < low:
            raise at.error(key, f"{self.role} parameter {name} = {value!r} is below its minimum {low:g}{unit}")
        if high is not None and value > high:
            raise at.error(key, f"{self.role} parameter {name} = {value!r} is above its maximum {high:g}{unit}")
        return float(value)

    def expand(self, table: dict, section: str, at: Located) -> dict[str, float]:
        """Scalars by exact name ('payload_mass', 'kp[1]'); arrays fill name[1..n]."""
        out: dict[str, float] = {}
        for name, value in table.items():
            key = f"{section}.{name}"
            if isinstance(value, list):
                length = self.array_length(name)
                if length == 0:
                    self.check(name, 0.0, key, at)  # raises: unknown name
                    raise at.error(key, f"{self.role} parameter {name} is a scalar, not an array")
                if len(value) != length:
                    raise at.error(key, f"{self.role} parameter {name} has {length} entries, got {len(value)}")
                for i, item in enumerate(value, start=1):
                    out[f"{name}[{i}]"] = self.check(f"{name}[{i}]", item, f"{key}[{i - 1}]", at)
            elif isinstance(value, dict):
                raise at.error(key, "must be a number, Boolean or array, not a table")
            else:
                out[name] = self.check(name, value, key, at)
        return out


def urdf_links(path: Path) -> set[str]:
    root = ElementTree.parse(path).getroot()
    return {link.get("name") for link in root.iter("link")}


def _resolve(base: Path, value: str) -> Path:
    path = Path(value).expanduser()
    return path if path.is_absolute() else (base / path).resolve()


def load_campaign(path: Path | str, *, fmu_dir: Path | None = None) -> Campaign:
    """Read and validate a campaign file. `fmu_dir` is where FMUs built from a URDF live
    (`mil campaign run` builds them into <out>/fmus before calling this again)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise CampaignError(f"cannot read the campaign file: {error.strerror}", path=path) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        line = re.search(r"line (\d+)", str(error))
        raise CampaignError(f"not valid TOML: {error}", key="(syntax)",
                            line=int(line.group(1)) if line else None, path=path) from None
    at = Located(text, path)
    read = _Reader(at)
    read.unknown(data, "", _ALLOWED[""])
    for section in ("campaign", "robot", "scenario", "metrics", "sweep", "execution"):
        if section in data:
            read.table(data, section)
            read.unknown(data[section], section, _ALLOWED[section])

    meta = read.table(data, "campaign", required=True)
    name = read.string(meta, "campaign.name", required=True)
    description = read.string(meta, "campaign.description", "")
    seed = read.number(meta, "campaign.seed", 0, integer=True, nonnegative=True)
    pass_fraction = read.number(meta, "campaign.pass_fraction", 1.0, low=0.0, high=1.0)
    worst_runs = read.number(meta, "campaign.worst_runs", 5, integer=True, nonnegative=True)

    # Robot: ready FMUs, or a URDF (+ base, tip) the FMUs are built from.
    robot = read.table(data, "robot", required=True)
    base_dir = path.parent.resolve()
    urdf = base = tip = None
    if "urdf" in robot:
        if "controller_fmu" in robot or "plant_fmu" in robot:
            raise at.error("robot.urdf", "give either urdf (+ base, tip) or controller_fmu and plant_fmu, not both")
        urdf = _resolve(base_dir, read.string(robot, "robot.urdf"))
        if not urdf.is_file():
            raise at.error("robot.urdf", f"URDF file {urdf} does not exist")
        try:
            links = urdf_links(urdf)
        except ElementTree.ParseError as error:
            raise at.error("robot.urdf", f"{urdf} is not valid XML: {error}") from None
        base = read.string(robot, "robot.base")
        tip = read.string(robot, "robot.tip")
        for key, frame in (("robot.base", base), ("robot.tip", tip)):
            if frame is not None and frame not in links:
                raise at.error(key, f"frame {frame!r} is not a link of {urdf.name} "
                                    f"(links: {', '.join(sorted(links)[:12])})")
        robot_name = read.string(robot, "robot.name", urdf.stem)
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", robot_name):
            raise at.error("robot.name", f"must be an identifier (letters, digits, _), got {robot_name!r}")
        if fmu_dir is None:
            controller_fmu = plant_fmu = None
        else:
            controller_fmu = fmu_dir / f"{robot_name}_controller.fmu"
            plant_fmu = fmu_dir / f"{robot_name}_plant.fmu"
    else:
        for key in ("base", "tip"):
            if key in robot:
                raise at.error(f"robot.{key}", "frames are given with robot.urdf, not with ready FMUs")
        fmus = {}
        for role in ("controller", "plant"):
            key = f"robot.{role}_fmu"
            fmu = _resolve(base_dir, read.string(robot, key, required=True))
            if not fmu.is_file():
                raise at.error(key, f"FMU file {fmu} does not exist")
            fmus[role] = fmu
        controller_fmu, plant_fmu = fmus["controller"], fmus["plant"]

    campaign_scenario = read.table(data, "scenario", required=True)
    scenario = _scenario(read, at, campaign_scenario, base_dir)
    metrics_table = read.table(data, "metrics")
    metrics = {
        "window_start": read.number(metrics_table, "metrics.window_start",
                                    1.0 if scenario["type"] in ("circle", "figure_eight", "csv") else 0.0,
                                    nonnegative=True),
        "settling_band": read.number(metrics_table, "metrics.settling_band", 1e-3, positive=True),
    }
    if metrics["window_start"] >= scenario["duration"]:
        raise at.error("metrics.window_start", f"must be before the end of the run "
                                               f"(scenario.duration = {scenario['duration']})")

    acceptance = _acceptance(read, at, read.table(data, "acceptance"))
    grid, random, samples = _sweep(read, at, read.table(data, "sweep"))

    execution = read.table(data, "execution")
    workers = read.number(execution, "execution.workers", None, integer=True, positive=True)
    scheduler = read.string(execution, "execution.scheduler")
    if scheduler is not None:
        check_scheduler_address(scheduler, "execution.scheduler", at)
    if workers is not None and scheduler is not None:
        raise at.error("execution.workers", "give execution.workers (local cluster) or execution.scheduler, not both")

    campaign = Campaign(
        path=path, text=text, name=name, description=description, seed=seed, pass_fraction=float(pass_fraction),
        worst_runs=worst_runs, controller_fmu=controller_fmu, plant_fmu=plant_fmu, urdf=urdf, base=base, tip=tip,
        home=None, controller={}, plant={}, scenario=scenario, metrics=metrics, acceptance=acceptance,
        grid=grid, random=random, samples=samples, workers=workers, scheduler=scheduler, located=at)
    if controller_fmu is not None:
        _bind_fmus(campaign, data, read, at)
    return campaign


def _bind_fmus(campaign: Campaign, data: dict, read: _Reader, at: Located) -> None:
    """Check parameters and swept names against the FMUs' model descriptions."""
    try:
        controller = FmuParameters(campaign.controller_fmu, "controller")
    except Exception as error:  # noqa: BLE001 — FMPy raises several kinds for a bad archive
        raise at.error("robot.controller_fmu", f"cannot read {campaign.controller_fmu}: {error}") from None
    try:
        plant = FmuParameters(campaign.plant_fmu, "plant")
    except Exception as error:  # noqa: BLE001
        raise at.error("robot.plant_fmu", f"cannot read {campaign.plant_fmu}: {error}") from None
    for name in ("q[1]", "dq[1]"):
        if name not in controller.inputs or name not in plant.outputs:
            raise at.error("robot", f"the FMUs do not connect: need controller input and plant output {name}")
    if "tau[1]" not in plant.inputs or "tau[1]" not in controller.outputs:
        raise at.error("robot", "the FMUs do not connect: need plant input and controller output tau[1]")
    dof = plant.array_length("q0")
    robot = data["robot"]
    campaign.home = read.vector(robot, "robot.home", dof, None)
    for table_name, fmu, target in (("controller", controller, "controller"), ("plant", plant, "plant")):
        table = read.table(data, table_name)
        values = fmu.expand(table, table_name, at)
        setattr(campaign, target, values)
    reserved = {"reference", "ref_p", "ref_quat", "ref_duration", "ref_center", "ref_radius", "ref_frequency",
                "ref_ori_amplitude"}
    for name in campaign.controller:
        if name.split("[")[0] in reserved:
            raise at.error(f"controller.{name.split('[')[0]}", "is set by [scenario]; describe the motion there")
    for name in campaign.plant:
        if name.split("[")[0] == "q0":
            raise at.error("plant.q0", "the start configuration is robot.home")
    fmus = {"controller": controller, "plant": plant}
    for variable in campaign.swept_variables:
        target, _, name = variable.partition(".")
        if target in fmus and name not in fmus[target].parameters and fmus[target].array_length(name):
            campaign.array_sweeps[variable] = fmus[target].array_length(name)
    for index, (variable, values) in enumerate(campaign.grid):
        key = f"sweep.grid[{index}].values"
        for position, value in enumerate(values):
            _check_swept(variable, value, f"sweep.grid[{index}].variable", f"{key}[{position}]", fmus, at)
    for index, rv in enumerate(campaign.random):
        probe = rv.values[0] if rv.distribution == "choice" else (rv.low if rv.distribution == "uniform" else rv.mean)
        _check_swept(rv.variable, probe, f"sweep.random[{index}].variable", f"sweep.random[{index}]", fmus, at)
        if rv.distribution == "uniform":
            _check_swept(rv.variable, rv.high, f"sweep.random[{index}].variable", f"sweep.random[{index}].high",
                         fmus, at)
        if rv.distribution == "choice":
            for position, value in enumerate(rv.values):
                _check_swept(rv.variable, value, f"sweep.random[{index}].variable",
                             f"sweep.random[{index}].values[{position}]", fmus, at)


def _check_swept(variable: str, value, name_key: str, value_key: str, fmus: dict, at: Located) -> None:
    target, _, name = variable.partition(".")
    if target == "scenario":
        if name not in SWEEPABLE_SCENARIO_KEYS:
            raise at.error(name_key, f"scenario.{name} cannot be swept (sweepable: "
                                     f"{', '.join(SWEEPABLE_SCENARIO_KEYS)})")
        if not _is_number(value) or not math.isfinite(value):
            raise at.error(value_key, f"must be a finite number, got {value!r}")
        return
    fmu = fmus[target]
    length = fmu.array_length(name)
    if name not in fmu.parameters and length:
        for i in range(1, length + 1):  # an array name sets every entry to the swept value
            fmu.check(f"{name}[{i}]", value, value_key, at)
        return
    if name not in fmu.parameters:
        fmu.check(name, value, name_key, at)  # raises: unknown parameter
    fmu.check(name, value, value_key, at)


def _scenario(read: _Reader, at: Located, table: dict, base_dir: Path) -> dict[str, Any]:
    kind = read.string(table, "scenario.type", required=True)
    if kind not in SCENARIO_TYPES:
        raise at.error("scenario.type", f"unknown scenario {kind!r} (one of {', '.join(SCENARIO_TYPES)})")
    for name in table:
        if name not in ("type", "duration", "step") and name not in _SCENARIO_KEYS[kind]:
            raise at.error(f"scenario.{name}", f"does not apply to a {kind} scenario "
                                               f"(its keys: {', '.join(sorted(_SCENARIO_KEYS[kind]))})")
    scenario: dict[str, Any] = {"type": kind}
    scenario["duration"] = float(read.number(table, "scenario.duration", required=True, positive=True))
    scenario["step"] = float(read.number(table, "scenario.step", 1e-3, positive=True))
    points = scenario["duration"] / scenario["step"]
    if abs(points - round(points)) > 1e-6 * max(1.0, points):
        raise at.error("scenario.step", f"must divide scenario.duration ({scenario['duration']} s) evenly")
    if round(points) > 50_000_000:
        raise at.error("scenario.step", "more than 5e7 communication points per run")
    if kind in ("regulation", "minimum_jerk"):
        scenario["offset"] = read.vector(table, "scenario.offset", 3, (0.0, 0.0, 0.0))
    if kind == "minimum_jerk":
        scenario["move_time"] = float(read.number(table, "scenario.move_time", 1.0, positive=True))
        if scenario["move_time"] > scenario["duration"]:
            raise at.error("scenario.move_time", "must not exceed scenario.duration")
    if kind in ("circle", "figure_eight"):
        scenario["radius"] = float(read.number(table, "scenario.radius", 0.1, positive=True))
        scenario["frequency"] = float(read.number(table, "scenario.frequency", 0.5, positive=True))
    if kind == "figure_eight":
        scenario["tilt"] = float(read.number(table, "scenario.tilt", 0.0))
    if kind == "csv":
        file = _resolve(base_dir, read.string(table, "scenario.file", required=True))
        if not file.is_file():
            raise at.error("scenario.file", f"trajectory file {file} does not exist")
        scenario["file"] = file
        scenario["trajectory"] = read_trajectory_csv(file, at)
        end = scenario["trajectory"][0][-1]
        if end < scenario["duration"] - 1e-9:
            raise at.error("scenario.duration", f"the trajectory in {file.name} ends at t = {end:g} s, "
                                                f"before scenario.duration")
        scenario["orientation"] = read.string(table, "scenario.orientation", "hold")
        if scenario["orientation"] not in ("hold", "file"):
            raise at.error("scenario.orientation", "must be 'hold' (keep the start orientation) or 'file'")
        if scenario["orientation"] == "file" and scenario["trajectory"][2] is None:
            raise at.error("scenario.orientation", f"{file.name} has no qw, qx, qy, qz columns")
    return scenario


def read_trajectory_csv(file: Path, at: Located):
    """(t, xyz, wxyz or None) from a CSV with header t,x,y,z[,qw,qx,qy,qz]; t from 0, increasing."""
    import numpy as np

    key = "scenario.file"
    lines = [line for line in file.read_text().splitlines() if line.strip() and not line.startswith("#")]
    if not lines:
        raise at.error(key, f"{file.name} is empty")
    header = [h.strip() for h in lines[0].split(",")]
    if header[:4] != ["t", "x", "y", "z"] or header[4:] not in ([], ["qw", "qx", "qy", "qz"]):
        raise at.error(key, f"{file.name}: header must be t,x,y,z or t,x,y,z,qw,qx,qy,qz, got {lines[0]!r}")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        try:
            row = [float(v) for v in line.split(",")]
        except ValueError:
            raise at.error(key, f"{file.name} row {number}: not numbers: {line!r}") from None
        if len(row) != len(header) or not all(math.isfinite(v) for v in row):
            raise at.error(key, f"{file.name} row {number}: need {len(header)} finite numbers, got {line!r}")
        rows.append(row)
    data = np.array(rows)
    if len(data) < 2 or abs(data[0, 0]) > 1e-12 or np.any(np.diff(data[:, 0]) <= 0):
        raise at.error(key, f"{file.name}: need ≥ 2 rows with t starting at 0 and strictly increasing")
    return data[:, 0], data[:, 1:4], (data[:, 4:8] if data.shape[1] == 8 else None)


def _acceptance(read: _Reader, at: Located, table: dict) -> list[Criterion]:
    criteria = []
    for metric, bounds in table.items():
        key = f"acceptance.{metric}"
        if metric not in METRICS:
            raise at.error(key, f"unknown metric {metric!r} (metrics: {', '.join(METRICS)})")
        if not isinstance(bounds, dict):
            raise at.error(key, "must be a table such as { max = 0.001 } or { min = 0.01 }")
        for bound in bounds:
            if bound not in ("min", "max"):
                raise at.error(f"{key}.{bound}", "unknown bound (use min and/or max)")
        low = read.number(bounds, f"{key}.min")
        high = read.number(bounds, f"{key}.max")
        if low is None and high is None:
            raise at.error(key, "needs min and/or max")
        if low is not None and high is not None and low > high:
            raise at.error(key, f"min {low} is above max {high}")
        criteria.append(Criterion(metric, None if low is None else float(low), None if high is None else float(high)))
    return criteria


def _sweep(read: _Reader, at: Located, table: dict):
    grid: list[tuple[str, tuple]] = []
    random: list[RandomVariable] = []
    seen: dict[str, str] = {}

    def variable_name(entry: dict, key: str) -> str:
        name = read.string(entry, f"{key}.variable", required=True)
        target, _, rest = name.partition(".")
        if target not in SWEEP_TARGETS or not rest:
            raise at.error(f"{key}.variable", f"must be controller.NAME, plant.NAME or scenario.NAME, got {name!r}")
        if name in seen:
            raise at.error(f"{key}.variable", f"{name} is swept twice (also in {seen[name]})")
        seen[name] = key
        return name

    for kind in ("grid", "random"):
        entries = table.get(kind, [])
        if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
            raise at.error(f"sweep.{kind}", f"must be an array of tables ([[sweep.{kind}]])")
        for index, entry in enumerate(entries):
            key = f"sweep.{kind}[{index}]"
            name = variable_name(entry, key)
            if kind == "grid":
                read.unknown(entry, key, {"variable", "values"})
                values = entry.get("values")
                if not isinstance(values, list):
                    raise at.error(f"{key}.values", "is required (an array of values)")
                if not values:
                    raise at.error(f"{key}.values", f"empty sweep: {name} has no values")
                for position, value in enumerate(values):
                    if not (_is_number(value) or isinstance(value, bool)):
                        raise at.error(f"{key}.values[{position}]", f"must be a number or Boolean, got {value!r}")
                    if _is_number(value) and not math.isfinite(value):
                        raise at.error(f"{key}.values[{position}]", f"must be finite, got {value!r}")
                if len(set(values)) != len(values):
                    raise at.error(f"{key}.values", f"{name} lists a value twice")
                grid.append((name, tuple(values)))
            else:
                distribution = read.string(entry, f"{key}.distribution", required=True)
                if distribution not in DISTRIBUTIONS:
                    raise at.error(f"{key}.distribution", f"unknown distribution {distribution!r} "
                                                          f"(one of {', '.join(DISTRIBUTIONS)})")
                allowed = {"uniform": {"low", "high"}, "normal": {"mean", "std"}, "choice": {"values"}}[distribution]
                read.unknown(entry, key, {"variable", "distribution"} | allowed)
                if distribution == "uniform":
                    low = read.number(entry, f"{key}.low", required=True)
                    high = read.number(entry, f"{key}.high", required=True)
                    if not low < high:
                        raise at.error(f"{key}.high", f"must be above low ({low}), got {high}")
                    random.append(RandomVariable(name, distribution, low=float(low), high=float(high)))
                elif distribution == "normal":
                    mean = read.number(entry, f"{key}.mean", required=True)
                    std = read.number(entry, f"{key}.std", required=True, positive=True)
                    random.append(RandomVariable(name, distribution, mean=float(mean), std=float(std)))
                else:
                    values = entry.get("values")
                    if not isinstance(values, list) or not values:
                        raise at.error(f"{key}.values", f"empty sweep: choice for {name} needs a non-empty array")
                    for position, value in enumerate(values):
                        if not (_is_number(value) or isinstance(value, bool)) or (
                                _is_number(value) and not math.isfinite(value)):
                            raise at.error(f"{key}.values[{position}]", f"must be a finite number, got {value!r}")
                    random.append(RandomVariable(name, distribution, values=tuple(values)))
    samples = read.number(table, "sweep.samples", None, integer=True, positive=True)
    if random and samples is None:
        raise at.error("sweep.samples", "is required with [[sweep.random]] (draws per grid point)")
    if samples is not None and not random:
        raise at.error("sweep.samples", "has no [[sweep.random]] variables to draw")
    return grid, random, samples or 1


def check_scheduler_address(address: str, key: str, at: Located | None) -> None:
    """tcp://HOST:PORT (or tls://); reachability is checked when the campaign starts."""
    if not re.fullmatch(r"(tcp|tls)://[^\s:/]+:\d{1,5}", address):
        message = f"scheduler address must look like tcp://HOST:PORT, got {address!r}"
        raise at.error(key, message) if at else CampaignError(message, key)
