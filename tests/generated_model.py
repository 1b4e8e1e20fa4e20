"""Build a generated model crate with the `codegen` CLI and call its C ABI through ctypes.

`codegen generate URDF --base B --tip T --name N --crate DIR` writes the crate; it is
built for glibc 2.17 with `cargo zigbuild --release --target x86_64-unknown-linux-gnu.2.17`
(the build of the FMU binaries, see `build-fmus`) into target/generated and
`lib<crate>.so` is loaded.
Matrices cross the C ABI column-major (numpy order='F').
"""

from __future__ import annotations

import ctypes
import os
import re
import platform
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np

from repo_paths import GENERATED_CRATES_DIR, GENERATED_TARGET_DIR, REPO_ROOT

DOUBLE_P = ctypes.POINTER(ctypes.c_double)
# The oldest glibc the built libraries must load on (manylinux2014), as build-fmus does.
GLIBC_FLOOR = "2.17"
TARGET_TRIPLE = f"{platform.machine()}-unknown-linux-gnu"


class GeneratedModelError(RuntimeError):
    """The generator or the build of the generated crate failed."""


def _run(command: list[str], env: dict[str, str] | None = None) -> None:
    result = subprocess.run(command, cwd=REPO_ROOT, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise GeneratedModelError(
            f"{' '.join(command)} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}"
        )


def generate_crate(urdf: Path, name: str, base: str | None, tip: str | None) -> Path:
    """Run `codegen generate ... --crate DIR`; returns DIR."""
    crate_dir = GENERATED_CRATES_DIR / name
    command = ["cargo", "run", "--quiet", "--release", "-p", "codegen", "--", "generate", str(urdf)]
    if base:
        command += ["--base", base]
    if tip:
        command += ["--tip", tip]
    command += ["--name", name, "--crate", str(crate_dir)]
    _run(command)
    return crate_dir


def zig_environment() -> dict[str, str]:
    """The environment for `cargo zigbuild`: the venv's bin first on PATH, where pip put
    cargo-zigbuild and the Python that has the `ziglang` package."""
    venv_bin = str(Path(sys.executable).parent)
    return dict(os.environ, PATH=os.pathsep.join([venv_bin, os.environ.get("PATH", "")]))


def build_crate(crate_dir: Path) -> Path:
    """`cargo zigbuild --release` of a generated crate for glibc 2.17 into target/generated;
    returns the .so path."""
    manifest = tomllib.loads((crate_dir / "Cargo.toml").read_text())
    lib_name = manifest.get("lib", {}).get("name") or manifest["package"]["name"].replace("-", "_")
    env = dict(zig_environment(), CARGO_TARGET_DIR=str(GENERATED_TARGET_DIR))
    _run(["cargo", "zigbuild", "--quiet", "--release", "--target", f"{TARGET_TRIPLE}.{GLIBC_FLOOR}",
          "--manifest-path", str(crate_dir / "Cargo.toml")], env)
    library = GENERATED_TARGET_DIR / TARGET_TRIPLE / "release" / f"lib{lib_name}.so"
    if not library.is_file():
        raise GeneratedModelError(f"build of {crate_dir} produced no {library}")
    return library


def joint_names_of_crate(crate_dir: Path) -> list[str]:
    """JOINT_NAMES as written in the generated module (the C ABI does not expose names)."""
    for source in sorted((crate_dir / "src").glob("*.rs")):
        match = re.search(r"JOINT_NAMES\s*:\s*\[&(?:'static\s+)?str;\s*\w+\]\s*=\s*\[(.*?)\]", source.read_text(), re.S)
        if match:
            return re.findall(r'"((?:[^"\\]|\\.)*)"', match.group(1))
    raise GeneratedModelError(f"no JOINT_NAMES in {crate_dir / 'src'}")


class GeneratedModel:
    """ctypes view of one generated crate's C ABI (`robot_*` functions of robot.h)."""

    def __init__(self, library: Path, joint_names: list[str]):
        self.library = ctypes.CDLL(str(library))
        self.library.robot_dof.restype = ctypes.c_size_t
        self.library.robot_dof.argtypes = []
        for function, n_args in [
            ("robot_forward_kinematics", 3),
            ("robot_jacobian", 2),
            ("robot_jacobian_derivative", 3),
            ("robot_jacobian_dot_qdot", 3),
            ("robot_mass_matrix", 2),
            ("robot_coriolis", 3),
            ("robot_gravity", 2),
            ("robot_terms", 3),
        ]:
            handle = getattr(self.library, function)
            handle.restype = ctypes.c_int
            handle.argtypes = [DOUBLE_P] * n_args
        self.dof = int(self.library.robot_dof())
        if len(joint_names) != self.dof:
            raise GeneratedModelError(f"robot_dof() = {self.dof} but {len(joint_names)} joint names")
        self.joint_names = joint_names

    def _call(self, function: str, *arrays: np.ndarray) -> None:
        pointers = [array.ctypes.data_as(DOUBLE_P) for array in arrays]
        status = getattr(self.library, function)(*pointers)
        if status != 0:
            raise GeneratedModelError(f"{function} returned {status}")

    def _state(self, q: np.ndarray, dq: np.ndarray | None = None) -> list[np.ndarray]:
        arrays = [np.ascontiguousarray(q, dtype=np.float64)]
        if dq is not None:
            arrays.append(np.ascontiguousarray(dq, dtype=np.float64))
        for array in arrays:
            if array.shape != (self.dof,):
                raise ValueError(f"state of shape {array.shape}, expected ({self.dof},)")
        return arrays

    def forward_kinematics(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        position, rotation = np.zeros(3), np.zeros((3, 3), order="F")
        self._call("robot_forward_kinematics", *self._state(q), position, rotation)
        return position, rotation

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros((6, self.dof), order="F")
        self._call("robot_jacobian", *self._state(q), out)
        return out

    def jacobian_derivative(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros((6, self.dof), order="F")
        self._call("robot_jacobian_derivative", *self._state(q, dq), out)
        return out

    def jacobian_dot_qdot(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros(6)
        self._call("robot_jacobian_dot_qdot", *self._state(q, dq), out)
        return out

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros((self.dof, self.dof), order="F")
        self._call("robot_mass_matrix", *self._state(q), out)
        return out

    def coriolis(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros(self.dof)
        self._call("robot_coriolis", *self._state(q, dq), out)
        return out

    def gravity(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.dof)
        self._call("robot_gravity", *self._state(q), out)
        return out

    def terms(self, q: np.ndarray, dq: np.ndarray) -> dict[str, np.ndarray]:
        """The fused `robot_terms`, unpacked in the layout of robot_model::Terms."""
        n = self.dof
        flat = np.zeros(3 + 9 + 6 * n + 6 + n * n + n + n)
        self._call("robot_terms", *self._state(q, dq), flat)
        sizes = {"position": 3, "rotation": 9, "jacobian": 6 * n, "jacobian_dot_qdot": 6,
                 "mass_matrix": n * n, "coriolis": n, "gravity": n}
        shapes = {"rotation": (3, 3), "jacobian": (6, n), "mass_matrix": (n, n)}
        out, offset = {}, 0
        for key, size in sizes.items():
            chunk = flat[offset : offset + size]
            out[key] = chunk.reshape(shapes[key], order="F") if key in shapes else chunk
            offset += size
        return out
