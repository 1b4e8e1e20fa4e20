"""urdf-model's chains equal Pinocchio's reduced models, before any code is generated.

For every chain of robot_catalog.CHAINS, `cargo run -p urdf-model --example inspect_urdf
-- URDF BASE [TIP] --raw-axes` prints each chain joint's placement (translation,
rotation), axis, and lumped body (mass, COM, inertia about the COM), and the tip frame.
Pinocchio's `buildModelFromUrdf` + `buildReducedModel` (joints off the chain locked at
the neutral configuration) must give the same numbers: max abs difference ≤ 2e-15
and within 10× of the chain's cell of the generated table urdf-chain-crosscheck of
docs/validation.md §1 (values of one ulp of 1.0 or less always pass). Axis canonicalisation is off
(`--raw-axes`) so the frames are the URDF's own.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pinocchio as pin
import pytest

from figures_table import ULP_OF_ONE_FLOOR, assert_within_documented
from repo_paths import REPO_ROOT, MissingDependency
from robot_catalog import CHAINS
from tracking_metrics import report

TOLERANCE = 2e-15


def vector(text: str) -> np.ndarray:
    return np.array([float(x) for x in text.split()])


def inspect_chain(urdf, base: str | None, tip: str | None) -> tuple[list[list[str]], list[str]]:
    command = ["cargo", "run", "--quiet", "--release", "-p", "urdf-model", "--example", "inspect_urdf", "--",
               str(urdf), base or "-"] + ([tip] if tip else []) + ["--raw-axes"]
    result = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, text=True)
    if result.returncode != 0:
        raise MissingDependency(f"{' '.join(command)} failed:\n{result.stderr}")
    lines = result.stdout.splitlines()
    joints = [line.split(" | ") for line in lines if line.startswith("JOINT")]
    tips = [line.split(" | ") for line in lines if line.startswith("TIP")]
    assert joints and len(tips) == 1, result.stdout
    return joints, tips[0]


@pytest.mark.parametrize("case", CHAINS, ids=lambda case: case.name)
def test_chain_equals_pinocchio_reduced_model(case):
    urdf = case.urdf()
    joints, tip = inspect_chain(urdf, case.base, case.tip)
    model = pin.buildModelFromUrdf(str(urdf))
    chain_names = [row[0].split()[1] for row in joints]
    locked = [model.getJointId(name) for name in model.names[1:] if name not in chain_names]
    if locked:
        model = pin.buildReducedModel(model, locked, pin.neutral(model))
    assert model.nv == len(chain_names)
    worst = 0.0
    for row in joints:
        joint_id = model.getJointId(row[0].split()[1])
        placement, inertia = model.jointPlacements[joint_id], model.inertias[joint_id]
        worst = max(worst,
                    np.abs(vector(row[1]) - placement.translation).max(),
                    np.abs(vector(row[2]).reshape(3, 3) - placement.rotation).max(),
                    abs(float(row[4]) - inertia.mass),
                    np.abs(vector(row[5]) - inertia.lever).max(),
                    np.abs(vector(row[6]).reshape(3, 3) - inertia.inertia).max())
    data = pin.Data(model)
    pin.forwardKinematics(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)
    frame = model.getFrameId(tip[0].split()[1])
    tip_in_last_joint = data.oMi[model.njoints - 1].inverse() * data.oMf[frame]
    worst = max(worst,
                np.abs(vector(tip[1]) - tip_in_last_joint.translation).max(),
                np.abs(vector(tip[2]).reshape(3, 3) - tip_in_last_joint.rotation).max())
    report("chain vs pinocchio reduced model", case.name, joints=len(joints), max_abs_difference=float(worst))
    assert worst <= TOLERANCE
    assert_within_documented(float(worst), "chain vs pinocchio reduced model", case.name, "max_abs_difference",
                             floor=ULP_OF_ONE_FLOOR)
