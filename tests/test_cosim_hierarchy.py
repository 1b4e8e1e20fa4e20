"""Issue 9: the multi-task controller FMU (strict task hierarchy) on Baxter's whole tree,
co-simulated with FMPy at 1 kHz against the plant FMU of the same tree.

- baxter_two_arms: left hand pose (level 1), right hand pose (level 2), posture (level 3):
  both hands track circles of r = 0.1 m at 0.5 Hz; RMS position error ≤ 20 µm each.
- baxter_conflict: the same plus a level-3 task that pulls the left hand 0.15 m away
  (posture at level 4): level 1 stays at ≤ 20 µm RMS.
- a target out of reach: bounded torques, the `damped` status flag, no NaN.
Errors are the controller's own outputs `<task>.err_pos` (‖p_d − FK(q)‖ of the plant's
state at each communication point), over 1 … 3 s (after the smooth start from rest).
Built by `tests/fmu_builds.sh baxter` (tests/run_all.sh does).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from fmpy import read_model_description

from mil.cosim import CoSimulation, vector_names
from repo_paths import FMU_DIR, MissingDependency

H = 1e-3
RADIUS, FREQUENCY = 0.1, 0.5
# Baxter's arms bent in front of the body (away from singularities and limits). The FMUs
# model the whole tree, 19 DOF: head pan, two 7-DOF arms and four finger joints.
# With s1 = 0.3 the shoulders hold 28 N·m against gravity of their 50 N·m effort limit,
# which leaves room for the motion (at s1 = −0.55 gravity alone needs 48 N·m).
HOME = {"left_s1": 0.3, "left_e1": 1.6, "left_w1": 0.5, "right_s1": 0.3, "right_e1": 1.6, "right_w1": 0.5}
# The circles start from rest: the phase accelerates smoothly over RAMP seconds (zero
# velocity and acceleration at t = 0, full speed with zero phase acceleration at RAMP).
RAMP = 1.0


def fmu(directory: str, file: str):
    path = FMU_DIR / directory / file
    if not path.is_file():
        raise MissingDependency(f"{path} is missing: build it with `bash tests/fmu_builds.sh baxter`")
    return path


@pytest.fixture(scope="module")
def plant():
    return fmu("baxter", "baxter_plant.fmu")


@pytest.fixture(scope="module")
def two_arms():
    return fmu("baxter_two_arms", "baxter_hierarchy.fmu")


@pytest.fixture(scope="module")
def conflict():
    return fmu("baxter_conflict", "baxter_hierarchy.fmu")


def joint_names(controller) -> list[str]:
    """Joint names in the FMU's order, from the descriptions of q[i]."""
    names = {}
    for v in read_model_description(str(controller)).modelVariables:
        match = re.fullmatch(r"q\[(\d+)\]", v.name)
        if match:
            names[int(match.group(1))] = v.description.rsplit("joint ", 1)[1]
    return [names[i] for i in sorted(names)]


def home(controller) -> np.ndarray:
    """HOME; the prismatic finger joints (0 … 0.0208 m) half open, every other joint at 0."""
    return np.array([HOME.get(name, 0.01 if "finger" in name else 0.0) for name in joint_names(controller)])


def plant_start(q0: np.ndarray) -> dict[str, float]:
    return dict(zip(vector_names("q0", len(q0)), q0))


