"""Build and import the generated model's Python module (`codegen generate … --python DIR`).

`codegen generate URDF --name N --python target/generated-python-projects/N` writes the
PyO3 + maturin project; the venv's pinned maturin builds its manylinux2014 wheel with zig
(`maturin build --release --zig --compatibility manylinux2014`, cargo target dir
target/generated-python; the ziglang package of tests/requirements.txt), and pip installs
the wheel into the running interpreter's environment, where `N_model` is imported.
"""

from __future__ import annotations

import importlib
import os
import shutil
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


def _build_env() -> dict[str, str]:
    venv_bin = str(Path(sys.executable).parent)
    return dict(os.environ, CARGO_TARGET_DIR=str(PYTHON_TARGET_DIR),
                PATH=os.pathsep.join([venv_bin, os.environ.get("PATH", "")]))


def build_wheel(project: Path, name: str) -> Path:
    """The project's portable wheel: `maturin build --release --zig --compatibility
    manylinux2014` (linked by zig against glibc 2.17, as the FMUs; maturin refuses a
    binary that needs a newer symbol); returns the .whl path."""
    wheels = PYTHON_TARGET_DIR / "wheels" / name
    shutil.rmtree(wheels, ignore_errors=True)
    maturin = Path(sys.executable).parent / "maturin"
    _run([str(maturin), "build", "--release", "--zig", "--compatibility", "manylinux2014",
          "-m", str(project / "Cargo.toml"), "-o", str(wheels)], _build_env())
    built = sorted(wheels.glob("*.whl"))
    if len(built) != 1:
        raise PythonModuleError(f"expected one wheel in {wheels}, found {[w.name for w in built]}")
    return built[0]


def install_and_import(project: Path, name: str) -> ModuleType:
    """Build the project's manylinux2014 wheel, pip-install it into this interpreter's
    environment and import `NAME_model`."""
    wheel = build_wheel(project, name)
    _run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--force-reinstall", str(wheel)],
         _build_env())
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
