"""The chains the Pinocchio agreement tests cover: URDF, base and tip (None = CLI default)."""

from __future__ import annotations

import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from pinocchio_oracle import urdf_root, urdf_single_leaf
from repo_paths import GENERATED_CRATES_DIR, MODELS_DIR, REPO_ROOT, MissingDependency, example_robot_data_dir


def _robot_data(relative: str) -> Callable[[], Path]:
    return lambda: example_robot_data_dir() / relative


def _model(file_name: str) -> Callable[[], Path]:
    def locate() -> Path:
        path = MODELS_DIR / file_name
        if not path.is_file():
            raise MissingDependency(f"{path} is missing")
        return path

    return locate


def _spatial_chain(dof: int) -> Callable[[], Path]:
    """`codegen chain-urdf --dof N`, written once to target/generated-crates/chain<N>.urdf."""

    def locate() -> Path:
        path = GENERATED_CRATES_DIR / f"chain{dof}.urdf"
        result = subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "codegen", "--", "chain-urdf", "--dof", str(dof)],
            cwd=REPO_ROOT, capture_output=True, text=True,
        )
        if result.returncode != 0:
            raise MissingDependency(f"codegen chain-urdf failed:\n{result.stderr}")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(result.stdout)
        return path

    return locate


@dataclass(frozen=True)
class ChainCase:
    """One base → tip chain of one URDF, under the generated crate name `name`."""

    name: str
    locate_urdf: Callable[[], Path]
    base: str | None = None
    tip: str | None = None

    def urdf(self) -> Path:
        return self.locate_urdf()

    def resolved_base(self) -> str:
        return self.base or urdf_root(self.urdf())

    def resolved_tip(self) -> str:
        return self.tip or urdf_single_leaf(self.urdf())


CHAINS = [
    ChainCase("panda_link8", _robot_data("panda_description/urdf/panda.urdf"), "panda_link0", "panda_link8"),
    ChainCase("panda_tcp", _robot_data("panda_description/urdf/panda.urdf"), "panda_link0", "panda_hand_tcp"),
    ChainCase("ur5", _robot_data("ur_description/urdf/ur5_robot.urdf"), None, "tool0"),
    ChainCase("ur10", _robot_data("ur_description/urdf/ur10_robot.urdf"), None, "tool0"),
    ChainCase("kinova", _robot_data("kinova_description/robots/kinova.urdf"), None, "j2s6s200_end_effector"),
    ChainCase("two_link", _model("two_link.urdf")),
    ChainCase("planar_4dof", _model("planar_4dof.urdf")),
    ChainCase("arm7", _model("arm7.urdf")),
    ChainCase("chain12", _spatial_chain(12)),
]
# The oracle self-checks need no generator: every chain whose URDF is a file already.
ORACLE_CHAINS = [case for case in CHAINS if case.name != "chain12"]


def _spatial_tree(trunk: int, branches: int, per_branch: int) -> Callable[[], Path]:
    """`codegen tree-urdf`, written once to target/generated-crates/."""

    def locate() -> Path:
        path = GENERATED_CRATES_DIR / f"tree_{trunk}_{branches}x{per_branch}.urdf"
        result = subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "codegen", "--", "tree-urdf", "--trunk", str(trunk),
             "--branches", str(branches), "--per-branch", str(per_branch)],
            cwd=REPO_ROOT, capture_output=True, text=True,
        )
        if result.returncode != 0:
            raise MissingDependency(f"codegen tree-urdf failed:\n{result.stderr}")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(result.stdout)
        return path

    return locate


@dataclass(frozen=True)
class TreeCase:
    """The whole tree of one URDF (every movable joint), with task frames (links)."""

    name: str
    locate_urdf: Callable[[], Path]
    frames: tuple[str, ...]
    base: str | None = None

    def urdf(self) -> Path:
        return self.locate_urdf()

    def resolved_base(self) -> str:
        return self.base or urdf_root(self.urdf())


# Real branched robots of example-robot-data, whole trees, fixed base; frames on hands,
# feet, head. iCub: the reduced model (29 DOF) with 5 frames, as in the benchmark.
TREES = [
    TreeCase("baxter_tree", _robot_data("baxter_description/urdf/baxter.urdf"),
             ("left_gripper", "right_gripper", "head_camera_link")),
    TreeCase("icub_tree", _robot_data("icub_description/robots/icub_reduced.urdf"),
             ("l_hand_dh_frame", "r_hand_dh_frame", "l_sole", "r_sole", "imu_frame")),
    TreeCase("talos_tree", _robot_data("talos_data/robots/talos_reduced.urdf"),
             ("gripper_left_base_link", "gripper_right_base_link", "left_sole_link", "right_sole_link")),
    TreeCase("tiago_tree", _robot_data("tiago_description/robots/tiago_no_hand.urdf"),
             ("arm_tool_link", "xtion_optical_frame", "wheel_left_link")),
    # Accepted with triangle-inequality warnings (4 finger links by up to 20 %): not
    # realisable bodies, but M stays symmetric positive definite (docs/codegen.md).
    TreeCase("allegro_tree", _robot_data("allegro_hand_description/urdf/allegro_left_hand.urdf"),
             ("link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip")),
    TreeCase("spatial_tree", _spatial_tree(2, 3, 4), ("tip_1", "tip_2", "tip_3")),
]
