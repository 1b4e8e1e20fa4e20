"""Issue 8, item 6: the single-task controller FMU on a whole-tree model, its task frame
chosen with `build-fmus --frame left_gripper`, co-simulated with FMPy at 1 kHz against the
plant FMU of the same tree (Baxter, all 19 joints: head pan, two 7-DOF arms, four fingers).

OSID with the dynamically consistent posture nullspace on a perfect model follows its
commanded linear error dynamics, so the left gripper tracks a circle (r 0.1 m, 0.5 Hz,
started from rest) to a few µm, and the joints the task cannot move (the right arm, the head,
the fingers) stay at the posture, which is where they start. Errors are measured from the
plant's pose outputs. Built by `tests/fmu_builds.sh baxter` (tests/run_all.sh does).
"""

from __future__ import annotations

import re

import numpy as np
from fmpy import read_model_description

from figures_table import assert_within_documented, documented
from test_cosim_scenarios import DOCUMENTED_FACTOR
from scenarios import ScenarioRobot, assert_finite, periodic_path, run_tracking
from tracking_metrics import figures_dict, report, tracking_figures

# The arms bent in front of the body, as tests/test_cosim_hierarchy.py (at s1 = 0.3 the
# shoulders hold 28 of their 50 N·m against gravity).
HOME = {"left_s1": 0.3, "left_e1": 1.6, "left_w1": 0.5, "right_s1": 0.3, "right_e1": 1.6, "right_w1": 0.5}
# The right arm's largest deviation from its start (round-off) is asserted within 10× of the
# `baxter` row of the generated table cosim-other-scenarios of docs/validation.md §4.
RIGHT_ARM_DRIFT_FACTOR = 10.0


def baxter() -> tuple[ScenarioRobot, list[str]]:
    """Baxter's single-task FMUs with HOME in the FMUs' joint order (fingers half open),
    and the joint names in that order."""
    robot = ScenarioRobot("baxter", (), (), ())
    names = {}
    for variable in read_model_description(str(robot.controller)).modelVariables:
        match = re.fullmatch(r"q\[(\d+)\]", variable.name)
        if match:
            names[int(match.group(1))] = variable.description.rsplit("joint ", 1)[1]
    order = [names[i] for i in sorted(names)]
    home = tuple(HOME.get(name, 0.01 if "finger" in name else 0.0) for name in order)
    return ScenarioRobot("baxter", home, home, (50.0,) * len(home), redundant=True), order


def test_left_gripper_tracks_a_circle_on_the_whole_tree():
    robot, joints = baxter()
    assert len(robot.home) == 19 == robot.dof
    result = run_tracking(robot, periodic_path(robot, "circle"), stop_time=3.0)
    assert_finite(result)
    figures = tracking_figures(result, start=1.0)
    report("circle", "baxter", **figures_dict(figures))
    # The row "circle, OSID, 1 ms | baxter" of docs/validation.md §4, read from the docs.
    rms_um, max_um, max_ori = (documented("circle", "baxter", name) for name in ("rms_pos_um", "max_pos_um",
                                                                                 "max_ori_rad"))
    assert figures.rms_position * 1e6 <= DOCUMENTED_FACTOR * rms_um, figures
    assert figures.max_position * 1e6 <= DOCUMENTED_FACTOR * max_um, figures
    assert figures.max_orientation <= DOCUMENTED_FACTOR * max_ori, figures
    assert result.signal("controller.status")[-1] == 0
    # The right arm is on another branch: M is block diagonal between the arms, so the
    # dynamically consistent inverse J̄ = M⁻¹JᵀΛ has no right-arm rows and the posture
    # (gravity compensated, at its target) holds the right arm exactly where it started.
    q = result.vector("plant.q", robot.dof)
    right = [i for i, name in enumerate(joints) if name.startswith("right_")]
    assert len(right) == 7
    drift = np.max(np.abs(q[:, right] - np.asarray(robot.home)[right]))
    report("circle", "baxter", right_arm_drift_rad=float(drift))
    assert_within_documented(float(drift), "circle", "baxter", "right_arm_drift_rad", factor=RIGHT_ARM_DRIFT_FACTOR)
