"""Build and import the generated model's Python module (`codegen generate … --python DIR`).

`codegen generate URDF --name N --python target/generated-python-projects/N` writes the
PyO3 + maturin project; `pip install --no-build-isolation --no-deps DIR` builds it with
the venv's pinned maturin (cargo target dir target/generated-python) and installs the
module `N_model` into the running interpreter's environment, where it is imported.
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType

from repo_paths import REPO_ROOT

PROJECTS_DIR = REPO_ROOT / "target" / "generated-python-projects"
PYTHON_TARGET_DIR = REPO_ROOT / "target" / "generated-python"


class PythonModuleError(RuntimeError):
    """The generator, the build or the import of the Python module failed."""


def _run(command: list[str], env: dict[str, str] | None = None) -> None:
    result = subprocess.run(command, cwd=REPO_ROOT, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise PythonModuleError(
            f"{' '.join(command)} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}"
        )


def generate_project(urdf: Path, name: str, base: str | None, tip: str | None,
                     extra: tuple[str, ...] = ()) -> Path:
    """`codegen generate URDF … --name NAME --python DIR [EXTRA…]`; returns DIR."""
    project = PROJECTS_DIR / name
    command = ["cargo", "run", "--quiet", "--release", "-p", "codegen", "--", "generate", str(urdf)]
    if base:
        command += ["--base", base]
    if tip:
        command += ["--tip", tip]
    command += ["--name", name, "--python", str(project), "--quiet", *extra]
    _run(command)
    return project


def install_and_import(project: Path, name: str) -> ModuleType:
    """pip-install the project into this interpreter's environment and import `NAME_model`."""
    venv_bin = str(Path(sys.executable).parent)
    env = dict(os.environ, CARGO_TARGET_DIR=str(PYTHON_TARGET_DIR),
               PATH=os.pathsep.join([venv_bin, os.environ.get("PATH", "")]))
    _run([sys.executable, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps",
          "--force-reinstall", str(project)], env)
    module_name = f"{name}_model"
    if module_name in sys.modules:
        raise PythonModuleError(f"{module_name} was imported before this build: cannot reload an extension")
    importlib.invalidate_caches()
    return importlib.import_module(module_name)


def build_module(urdf: Path, name: str, base: str | None = None, tip: str | None = None,
                 extra: tuple[str, ...] = ()) -> ModuleType:
    """Generate, build, install and import the Python module of one chain (or, with no tip
    and `--frame` options in `extra`, of a whole tree)."""
    return install_and_import(generate_project(urdf, name, base, tip, extra), name)
