"""The controller FMU against a plant and a law that are not the project's own.

1. Closed loop: the controller FMU (FMPy, FMU2Slave) drives a Python plant that integrates
   Pinocchio's `aba` on the same URDF (RK4 at 1e-4 s, τ held over each 1 ms step;
   `reference_osid.simulate_reference`), on the issue-5 circle: RMS position error
   ≤ 20 µm after the 1 s settling window (and ≤ 10× the measured figure of
   docs/validation.md §8).
2. Full OSID torque: at random states (non-zero pose error, q̇, reference twist and
   acceleration, posture error in the nullspace, random per-axis gains) the FMU's τ
   equals `reference_osid.osid_torque` in the form docs/control.md gives law 4 (c through
   μ = Λ(J M⁻¹ c − J̇q̇)), an independent implementation on Pinocchio's M, J, J̇q̇, c, g and
   log3, within 1e-9 relative (‖Δτ‖ ≤ 1e-9 ‖τ‖).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from pinocchio_oracle import PinocchioChain
from reference_osid import osid_torque, quaternion_of, simulate_reference
from references import TaskReference
from repo_paths import MODELS_DIR, example_robot_data_dir, fmu_path
from rotations import quaternion_from_axis_angle, quaternion_multiply
from scenarios import PANDA_READY, ROBOTS, periodic_path_at
from figures_table import POSITION_FLOOR_M, SCALED_ERROR_FLOOR, assert_within_documented
from tracking_metrics import report

CHAINS = {
    "arm7": (lambda: MODELS_DIR / "arm7.urdf", "base_link", "tcp", PANDA_READY),
    "ur5": (lambda: example_robot_data_dir() / "ur_description/urdf/ur5_robot.urdf", "world", "tool0",
            ROBOTS["ur5"].home),
}
# Measured (docs/validation.md §8): circle RMS 3.5 µm (arm7), 8.9 µm (ur5).
MAX_RMS_POSITION = {"arm7": 20e-6, "ur5": 20e-6}
NO_LIMIT = 1.7976931348623157e308
# Largest tip-path difference between the FMU loop and the plain-law loop [m] (set after measuring).
MAX_PATH_DIFFERENCE = 2e-7


class ControllerFmu:
    """The controller FMU through FMPy's FMU2Slave, addressed by variable name."""

    def __init__(self, robot: str, parameters: dict[str, float], dof: int):
        path = fmu_path(robot, "controller")
        description = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in description.modelVariables}
        self.types = {v.name: v.type for v in description.modelVariables}
        self.slave = FMU2Slave(guid=description.guid, unzipDirectory=extract(str(path)),
                               modelIdentifier=description.coSimulation.modelIdentifier, instanceName="independent")
        self.dof = dof
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.set(parameters)
        self.slave.enterInitializationMode()
        self.time = 0.0
        self.initialized = False

    def names(self, base: str, n: int) -> list[str]:
        return [f"{base}[{i}]" for i in range(1, n + 1)]

    def set(self, values: dict[str, float]) -> None:
        by_type: dict[str, tuple[list[int], list]] = {}
        for name, value in values.items():
            vrs, vals = by_type.setdefault(self.types[name], ([], []))
            vrs.append(self.vr[name])
            vals.append(value)
        for kind, (vrs, vals) in by_type.items():
            if kind == "Real":
                self.slave.setReal(vrs, [float(v) for v in vals])
            elif kind == "Integer":
                self.slave.setInteger(vrs, [int(v) for v in vals])
            else:
                self.slave.setBoolean(vrs, [bool(v) for v in vals])

    def inputs(self, q, dq, wanted: TaskReference, q_null=None) -> None:
        values = dict(zip(self.names("q", self.dof), q))
        values.update(zip(self.names("dq", self.dof), dq))
        values.update(wanted.as_inputs())
        if q_null is not None:
            values.update(zip(self.names("q_null", self.dof), q_null))
        self.set(values)

    def torque(self) -> np.ndarray:
        return np.array(self.slave.getReal([self.vr[n] for n in self.names("tau", self.dof)]))

    def status(self) -> int:
        return int(self.slave.getInteger([self.vr["status"]])[0])

    def step_from(self, t: float, q, dq, wanted: TaskReference) -> np.ndarray:
        """τ at communication point t for the measured (q, q̇); steps the FMU to t first."""
        if not self.initialized:
            self.inputs(q, dq, wanted)
            self.slave.exitInitializationMode()
            self.initialized = True
        elif t > self.time + 1e-12:
            self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=t - self.time)
            self.time = t
        self.inputs(q, dq, wanted)
        return self.torque()

    def close(self) -> None:
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()


