"""Project issue 5: co-simulate each robot's controller FMU with its plant FMU and verify tracking.

All runs start from rest at the robot's home configuration; the plant is the same
generated model as the controller's unless a payload is added. Errors are measured
from the *plant's* pose outputs against the reference fed to the controller.
"""

from __future__ import annotations

import numpy as np
import pytest

from mil.cosim import ParameterChange, read_plant_pose, vector_names
from references import MinimumJerkPose, PoseHold
from rotations import quaternion_from_axis_angle, quaternion_multiply, rotation_angle_between
from scenarios import (LAW_CARTESIAN_PD, LAW_CARTESIAN_PD_JOINT_DAMPING, LAW_NAMES,
                       LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS, LAW_RESOLVED_ACCELERATION, ROBOTS,
                       assert_finite, fmu_has_variable, gains_for, periodic_path, run_tracking)
from tracking_metrics import figures_dict, pose_errors, report, tracking_figures

ARMS = ["arm7", "panda", "ur5"]
REDUNDANT_ARMS = ["arm7", "panda"]
# Issue 5: perfect model, OSID at 1 kHz, after a 1 s settling window.
MAX_RMS_POSITION = 50e-6
MAX_POSITION = 100e-6
MAX_ORIENTATION = 1e-3
SETTLING = 1.0


# What docs/validation.md §4 reports per (scenario, robot): RMS and max position error
# [µm] and max orientation error [rad] after the settling window. Every run asserts each
# figure within 2× of its documented value (the runs are deterministic; 2× leaves room for
# rounding changes in the generated code, and is well inside the 10× the project allows).
DOCUMENTED = {
    ("circle", "arm7"): (3.55, 5.76, 9.1e-5), ("circle", "panda"): (4.32, 5.69, 5.4e-5),
    ("circle", "ur5"): (8.92, 12.8, 1.8e-7),
    ("figure-eight", "arm7"): (9.20, 15.0, 9.6e-5), ("figure-eight", "panda"): (11.0, 16.8, 6.2e-5),
    ("figure-eight", "ur5"): (13.3, 20.1, 1.1e-5),
    ("internal circle", "arm7"): (5.67, 8.41, 1.3e-4),
    ("internal figure-eight", "arm7"): (9.09, 15.2, 9.8e-5),
    ("circle 2 ms", "arm7"): (7.05, 11.4, 1.8e-4), ("circle 2 ms", "panda"): (8.59, 11.3, 1.1e-4),
    ("circle 5 ms", "arm7"): (17.3, 28.1, 4.4e-4), ("circle 5 ms", "panda"): (21.0, 27.7, 2.6e-4),
    ("payload", "arm7"): (9050.0, 11500.0, 0.047), ("payload", "panda"): (7650.0, 9510.0, 0.038),
    ("payload", "ur5"): (7180.0, 7370.0, 0.010),
}
DOCUMENTED_FACTOR = 2.0


def assert_near_documented(scenario: str, robot_name: str, figures) -> None:
    """RMS, max position and max orientation error each ≤ 2× what docs/validation.md says."""
    rms_um, max_um, max_ori = DOCUMENTED[(scenario, robot_name)]
    for what, measured, documented in [("RMS position [µm]", figures.rms_position * 1e6, rms_um),
                                       ("max position [µm]", figures.max_position * 1e6, max_um),
                                       ("max orientation [rad]", figures.max_orientation, max_ori)]:
        assert measured <= DOCUMENTED_FACTOR * documented, (
            f"{scenario} / {robot_name}: {what} {measured:.3g} > {DOCUMENTED_FACTOR}× the documented {documented:.3g}")


# docs/validation.md §4 table row label → DOCUMENTED scenario.
DOCS_ROWS = {
    "circle, OSID, 1 ms": "circle", "figure-eight ±0.3 rad yaw, OSID, 1 ms": "figure-eight",
    "controller's own circle (`reference = 2`)": "internal circle",
    "controller's own figure-eight (`reference = 3`, ±0.3 rad)": "internal figure-eight",
    "circle, OSID, 2 ms step": "circle 2 ms", "circle, OSID, 5 ms step": "circle 5 ms",
    "circle, 1 kg payload unknown to the controller": "payload",
}


