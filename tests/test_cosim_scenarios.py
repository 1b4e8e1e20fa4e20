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
from figures_table import documented
from tracking_metrics import figures_dict, pose_errors, report, tracking_figures

ARMS = ["arm7", "panda", "ur5"]
REDUNDANT_ARMS = ["arm7", "panda"]
# Issue 5: perfect model, OSID at 1 kHz, after a 1 s settling window.
MAX_RMS_POSITION = 50e-6
MAX_POSITION = 100e-6
MAX_ORIENTATION = 1e-3
SETTLING = 1.0


# The runs hold their figures within 2× of what the generated tables of docs/validation.md
# §4 show (tests/figures_table.py: written from the figures these tests record, and checked
# within 10× of every full run). The runs are deterministic; 2× leaves room for rounding
# changes in the generated code, and is well inside the 10× the project allows.
DOCUMENTED_FACTOR = 2.0


def assert_near_documented(scenario: str, robot_name: str, figures, **keys) -> None:
    """RMS, max position and max orientation error each ≤ 2× what docs/validation.md shows
    for the record (scenario, robot, keys)."""
    for what, measured, name in [("RMS position [µm]", figures.rms_position * 1e6, "rms_pos_um"),
                                 ("max position [µm]", figures.max_position * 1e6, "max_pos_um"),
                                 ("max orientation [rad]", figures.max_orientation, "max_ori_rad")]:
        shown = documented(scenario, robot_name, name, **keys)
        assert measured <= DOCUMENTED_FACTOR * shown, (
            f"{scenario} / {robot_name}: {what} {measured:.3g} > {DOCUMENTED_FACTOR}× the documented {shown:.3g}")


# Every documented figure the tests below are held to: (scenario, robot, field, keys).
HELD_TO_THE_DOCS = [
    *((scenario, robot, name, {}) for scenario, robots in [("circle OSID 1 ms", ARMS), ("figure-eight OSID 1 ms", ARMS),
                                                            ("internal circle generator", ["arm7"]),
                                                            ("internal figure-eight generator", ["arm7"]),
                                                            ("1 kg payload mismatch", ARMS)]
      for robot in robots for name in ("rms_pos_um", "max_pos_um", "max_ori_rad")),
    *(("communication step", robot, name, {"step_ms": step}) for robot in REDUNDANT_ARMS for step in (2.0, 5.0)
      for name in ("rms_pos_um", "max_pos_um", "max_ori_rad")),
    *(("regulation", robot, "max_pos_um", {"law": LAW_NAMES[law]}) for robot in ARMS
      for law in (LAW_CARTESIAN_PD, LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS)),
    *(("circle other law", robot, "max_pos_um", {"law": LAW_NAMES[law]}) for robot in REDUNDANT_ARMS
      for law in (LAW_CARTESIAN_PD, LAW_CARTESIAN_PD_JOINT_DAMPING, LAW_RESOLVED_ACCELERATION)),
    *(("nullspace posture", robot, "drift_max_um", {}) for robot in REDUNDANT_ARMS),
    *(("near-singular path", robot, name, {}) for robot in ("ur5", "arm7")
      for name in ("max_pos_err_mm", "final_max_pos_um")),
]


def test_every_figure_the_scenarios_are_held_to_is_in_a_generated_docs_table():
    """The figures asserted below are read from docs/validation.md §4, whose tables
    tests/figures_table.py writes from the recorded figures: each one must be there (and
    the tables must parse), so neither the docs nor the tests can drop one silently."""
    for scenario, robot, name, keys in HELD_TO_THE_DOCS:
        assert documented(scenario, robot, name, **keys) > 0, (scenario, robot, name, keys)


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
    documented_max_um = documented("regulation", robot_name, "max_pos_um", law=LAW_NAMES[law])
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
    assert_near_documented("circle OSID 1 ms", robot_name, figures)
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
    assert_near_documented("figure-eight OSID 1 ms", robot_name, figures)
    assert figures.rms_position <= MAX_RMS_POSITION
    assert figures.max_position <= MAX_POSITION
    assert figures.max_orientation <= MAX_ORIENTATION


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
    documented_max_um = documented("circle other law", robot_name, "max_pos_um", law=LAW_NAMES[law])
    assert figures.max_position * 1e6 <= DOCUMENTED_FACTOR * documented_max_um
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
    assert_near_documented("internal circle generator", robot_name, figures)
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
    assert_near_documented("internal figure-eight generator", robot_name, figures)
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
    # docs/validation.md §4: the tip drift.
    assert position_error.max() * 1e6 <= DOCUMENTED_FACTOR * documented("nullspace posture", robot_name, "drift_max_um")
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
    # docs/validation.md §4: the max error on the way and the final error.
    on_the_way_mm = documented("near-singular path", robot_name, "max_pos_err_mm")
    final_um = documented("near-singular path", robot_name, "final_max_pos_um")
    assert position_error.max() * 1e3 <= DOCUMENTED_FACTOR * on_the_way_mm
    assert final.max_position * 1e6 <= DOCUMENTED_FACTOR * final_um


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
    assert_near_documented("1 kg payload mismatch", robot_name, whole)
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
            assert_near_documented("communication step", robot_name, figures, step_ms=step * 1e3)
        else:
            assert_near_documented("circle OSID 1 ms", robot_name, figures)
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