@pytest.mark.parametrize("robot_name", list(CHAINS))
def test_controller_fmu_tracks_a_circle_on_a_pinocchio_plant(robot_name):
    locate, base, tip, home = CHAINS[robot_name]
    oracle = PinocchioChain(locate(), base, tip)
    home = np.asarray(home)
    start = oracle.terms(home, np.zeros(len(home)))
    path = periodic_path_at(start.position, quaternion_of(start.rotation), "circle")
    fmu = ControllerFmu(robot_name, {"law": 4, "reference": 0}, len(home))
    try:
        run = simulate_reference(oracle, path, home, duration=3.0, controller=fmu.step_from)
        assert fmu.status() == 0
    finally:
        fmu.close()
    # The same loop with the plain Python implementation of the law (reference_osid).
    plain = simulate_reference(oracle, path, home, duration=3.0)
    window = run["time"] >= 1.0
    position_error = np.linalg.norm(run["position"] - run["desired_position"], axis=1)[window]
    plain_error = np.linalg.norm(plain["position"] - plain["desired_position"], axis=1)[window]
    rms = float(np.sqrt(np.mean(position_error**2)))
    plain_rms = float(np.sqrt(np.mean(plain_error**2)))
    apart = float(np.max(np.linalg.norm(run["position"] - plain["position"], axis=1)))
    report("controller FMU on a Pinocchio ABA plant, circle", robot_name, rms_pos_um=rms * 1e6,
           max_pos_um=float(position_error.max() * 1e6), plain_law_rms_pos_um=plain_rms * 1e6,
           max_path_difference_m=apart)
    assert np.all(np.isfinite(run["tau"]))
    assert rms <= MAX_RMS_POSITION[robot_name]
    # "The FMUs reproduce a plain implementation of the law" (docs/validation.md §4), asserted.
    assert abs(rms - plain_rms) <= 0.01 * plain_rms
    assert apart <= MAX_PATH_DIFFERENCE
    # Each figure within 10× of its cell of the generated table independent-plant (docs/validation.md §8).
    scenario = "controller FMU on a Pinocchio ABA plant, circle"
    assert_within_documented(rms * 1e6, scenario, robot_name, "rms_pos_um")
    assert_within_documented(float(position_error.max() * 1e6), scenario, robot_name, "max_pos_um")
    assert_within_documented(plain_rms * 1e6, scenario, robot_name, "plain_law_rms_pos_um")
    assert_within_documented(apart, scenario, robot_name, "max_path_difference_m", floor=POSITION_FLOOR_M)


def random_reference(rng: np.random.Generator, position: np.ndarray, quaternion: np.ndarray) -> TaskReference:
    """A reference 0–5 cm and 0–0.3 rad away from the current pose, with a random twist and acceleration."""
    axis = rng.normal(size=3)
    rotation = quaternion_from_axis_angle(axis / np.linalg.norm(axis), rng.uniform(0.0, 0.3))
    return TaskReference(position=position + rng.uniform(-0.05, 0.05, 3),
                         quaternion=quaternion_multiply(rotation, quaternion),
                         velocity=rng.uniform(-0.3, 0.3, 6), acceleration=rng.uniform(-1.0, 1.0, 6))


@pytest.mark.parametrize("robot_name", list(CHAINS))
def test_full_osid_torque_equals_an_independent_implementation(robot_name):
    locate, base, tip, home = CHAINS[robot_name]
    oracle = PinocchioChain(locate(), base, tip)
    dof = oracle.dof
    rng = np.random.default_rng(20261215)
    kp = rng.uniform(100.0, 900.0, 6)
    kd = rng.uniform(10.0, 60.0, 6)
    kp_null, kd_null = 15.0, 4.0
    parameters = {"law": 4, "reference": 0, "use_damping_ratio": False, "use_q_null_input": True,
                  "kp_null": kp_null, "kd_null": kd_null, "null_projector": 0, "tau_null_max": NO_LIMIT,
                  "dls_sigma_threshold": 1e-12, "err_clip_pos": 1e3, "err_clip_ori": 1e3, "joint_limit_gain": 0.0,
                  "gravity_comp": True, "coriolis_comp": True}
    parameters.update(zip([f"kp[{i}]" for i in range(1, 7)], kp))
    parameters.update(zip([f"kd[{i}]" for i in range(1, 7)], kd))
    parameters.update({f"tau_max[{i}]": NO_LIMIT for i in range(1, dof + 1)})
    parameters.update({f"tau_rate_max[{i}]": NO_LIMIT for i in range(1, dof + 1)})
    fmu = ControllerFmu(robot_name, parameters, dof)
    worst, sizes = 0.0, []
    try:
        home = np.asarray(home)
        fmu.inputs(home, np.zeros(dof), random_reference(rng, *pose_of(oracle, home)), home)
        fmu.slave.exitInitializationMode()
        lower, upper = oracle.position_limits()
        for k in range(50):
            q = home + rng.uniform(-0.3, 0.3, dof)
            q = np.clip(q, lower + 0.05, upper - 0.05)
            dq = rng.uniform(-1.0, 1.0, dof)
            q_null = q + rng.uniform(-0.3, 0.3, dof)
            wanted = random_reference(rng, *pose_of(oracle, q))
            fmu.slave.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
            fmu.inputs(q, dq, wanted, q_null)
            ours = fmu.torque()
            assert fmu.status() == 0
            reference = osid_torque(oracle, q, dq, wanted, kp, kd, q_null, kp_null=kp_null, kd_null=kd_null,
                                    coriolis_in_task_space=True)
            worst = max(worst, float(np.linalg.norm(ours - reference) / np.linalg.norm(reference)))
            sizes.append(float(np.linalg.norm(reference)))
    finally:
        fmu.close()
    report("full OSID torque vs independent Pinocchio implementation", robot_name, states=50,
           worst_relative=worst, median_tau_norm=float(np.median(sizes)))
    assert worst <= 1e-9
    assert_within_documented(worst, "full OSID torque vs independent Pinocchio implementation", robot_name,
                             "worst_relative", floor=SCALED_ERROR_FLOOR)


def pose_of(oracle: PinocchioChain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    terms = oracle.terms(q, np.zeros(len(q)))
    return terms.position, quaternion_of(terms.rotation)