def documented_table() -> dict[tuple[str, str], tuple[float, float, float]]:
    """(scenario, robot) → (RMS µm, max µm, max orientation rad) read from docs/validation.md §4
    ("arm7 / panda" cells hold one value per robot; "9 050" is 9050)."""
    from repo_paths import REPO_ROOT

    table = {}
    for line in (REPO_ROOT / "docs" / "validation.md").read_text().splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) != 6 or cells[0] not in DOCS_ROWS:
            continue
        robots = cells[1].split(" / ")
        columns = [[float(v.replace(" ", "")) for v in cell.split(" / ")] for cell in (cells[2], cells[3], cells[5])]
        for k, robot in enumerate(robots):
            table[(DOCS_ROWS[cells[0]], robot)] = tuple(column[k] for column in columns)
    return table


def test_the_asserted_figures_are_the_documented_table():
    """DOCUMENTED (what the runs below are held to) is exactly what docs/validation.md §4
    prints, so neither can change without the other."""
    table = documented_table()
    assert set(DOCUMENTED) <= set(table), sorted(set(DOCUMENTED) - set(table))
    for key, figures in DOCUMENTED.items():
        assert table[key] == figures, (key, table[key], figures)


def osid_circle(robot, **kwargs):
    return run_tracking(robot, periodic_path(robot, "circle"), stop_time=5.0, **kwargs)


@pytest.mark.parametrize("robot_name", ["arm7"])
def test_controller_and_plant_report_the_same_pose(robot_name):
    """The controller's p/quat outputs (from its q input) equal the plant's; err_pos matches ours."""
    robot = ROBOTS[robot_name]
    result = run_tracking(robot, periodic_path(robot, "circle"), stop_time=1.5)
    np.testing.assert_allclose(result.vector("controller.p", 3), result.vector("plant.p", 3), atol=1e-12)
    same_sign = np.sign(np.sum(result.vector("controller.quat", 4) * result.vector("plant.quat", 4), axis=1))
    np.testing.assert_allclose(result.vector("controller.quat", 4) * same_sign[:, None],
                               result.vector("plant.quat", 4), atol=1e-12)
    position_error, orientation_error = pose_errors(result)
    np.testing.assert_allclose(result.signal("controller.err_pos"), position_error, atol=1e-12)
    np.testing.assert_allclose(result.signal("controller.err_ori"), orientation_error, atol=1e-9)


@pytest.mark.parametrize("law", [LAW_CARTESIAN_PD, LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS])
@pytest.mark.parametrize("robot_name", ARMS)
def test_regulation_to_a_distant_pose(robot_name, law):
    """Step to a pose 0.17 m and 0.3 rad away: within 1 mm / 0.01 rad after 3.5 s, no NaN."""
    robot = ROBOTS[robot_name]
    position, quaternion = robot.home_pose()
    goal = PoseHold(position + np.array([0.1, 0.1, -0.1]),
                    quaternion_multiply(quaternion_from_axis_angle([1.0, 0.0, 0.0], 0.3), quaternion))
    result = run_tracking(robot, goal, stop_time=4.0, law=law, controller_parameters=gains_for(law, len(robot.home)))
    assert_finite(result)
    final = tracking_figures(result, start=3.5)
    report("regulation", robot_name, law=LAW_NAMES[law], **figures_dict(final))
    # docs/validation.md §4, max position error in [3.5, 4] s [µm].
    documented_max_um = {LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS: {"arm7": 4e-4, "panda": 3e-4, "ur5": 2e-8},
                         LAW_CARTESIAN_PD: {"arm7": 16.3, "panda": 21.3, "ur5": 0.015}}[law][robot_name]
    assert final.max_position * 1e6 <= DOCUMENTED_FACTOR * documented_max_um
    assert final.max_position <= 1e-3
    assert final.max_orientation <= 1e-2
    assert result.signal("controller.status")[-1] == 0


@pytest.mark.parametrize("robot_name", ARMS)
def test_circle_tracking_with_operational_space_inverse_dynamics(robot_name):
    """Circle r = 0.1 m at 0.5 Hz, constant orientation: RMS ≤ 50 µm, max ≤ 100 µm, ≤ 1 mrad."""
    robot = ROBOTS[robot_name]
    result = osid_circle(robot)
    assert_finite(result)
    figures = tracking_figures(result, start=SETTLING)
    report("circle OSID 1 ms", robot_name, **figures_dict(figures))
    assert_near_documented("circle", robot_name, figures)
    assert figures.rms_position <= MAX_RMS_POSITION
    assert figures.max_position <= MAX_POSITION
    assert figures.max_orientation <= MAX_ORIENTATION
    assert np.all(result.signal("controller.status") == 0)