def initial_poses(controller, plant, q0) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every frame task's pose at q0, read from the controller's outputs at t = 0."""
    result = CoSimulation(controller, plant, stop_time=0.0, step=H, plant_parameters=plant_start(q0)).run()
    poses = {}
    for task in ("left", "right"):
        p = np.array([result.signal(f"controller.{task}.p[{i}]")[0] for i in (1, 2, 3)])
        quat = np.array([result.signal(f"controller.{task}.quat[{i}]")[0] for i in (1, 2, 3, 4)])
        poses[task] = (p, quat)
    return poses


def phase(t: float) -> tuple[float, float, float]:
    """φ, φ̇, φ̈ / ω: t³/T² − t⁴/2T³ on [0, T] (φ̇ = 0 at 0, 1 at T, φ̈ = 0 at both), then t − T/2."""
    if t >= RAMP:
        return t - RAMP / 2, 1.0, 0.0
    x = t / RAMP
    return RAMP * (x**3 - x**4 / 2), 3 * x**2 - 2 * x**3, (6 * x - 6 * x**2) / RAMP


def circle(center: np.ndarray, plane: tuple[int, int]):
    """p, v, a of a circle of RADIUS at FREQUENCY in the plane of base axes `plane`."""
    omega = 2 * np.pi * FREQUENCY
    u, w = np.zeros(3), np.zeros(3)
    u[plane[0]], w[plane[1]] = 1.0, 1.0

    def sample(t: float):
        s, ds, dds = phase(t)
        angle, rate, acceleration = omega * s, omega * ds, omega * dds
        radial = np.cos(angle) * u + np.sin(angle) * w
        tangent = -np.sin(angle) * u + np.cos(angle) * w
        p = center + RADIUS * radial
        v = RADIUS * rate * tangent
        a = RADIUS * acceleration * tangent - RADIUS * rate**2 * radial
        return p, v, a

    return sample


def pose_inputs(task: str, p, quat, v=np.zeros(3), a=np.zeros(3)) -> dict[str, float]:
    inputs = dict(zip(vector_names(f"{task}.p_d", 3), p))
    inputs.update(zip(vector_names(f"{task}.quat_d", 4), quat))
    inputs.update(zip(vector_names(f"{task}.v_d", 6), [*v, 0.0, 0.0, 0.0]))
    inputs.update(zip(vector_names(f"{task}.a_d", 6), [*a, 0.0, 0.0, 0.0]))
    return inputs


def rms_after(result, key: str, start: float = RAMP) -> float:
    window = result.time >= start - 0.5 * H
    return float(np.sqrt(np.mean(result.signal(key)[window] ** 2)))


def two_circles(controller, plant, extra=lambda t, poses: {}):
    q0 = home(controller)
    poses = initial_poses(controller, plant, q0)
    # Circles starting at the initial hand positions: the left one horizontal, the right
    # one vertical (x–z), so the two arms move differently.
    left = circle(poses["left"][0] - np.array([RADIUS, 0.0, 0.0]), (0, 1))
    right = circle(poses["right"][0] - np.array([RADIUS, 0.0, 0.0]), (0, 2))

    def inputs(t: float) -> dict[str, float]:
        values = pose_inputs("left", left(t)[0], poses["left"][1], *left(t)[1:])
        values.update(pose_inputs("right", right(t)[0], poses["right"][1], *right(t)[1:]))
        values.update(zip(vector_names("posture.q_d", len(q0)), q0))
        values.update(extra(t, poses))
        return values

    return CoSimulation(controller, plant, stop_time=3.0, step=H, plant_parameters=plant_start(q0),
                        external_inputs=inputs).run()


def assert_finite(result) -> None:
    for key, values in result.signals.items():
        assert np.all(np.isfinite(values)), f"{key} is not finite"


def test_the_multi_task_fmus_pass_fmpy_validation(two_arms, conflict):
    from fmpy.validation import validate_fmu

    for path in (two_arms, conflict):
        assert validate_fmu(str(path)) == []


def test_the_hierarchy_is_visible_in_the_model_description(two_arms):
    description = read_model_description(str(two_arms))
    assert "level 1: left = pose of left_gripper" in description.description
    assert "level 3: posture" in description.description
    names = {v.name for v in description.modelVariables}
    for name in ("left.p_d[1]", "left.quat_d[4]", "right.v_d[6]", "posture.q_d[15]", "left.kp[6]",
                 "posture.kp[1]", "left.err_pos", "right.err_ori", "level_sigma_min[3]", "level_damped[3]",
                 "damped", "saturated", "status"):
        assert name in names, name
    kp = next(v for v in description.modelVariables if v.name == "left.kp[1]")
    assert kp.causality == "parameter" and kp.variability == "tunable"


def test_two_hands_track_two_circles_at_priorities_1_and_2(two_arms, plant):
    result = two_circles(two_arms, plant)
    assert_finite(result)
    left, right = rms_after(result, "controller.left.err_pos"), rms_after(result, "controller.right.err_pos")
    left_orientation = rms_after(result, "controller.left.err_ori")
    print(f"Baxter two circles: RMS position error left {left * 1e6:.2f} µm, right {right * 1e6:.2f} µm; "
          f"orientation RMS left {left_orientation:.2e} rad")
    # Acceptance: ≤ 20 µm each (docs/fmu.md quotes the measured figures: 4.23 µm, 4.11 µm,
    # 2.0e-5 rad, each held within 10× here).
    assert left <= 20e-6 and right <= 20e-6
    assert left_orientation <= 2.0e-4
    assert np.all(result.signal("controller.status") == 0)
    # Levels 1 and 2 were never damped (feasible all along).
    assert np.all(result.signal("controller.level_damped[1]") == 0)
    assert np.all(result.signal("controller.level_damped[2]") == 0)
    assert np.all(result.signal("controller.damped") == 0)


def test_a_level_3_task_pulling_the_level_1_hand_away_leaves_level_1_on_its_circle(conflict, plant):
    def pull(t, poses):
        target = poses["left"][0] + np.array([0.0, 0.15, 0.0])
        values = dict(zip(vector_names("left_pull.p_d", 3), target))
        values.update(zip(vector_names("left_pull.v_d", 3), np.zeros(3)))
        values.update(zip(vector_names("left_pull.a_d", 3), np.zeros(3)))
        return values

    result = two_circles(conflict, plant, pull)
    assert_finite(result)
    left = rms_after(result, "controller.left.err_pos")
    pull_error = rms_after(result, "controller.left_pull.err_pos")
    print(f"Baxter conflict: level-1 RMS {left * 1e6:.2f} µm while the level-3 pull stays "
          f"{pull_error * 1e3:.1f} mm (RMS) from its target")
    assert left <= 20e-6
    assert pull_error > 0.05, "the pulling task must really conflict"
    # docs/fmu.md: the pull stays 0.21 m (RMS) from its target.
    assert pull_error <= 2.1
    assert np.all(result.signal("controller.level_damped[1]") == 0)


def test_a_target_out_of_reach_gives_bounded_torques_a_flag_and_no_nan(two_arms, plant):
    q0 = home(two_arms)
    poses = initial_poses(two_arms, plant, q0)
    far = poses["left"][0] + np.array([1.5, 0.5, 0.0])
    tau_max = np.array([v.start for v in read_model_description(str(two_arms)).modelVariables
                        if v.name.startswith("tau_max[")], dtype=float)

    def inputs(t: float) -> dict[str, float]:
        values = pose_inputs("left", far, poses["left"][1])
        values.update(pose_inputs("right", poses["right"][0], poses["right"][1]))
        values.update(zip(vector_names("posture.q_d", len(q0)), q0))
        return values

    result = CoSimulation(two_arms, plant, stop_time=2.0, step=H, plant_parameters=plant_start(q0),
                          external_inputs=inputs).run()
    assert_finite(result)
    tau = result.vector("controller.tau", len(q0))
    assert np.all(np.abs(tau) <= tau_max * (1 + 1e-12))
    assert np.any(result.signal("controller.damped") == 1), "the stretched arm must be reported damped"
    assert np.all(result.signal("controller.status") == 0)
    # The unreachable level-1 task does not disturb level 2 (the right hand holds still).
    assert rms_after(result, "controller.right.err_pos", 0.5) <= 1e-3
