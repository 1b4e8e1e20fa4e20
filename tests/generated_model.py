"""Build a generated model with the `codegen` CLI and call its C ABI through ctypes.

`codegen generate URDF --base B --tip T --name N --crate DIR` writes the crate; it is
built for glibc 2.17 with `cargo zigbuild --release --target x86_64-unknown-linux-gnu.2.17`
(the build of the FMU binaries, see `build-fmus`) into target/generated and `lib<N>_model.so`
is loaded.
`--c DIR` writes the same model as C99 source (`N.h`, `N.c`), compiled here into a shared
library with the same C ABI. Every symbol is prefixed with the module name N (`N_terms`).
Matrices cross the C ABI column-major (numpy order='F').
"""

from __future__ import annotations

import ctypes
import os
import platform
import re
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


def _generate(urdf: Path, name: str, base: str | None, tip: str | None, output: list[str]) -> None:
    command = ["cargo", "run", "--quiet", "--release", "-p", "codegen", "--", "generate", str(urdf)]
    if base:
        command += ["--base", base]
    if tip:
        command += ["--tip", tip]
    _run(command + ["--name", name, "--quiet"] + output)


def generate_crate(urdf: Path, name: str, base: str | None, tip: str | None) -> Path:
    """Run `codegen generate ... --crate DIR`; returns DIR."""
    crate_dir = GENERATED_CRATES_DIR / name
    _generate(urdf, name, base, tip, ["--crate", str(crate_dir)])
    return crate_dir


def generate_c_source(urdf: Path, name: str, base: str | None, tip: str | None) -> Path:
    """Run `codegen generate ... --c DIR` (writes DIR/<name>.h and DIR/<name>.c); returns DIR."""
    c_dir = GENERATED_CRATES_DIR / f"{name}-c99"
    _generate(urdf, name, base, tip, ["--c", str(c_dir)])
    return c_dir


# gcc/clang flags the C99 source must compile cleanly with.
C99_STRICT_FLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]


def build_c_library(c_dir: Path, name: str, compiler: str, optimisation: str = "-O2") -> Path:
    """Compile the C99 source N.c (strict flags, -Werror) into a shared library; returns its path."""
    library = c_dir / f"lib{name}_{compiler}.so"
    _run([compiler, *C99_STRICT_FLAGS, optimisation, "-fPIC", "-shared", str(c_dir / f"{name}.c"),
          "-o", str(library), "-lm"])
    return library


def zig_environment() -> dict[str, str]:
    """The environment for `cargo zigbuild`: the venv's bin first on PATH, where pip put
    cargo-zigbuild and the Python that has the `ziglang` package."""
    venv_bin = str(Path(sys.executable).parent)
    return dict(os.environ, PATH=os.pathsep.join([venv_bin, os.environ.get("PATH", "")]))


def build_crate(crate_dir: Path) -> Path:
    """`cargo zigbuild --release` of a generated crate for glibc 2.17 into target/generated;
    returns the .so path (the static library lies beside it)."""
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


TERM_NAMES = ["position", "rotation", "jacobian", "jacobian_dot_qdot", "mass_matrix", "coriolis", "gravity"]


def unpack_terms(flat: np.ndarray, n: int) -> dict[str, np.ndarray]:
    """The fused `<N>_terms` output, unpacked in the layout of robot_model::Terms."""
    sizes = {"position": 3, "rotation": 9, "jacobian": 6 * n, "jacobian_dot_qdot": 6,
             "mass_matrix": n * n, "coriolis": n, "gravity": n}
    if flat.shape != (sum(sizes.values()),):
        raise GeneratedModelError(f"terms of shape {flat.shape}, expected ({sum(sizes.values())},)")
    shapes = {"rotation": (3, 3), "jacobian": (6, n), "mass_matrix": (n, n)}
    out, offset = {}, 0
    for key in TERM_NAMES:
        chunk = flat[offset : offset + sizes[key]]
        out[key] = chunk.reshape(shapes[key], order="F") if key in shapes else chunk
        offset += sizes[key]
    return out


def terms_size(n: int) -> int:
    return 3 + 9 + 6 * n + 6 + n * n + n + n


class GeneratedModel:
    """ctypes view of one generated model's C ABI (`<prefix>_*` functions of <prefix>.h),
    from the crate's shared library or from the compiled C99 source."""

    def __init__(self, library: Path, joint_names: list[str], prefix: str):
        self.library = ctypes.CDLL(str(library))
        self.prefix = prefix
        self._functions = {}
        dof = getattr(self.library, f"{prefix}_dof")
        dof.restype = ctypes.c_size_t
        dof.argtypes = []
        for function, n_args in [
            ("forward_kinematics", 3),
            ("jacobian", 2),
            ("jacobian_derivative", 3),
            ("jacobian_dot_qdot", 3),
            ("mass_matrix", 2),
            ("coriolis", 3),
            ("gravity", 2),
            ("terms", 3),
        ]:
            handle = getattr(self.library, f"{prefix}_{function}")
            handle.restype = ctypes.c_int
            handle.argtypes = [DOUBLE_P] * n_args
            self._functions[function] = handle
        self.dof = int(dof())
        if len(joint_names) != self.dof:
            raise GeneratedModelError(f"{prefix}_dof() = {self.dof} but {len(joint_names)} joint names")
        self.joint_names = joint_names

    def _call(self, function: str, *arrays: np.ndarray) -> None:
        pointers = [array.ctypes.data_as(DOUBLE_P) for array in arrays]
        status = self._functions[function](*pointers)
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
        self._call("forward_kinematics", *self._state(q), position, rotation)
        return position, rotation

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros((6, self.dof), order="F")
        self._call("jacobian", *self._state(q), out)
        return out

    def jacobian_derivative(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros((6, self.dof), order="F")
        self._call("jacobian_derivative", *self._state(q, dq), out)
        return out

    def jacobian_dot_qdot(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros(6)
        self._call("jacobian_dot_qdot", *self._state(q, dq), out)
        return out

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros((self.dof, self.dof), order="F")
        self._call("mass_matrix", *self._state(q), out)
        return out

    def coriolis(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        out = np.zeros(self.dof)
        self._call("coriolis", *self._state(q, dq), out)
        return out

    def gravity(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.dof)
        self._call("gravity", *self._state(q), out)
        return out

    def terms(self, q: np.ndarray, dq: np.ndarray) -> dict[str, np.ndarray]:
        """The fused `<prefix>_terms`, unpacked in the layout of robot_model::Terms."""
        flat = np.zeros(terms_size(self.dof))
        self._call("terms", *self._state(q, dq), flat)
        return unpack_terms(flat, self.dof)