@pytest.mark.parametrize("robot_name", ARMS)
def test_figure_eight_with_orientation_change(robot_name):
    """Figure-eight with ±0.3 rad yaw: same thresholds as the circle."""
    robot = ROBOTS[robot_name]
    result = run_tracking(robot, periodic_path(robot, "figure_eight", tilt=0.3), stop_time=5.0)
    assert_finite(result)
    figures = tracking_figures(result, start=SETTLING)
    report("figure-eight OSID 1 ms", robot_name, **figures_dict(figures))
    assert_near_documented("figure-eight", robot_name, figures)
    assert figures.rms_position <= MAX_RMS_POSITION
    assert figures.max_position <= MAX_POSITION
    assert figures.max_orientation <= MAX_ORIENTATION


# Measured maximum position error [m] of the circle with the other laws (docs/validation.md §4).
DOCUMENTED_OTHER_LAW_MAX = {
    ("arm7", LAW_CARTESIAN_PD): 14.3e-3, ("panda", LAW_CARTESIAN_PD): 15.3e-3,
    ("arm7", LAW_CARTESIAN_PD_JOINT_DAMPING): 21.2e-3, ("panda", LAW_CARTESIAN_PD_JOINT_DAMPING): 22.4e-3,
    ("arm7", LAW_RESOLVED_ACCELERATION): 5.76e-6, ("panda", LAW_RESOLVED_ACCELERATION): 5.67e-6,
}


@pytest.mark.parametrize("law", [LAW_CARTESIAN_PD, LAW_CARTESIAN_PD_JOINT_DAMPING, LAW_RESOLVED_ACCELERATION])
@pytest.mark.parametrize("robot_name", ["arm7", "panda"])
def test_circle_tracking_with_the_other_laws(robot_name, law):
    """The same circle with the other task-space laws: finite, max error within 2× of the documented figure."""
    robot = ROBOTS[robot_name]
    result = osid_circle(robot, law=law, controller_parameters=gains_for(law, len(robot.home)))
    assert_finite(result)
    figures = tracking_figures(result, start=SETTLING)
    report("circle other law", robot_name, law=LAW_NAMES[law], **figures_dict(figures))
    # Within 2× of the maximum docs/validation.md §4 reports for this robot and law.
    assert figures.max_position <= 2.0 * DOCUMENTED_OTHER_LAW_MAX[(robot_name, law)]
    if law == LAW_RESOLVED_ACCELERATION:  # model-based with feed-forward, like OSID
        assert figures.max_position <= MAX_POSITION


@pytest.mark.parametrize("robot_name", ["arm7"])
def test_internal_circle_generator(robot_name):
    """reference = 2: the controller's own circle c + r(cos ωt, sin ωt, 0), started at the home pose
    (c = p₀ − r e_x); p_ref stays on the circle and the plant tracks it within the OSID thresholds."""
    robot = ROBOTS[robot_name]
    position, quaternion = robot.home_pose()
    center = position - np.array([0.1, 0.0, 0.0])
    parameters = {"reference": 2, "ref_radius": 0.1, "ref_frequency": 0.5}
    parameters.update(zip(vector_names("ref_center", 3), center))
    parameters.update(zip(vector_names("ref_quat", 4), quaternion))  # the circle's constant orientation
    result = run_tracking(robot, PoseHold(position, quaternion), stop_time=5.0, controller_parameters=parameters)
    assert_finite(result)
    radius = np.linalg.norm(result.vector("controller.p_ref", 3) - center, axis=1)
    np.testing.assert_allclose(radius, 0.1, atol=1e-9)
    travelled = np.ptp(result.vector("controller.p_ref", 3), axis=0)
    assert np.max(travelled) >= 0.19  # it really goes round the circle
    figures = tracking_figures(result, start=SETTLING, source="controller")
    report("internal circle generator", robot_name, **figures_dict(figures))
    assert_near_documented("internal circle", robot_name, figures)
    assert figures.rms_position <= MAX_RMS_POSITION
    assert figures.max_position <= MAX_POSITION
    assert figures.max_orientation <= MAX_ORIENTATION


