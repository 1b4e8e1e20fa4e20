"""Where things are: the repository, the build outputs, and example-robot-data's URDFs."""

from __future__ import annotations

import importlib.metadata
import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
MODELS_DIR = REPO_ROOT / "models"
FMU_DIR = REPO_ROOT / "build" / "fmus"
GENERATED_TARGET_DIR = REPO_ROOT / "target" / "generated"
GENERATED_CRATES_DIR = REPO_ROOT / "target" / "generated-crates"


class MissingDependency(RuntimeError):
    """A file or package the tests need is not there: a failure, never a skip."""


def example_robot_data_dir() -> Path:
    """The `robots/` directory of example-robot-data ($EXAMPLE_ROBOT_DATA_DIR or the installed package)."""
    from_env = os.environ.get("EXAMPLE_ROBOT_DATA_DIR")
    if from_env:
        path = Path(from_env)
        if not path.is_dir():
            raise MissingDependency(f"EXAMPLE_ROBOT_DATA_DIR={from_env} is not a directory")
        return path
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError as error:
        raise MissingDependency("example-robot-data is not installed (tests/requirements.txt)") from error
    for file in files:
        if str(file).endswith("panda_description/urdf/panda.urdf"):
            return Path(file.locate()).resolve().parents[2]
    raise MissingDependency("example-robot-data is installed but holds no panda.urdf")


def fmu_path(robot: str, role: str) -> Path:
    """build/fmus/<robot>/<robot>_<role>.fmu, role = 'controller' or 'plant'; must exist."""
    path = FMU_DIR / robot / f"{robot}_{role}.fmu"
    if not path.is_file():
        raise MissingDependency(f"{path} is missing: build it with tests/run_all.sh (build-fmus)")
    return path


if __name__ == "__main__":
    print(example_robot_data_dir())
