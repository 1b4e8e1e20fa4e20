"""The issue-5 tracking scenarios are feasible: a Python OSID on a Pinocchio plant meets them.

Guards the references and home poses the FMU scenarios use (within joint limits, far from
singularities), independent of the FMUs; also measures what a plain implementation of
the law reaches (issue 5 quotes about 5 µm).
"""

from __future__ import annotations

import numpy as np
import pytest

from pinocchio_oracle import PinocchioChain
from reference_osid import quaternion_of, simulate_reference
from repo_paths import MODELS_DIR, example_robot_data_dir
from rotations import rotation_angle_between
from scenarios import PANDA_READY, ROBOTS, periodic_path_at
from tracking_metrics import report

CHAINS = {
    "arm7": (lambda: MODELS_DIR / "arm7.urdf", "base_link", "tcp", PANDA_READY),
    "panda": (lambda: example_robot_data_dir() / "panda_description/urdf/panda.urdf", "panda_link0",
              "panda_hand_tcp", PANDA_READY),
    "ur5": (lambda: example_robot_data_dir() / "ur_description/urdf/ur5_robot.urdf", "world", "tool0",
            ROBOTS["ur5"].home),
}


@pytest.mark.parametrize("shape,tilt", [("circle", 0.0), ("figure_eight", 0.3)])
@pytest.mark.parametrize("robot_name", list(CHAINS))
def test_reference_osid_tracks_within_the_issue_thresholds(robot_name, shape, tilt):
    locate, base, tip, home = CHAINS[robot_name]
    oracle = PinocchioChain(locate(), base, tip)
    start = oracle.terms(np.asarray(home), np.zeros(len(home)))
    path = periodic_path_at(start.position, quaternion_of(start.rotation), shape, tilt)
    run = simulate_reference(oracle, path, home, duration=3.0)
    window = run["time"] >= 1.0
    position_error = np.linalg.norm(run["position"] - run["desired_position"], axis=1)[window]
    orientation_error = rotation_angle_between(run["desired_quaternion"], run["quaternion"])[window]
    torques = run["tau"]
    report(f"reference OSID {shape}", robot_name, rms_pos_um=float(np.sqrt(np.mean(position_error**2)) * 1e6),
           max_pos_um=float(position_error.max() * 1e6), max_ori_rad=float(orientation_error.max()),
           max_tau=float(np.abs(torques).max()))
    assert np.sqrt(np.mean(position_error**2)) <= 50e-6
    assert position_error.max() <= 100e-6
    assert orientation_error.max() <= 1e-3
    lower, upper = oracle.position_limits()
    assert np.all(run["q"] > lower) and np.all(run["q"] < upper)
    assert np.all(np.abs(torques) < oracle.effort_limits())