@pytest.mark.parametrize("robot_name", ["arm7"])
def test_internal_figure_eight_generator(robot_name):
    """reference = 3: p_ref = c + (r sin ωt, (r/2) sin 2ωt, 0) and quat_ref swinging A sin ωt about
    the tool z axis, recomputed here from the parameters; the plant tracks it within the thresholds."""
    robot = ROBOTS[robot_name]
    position, quaternion = robot.home_pose()
    radius, frequency, amplitude = 0.1, 0.5, 0.3
    parameters = {"reference": 3, "ref_radius": radius, "ref_frequency": frequency, "ref_ori_amplitude": amplitude}
    parameters.update(zip(vector_names("ref_center", 3), position))
    parameters.update(zip(vector_names("ref_quat", 4), quaternion))
    result = run_tracking(robot, PoseHold(position, quaternion), stop_time=5.0, controller_parameters=parameters)
    assert_finite(result)
    phase = 2 * np.pi * frequency * result.time
    expected = position + np.column_stack([radius * np.sin(phase), 0.5 * radius * np.sin(2 * phase),
                                           np.zeros_like(phase)])
    np.testing.assert_allclose(result.vector("controller.p_ref", 3), expected, atol=1e-9)
    swing = rotation_angle_between(np.tile(quaternion, (len(phase), 1)), result.vector("controller.quat_ref", 4))
    np.testing.assert_allclose(swing, np.abs(amplitude * np.sin(phase)), atol=1e-9)
    figures = tracking_figures(result, start=SETTLING, source="controller")
    report("internal figure-eight generator", robot_name, **figures_dict(figures))
    assert_near_documented("internal figure-eight", robot_name, figures)
    assert figures.rms_position <= MAX_RMS_POSITION
    assert figures.max_position <= MAX_POSITION
    assert figures.max_orientation <= MAX_ORIENTATION


@pytest.mark.parametrize("robot_name", REDUNDANT_ARMS)
def test_nullspace_posture_change_keeps_the_end_effector(robot_name):
    """q_null steps by 0.5 rad on joint 1 at t = 0.5 s: posture moves, tip drifts ≤ 0.5 mm."""
    robot = ROBOTS[robot_name]
    position, quaternion = robot.home_pose()
    home = np.asarray(robot.home)
    target = home + np.array([0.5, 0, 0, 0, 0, 0, 0])
    # The controller's posture target is q at start unless told to follow the q_null input.
    parameters = {"use_q_null_input": True} if fmu_has_variable(robot.controller, "use_q_null_input") else {}
    result = run_tracking(robot, PoseHold(position, quaternion), stop_time=4.0, controller_parameters=parameters,
                          q_null=lambda t: home if t < 0.5 else target)
    assert_finite(result)
    q = result.vector("plant.q", len(home))
    position_error, orientation_error = pose_errors(result)
    moved = float(np.linalg.norm(q[-1] - home))
    before, after = float(np.linalg.norm(home - target)), float(np.linalg.norm(q[-1] - target))
    report("nullspace posture", robot_name, drift_max_um=float(position_error.max() * 1e6),
           ori_max_rad=float(orientation_error.max()), joint_motion_rad=moved,
           posture_error_before=before, posture_error_after=after)
    assert position_error.max() <= 0.5e-3
    # docs/validation.md §4: tip drift max 0.91 µm (arm7), 0.51 µm (Panda).
    assert position_error.max() <= DOCUMENTED_FACTOR * {"arm7": 0.91e-6, "panda": 0.51e-6}[robot_name]
    assert moved >= 0.05
    assert after < before


