"""The robots the co-simulation scenarios run on, and a one-call scenario runner."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np
from fmpy import read_model_description

from mil.cosim import CoSimulation, CoSimulationResult, ParameterChange, fmu_dof, read_plant_pose, vector_names
from references import PeriodicPath, TaskReference
from repo_paths import fmu_path

PANDA_READY = (0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4)

LAW_JOINT_PD = 0
LAW_CARTESIAN_PD = 2
LAW_CARTESIAN_PD_JOINT_DAMPING = 3
LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS = 4
LAW_RESOLVED_ACCELERATION = 5
LAW_NAMES = {2: "Cartesian PD + g", 3: "Cartesian PD + g + joint damping",
             4: "operational-space inverse dynamics", 5: "resolved acceleration"}


def gains_for(law: int, dof: int) -> dict[str, float]:
    """Controller gains per law: the defaults (K_P = 400 1/s², ζ = 1) suit the acceleration-level
    laws 4 and 5; the PD laws 2 and 3 take physical stiffness and damping, set here to
    1000 N/m, 100 N·s/m, 50 N·m/rad, 3 N·m·s/rad (about critically damped for the tip's
    operational-space inertia) and, for law 3, 2 N·m·s/rad of joint damping. The defaults used
    as N/m and N·m/rad make the wrist's sampled PD loop unstable at 1 kHz (K_D h / I > 2)."""
    if law not in (LAW_CARTESIAN_PD, LAW_CARTESIAN_PD_JOINT_DAMPING):
        return {}
    gains: dict[str, float] = {"use_damping_ratio": False}
    for axis in range(1, 4):
        gains.update({f"kp[{axis}]": 1000.0, f"kd[{axis}]": 100.0, f"kp[{axis + 3}]": 50.0, f"kd[{axis + 3}]": 3.0})
    if law == LAW_CARTESIAN_PD_JOINT_DAMPING:
        gains.update({f"kd_joint[{i}]": 2.0 for i in range(1, dof + 1)})
    return gains


@dataclass(frozen=True)
class ScenarioRobot:
    """A robot with FMUs in build/fmus/<name>/ and the configurations the scenarios start from."""

    name: str
    home: tuple[float, ...]
    near_singular: tuple[float, ...]  # a configuration at or next to a kinematic singularity
    effort_limits: tuple[float, ...]
    redundant: bool = field(default=False)

    @property
    def controller(self):
        return fmu_path(self.name, "controller")

    @property
    def plant(self):
        return fmu_path(self.name, "plant")

    @property
    def dof(self) -> int:
        return fmu_dof(self.plant)

    def home_pose(self) -> tuple[np.ndarray, np.ndarray]:
        return read_plant_pose(self.plant, self.home)


ROBOTS = {
    # Panda-like default arm: elbow almost straight (q4 → 0) is the near-singular pose.
    "arm7": ScenarioRobot("arm7", PANDA_READY, (0.0, -np.pi / 4, 0.0, -0.12, 0.0, np.pi / 2, np.pi / 4),
                          (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0), redundant=True),
    "panda": ScenarioRobot("panda", PANDA_READY, (0.0, -np.pi / 4, 0.0, -0.12, 0.0, np.pi / 2, np.pi / 4),
                           (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0), redundant=True),
    # UR5: wrist 2 at 0 aligns the wrist 1 and wrist 3 axes (wrist singularity).
    "ur5": ScenarioRobot("ur5", (0.0, -1.2, 1.5, -1.87, -1.57, 0.0), (0.0, -1.2, 1.5, -1.87, 0.0, 0.0),
                         (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)),
}


def outward_plane(position: np.ndarray) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """u = horizontal direction from the base axis to the tip, v = e_z × u (paths move outward)."""
    radial = np.array([position[0], position[1], 0.0])
    u = radial / np.linalg.norm(radial) if np.linalg.norm(radial) > 1e-3 else np.array([1.0, 0.0, 0.0])
    v = np.cross([0.0, 0.0, 1.0], u)
    return tuple(u), tuple(v)


def periodic_path(robot: ScenarioRobot, shape: str, tilt: float = 0.0) -> PeriodicPath:
    """Circle/figure-eight (r 0.1 m, 0.5 Hz) starting at the home pose, in its outward horizontal plane."""
    position, quaternion = robot.home_pose()
    return periodic_path_at(position, quaternion, shape, tilt)


def periodic_path_at(position: np.ndarray, quaternion: np.ndarray, shape: str, tilt: float = 0.0) -> PeriodicPath:
    """Circle/figure-eight (r 0.1 m, 0.5 Hz) starting at the given pose, in its outward horizontal plane."""
    u, v = outward_plane(position)
    return PeriodicPath(shape, position, quaternion, radius=0.1, frequency=0.5, tilt=tilt, u=u, v=v)


def fmu_has_variable(fmu, name: str) -> bool:
    return any(variable.name == name for variable in read_model_description(str(fmu)).modelVariables)


def run_tracking(robot: ScenarioRobot, reference: Callable[[float], TaskReference], stop_time: float,
                 law: int = LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS, step: float = 1e-3,
                 controller_parameters: Mapping[str, float] | None = None,
                 plant_parameters: Mapping[str, float] | None = None,
                 q_null: Callable[[float], np.ndarray] | None = None,
                 changes: tuple[ParameterChange, ...] = ()) -> CoSimulationResult:
    """Co-simulate robot's controller + plant from rest at home, with p_d/quat_d/v_d/a_d from `reference`."""
    dof = len(robot.home)
    null_names = vector_names("q_null", dof)
    home = np.asarray(robot.home)

    def inputs(t: float) -> dict[str, float]:
        values = reference(t).as_inputs()
        values.update(zip(null_names, map(float, home if q_null is None else q_null(t))))
        return values

    parameters = {"law": law, "reference": 0}
    parameters.update(controller_parameters or {})
    plant = dict(zip(vector_names("q0", dof), robot.home))
    plant.update(plant_parameters or {})
    return CoSimulation(robot.controller, robot.plant, stop_time=stop_time, step=step,
                        controller_parameters=parameters, plant_parameters=plant,
                        external_inputs=inputs, changes=changes).run()


def assert_finite(result: CoSimulationResult) -> None:
    """No NaN or inf anywhere in the recorded signals."""
    bad = [key for key, values in result.signals.items() if not np.all(np.isfinite(values))]
    assert not bad, f"non-finite signals: {bad}"