@pytest.mark.parametrize("robot_name", ["ur5", "arm7"])
def test_path_near_a_singularity(robot_name):
    """Out to a (near-)singular pose and back: no NaN, |τ| ≤ τ_max, tracking recovers (≤ 1 mm)."""
    robot = ROBOTS[robot_name]
    dof = len(robot.home)
    home_position, home_quaternion = robot.home_pose()
    singular_position, singular_quaternion = read_plant_pose(robot.plant, robot.near_singular)
    out = MinimumJerkPose(home_position, home_quaternion, singular_position, singular_quaternion, 2.0)
    back = MinimumJerkPose(singular_position, singular_quaternion, home_position, home_quaternion, 2.0,
                           start_time=2.5)
    parameters = dict(zip(vector_names("tau_max", dof), robot.effort_limits))
    result = run_tracking(robot, lambda t: out(t) if t < 2.5 else back(t), stop_time=6.0,
                          controller_parameters=parameters)
    assert_finite(result)
    tau = result.vector("controller.tau", dof)
    assert np.all(np.abs(tau) <= np.asarray(robot.effort_limits) * (1 + 1e-12))
    final = tracking_figures(result, start=5.5)
    position_error, _ = pose_errors(result)
    report("near-singular path", robot_name, sigma_min_min=float(result.signal("controller.sigma_min").min()),
           max_pos_err_mm=float(position_error.max() * 1e3), final_max_pos_um=final.max_position * 1e6,
           final_max_ori_rad=final.max_orientation,
           saturated_fraction=float(result.signal("controller.saturated").mean()))
    assert final.max_position <= 1e-3
    assert final.max_orientation <= 1e-2
    # docs/validation.md §4: max error on the way 1.65 mm (UR5) / 38 µm (arm7), final
    # 6e-8 µm / 5e-4 µm.
    on_the_way, final_error = {"ur5": (1.65e-3, 6e-14), "arm7": (38e-6, 5e-10)}[robot_name]
    assert position_error.max() <= DOCUMENTED_FACTOR * on_the_way
    assert final.max_position <= DOCUMENTED_FACTOR * final_error


@pytest.mark.parametrize("robot_name", ARMS)
def test_unknown_payload_keeps_errors_bounded(robot_name):
    """Plant carries 1 kg at 5 cm along the tip z axis, unknown to the controller: bounded errors."""
    robot = ROBOTS[robot_name]
    plant = {"payload_mass": 1.0, "payload_com[1]": 0.0, "payload_com[2]": 0.0, "payload_com[3]": 0.05}
    result = run_tracking(robot, periodic_path(robot, "circle"), stop_time=7.0, plant_parameters=plant)
    assert_finite(result)
    first = tracking_figures(result, start=1.0, end=3.0)
    last = tracking_figures(result, start=5.0, end=7.0)
    whole = tracking_figures(result, start=SETTLING)
    report("1 kg payload mismatch", robot_name, **figures_dict(whole))
    assert_near_documented("payload", robot_name, whole)
    assert last.max_position <= 0.02
    assert last.max_position <= 1.2 * first.max_position  # not growing from one period to the next


@pytest.mark.parametrize("robot_name", ["arm7", "panda"])
def test_communication_step_sizes(robot_name):
    """Circle with OSID at 1, 2 and 5 ms: stable (≤ 1 mm), error growth reported."""
    robot = ROBOTS[robot_name]
    growth = {}
    for step in (1e-3, 2e-3, 5e-3):
        result = osid_circle(robot, step=step)
        assert_finite(result)
        figures = tracking_figures(result, start=SETTLING)
        growth[step] = figures
        report("communication step", robot_name, step_ms=step * 1e3, **figures_dict(figures))
        if step > 1e-3:
            assert_near_documented(f"circle {step * 1e3:.0f} ms", robot_name, figures)
        else:
            assert_near_documented("circle", robot_name, figures)
        assert figures.max_position <= 1e-3
        assert figures.max_orientation <= 1e-2
    assert growth[1e-3].max_position <= MAX_POSITION


@pytest.mark.parametrize("robot_name", ["arm7"])
def test_gain_change_mid_run_takes_effect(robot_name):
    """Holding a pose against an unknown 1 kg payload, kp ×4 at t = 2 s cuts the offset by > 2×."""
    robot = ROBOTS[robot_name]
    position, quaternion = robot.home_pose()
    soft = {f"kp[{i}]": 100.0 for i in range(1, 7)}
    stiff = {f"kp[{i}]": 400.0 for i in range(1, 7)}
    result = run_tracking(robot, PoseHold(position, quaternion), stop_time=4.0, controller_parameters=soft,
                          plant_parameters={"payload_mass": 1.0},
                          changes=(ParameterChange(2.0, "controller", stiff),))
    assert_finite(result)
    before = tracking_figures(result, start=1.5, end=2.0)
    after = tracking_figures(result, start=3.5, end=4.0)
    report("gain change", robot_name, offset_before_um=before.rms_position * 1e6,
           offset_after_um=after.rms_position * 1e6, ratio=after.rms_position / before.rms_position)
    assert before.rms_position > 0
    assert after.rms_position <= 0.5 * before.rms_position
