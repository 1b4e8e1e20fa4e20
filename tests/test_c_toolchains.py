"""Every way into the generated model from outside Rust, compiled and checked in numbers.

- C: docs/examples/c/two_robots.c links arm7's and ur5's models (one static, one shared;
  and both static) into one executable; its output agrees with Pinocchio.
- C++: docs/examples/cpp/two_robots.cpp, the same through <robot>.hpp (Eigen overloads
  for arm7, std::array for ur5); the header also compiles without Eigen.
- CMake: docs/examples/cmake finds the arm7_model package (Debian's cmake), builds, runs;
  the pkg-config file builds the same program.
- Rust: docs/examples/rust/main.rs builds against the generated crate.
- C99 source (`codegen generate --c`): compiles warning-free with gcc and clang under
  -std=c99 -Wall -Wextra -pedantic -Werror; on 1,000 random states per robot (arm7, the
  Panda, UR5, 12-DOF chain) every function equals the generated Rust code's to 1e-15
  relative, and agrees with Pinocchio within the tolerances of test_pinocchio_agreement.

Pinocchio tolerance: elementwise |ours − pinocchio| ≤ 1e-10 + 1e-9·|pinocchio|.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

from generated_model import (
    C99_STRICT_FLAGS,
    TERM_NAMES,
    GeneratedModel,
    build_c_library,
    build_crate,
    generate_c_source,
    generate_crate,
    joint_names_of_crate,
    terms_size,
    unpack_terms,
)
from pinocchio_oracle import PinocchioChain
from repo_paths import GENERATED_CRATES_DIR, GENERATED_TARGET_DIR, REPO_ROOT
from robot_catalog import CHAINS
import figures_table
from figures_table import SCALED_ERROR_FLOOR
from tracking_metrics import report

RTOL, ATOL = 1e-9, 1e-10
EXAMPLES = REPO_ROOT / "docs" / "examples"
BUILD = GENERATED_CRATES_DIR / "toolchains"
# What a Rust staticlib needs from the system (as the generated CMake/pkg-config files say).
NATIVE_STATIC_LIBS = ["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl", "-lc"]
CASES = {case.name: case for case in CHAINS}
C99_ROBOTS = ["arm7", "panda_link8", "ur5", "chain12"]
C99_STATES = 1000
PINOCCHIO_STATES = 100
# Every worst scaled error against Pinocchio is recorded and asserted within this factor of
# its cell of the generated tables c-toolchains and c99-source of docs/validation.md
# (tests/figures_table.py), read from the docs themselves.
DOCUMENTED_FACTOR = 10.0
FUNCTIONS = ["forward_kinematics", "jacobian", "jacobian_derivative", "jacobian_dot_qdot",
             "mass_matrix", "coriolis", "gravity", "terms"]


def assert_within_documented(measured: float, scenario: str, robot_name: str, field: str, **keys) -> None:
    figures_table.assert_within_documented(measured, scenario, robot_name, field, factor=DOCUMENTED_FACTOR,
                                           floor=SCALED_ERROR_FLOOR, **keys)


def run(command: list[str], **kwargs) -> subprocess.CompletedProcess:
    result = subprocess.run([str(c) for c in command], capture_output=True, text=True, **kwargs)
    assert result.returncode == 0, f"{' '.join(map(str, command))} failed:\n{result.stdout}\n{result.stderr}"
    return result


class Robot:
    """A chain's generated crate (built), its joint names and its Pinocchio oracle."""

    def __init__(self, name: str):
        case = CASES[name]
        self.name = name
        self.case = case
        self.crate_dir = generate_crate(case.urdf(), name, case.base, case.tip)
        self.shared = build_crate(self.crate_dir)
        self.static = self.shared.with_suffix(".a")
        assert self.static.is_file(), f"no static library {self.static}"
        self.joint_names = joint_names_of_crate(self.crate_dir)
        self.dof = len(self.joint_names)
        self.oracle = PinocchioChain(case.urdf(), case.resolved_base(), case.resolved_tip(), self.joint_names)

    def states(self, count: int, salt: str) -> list[tuple[np.ndarray, np.ndarray]]:
        rng = np.random.default_rng(zlib.crc32(f"{self.name}/{salt}".encode()))
        return [self.oracle.random_state(rng) for _ in range(count)]

    def link_flags(self, kind: str) -> list[str]:
        if kind == "static":
            return [str(self.static)]
        return [f"-L{self.shared.parent}", f"-l{self.name}_model", f"-Wl,-rpath,{self.shared.parent}"]


_robots: dict[str, Robot] = {}


def robot(name: str) -> Robot:
    if name not in _robots:
        _robots[name] = Robot(name)
    return _robots[name]


def worst_scaled_error(ours: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(ours - reference) / (ATOL / RTOL + np.abs(reference))))


def check_terms_against_pinocchio(model: Robot, states, outputs: list[np.ndarray], label: str) -> float:
    """Asserts every fused-terms output agrees with Pinocchio; returns the worst scaled error."""
    assert len(outputs) == len(states), f"{label}: {len(outputs)} outputs for {len(states)} states"
    worst = 0.0
    for (q, dq), flat in zip(states, outputs):
        reference = model.oracle.terms(q, dq)
        for key, ours in unpack_terms(flat, model.dof).items():
            expected = getattr(reference, key)
            np.testing.assert_allclose(ours, expected, rtol=RTOL, atol=ATOL, err_msg=f"{label}: {key} at q={q}")
            worst = max(worst, worst_scaled_error(ours, expected))
    return worst


def two_robot_program(executable: Path, label: str) -> None:
    """Runs a two_robots program on random arm7 and ur5 states; checks both against Pinocchio."""
    arm7, ur5 = robot("arm7"), robot("ur5")
    arm7_states, ur5_states = arm7.states(50, label), ur5.states(50, label)
    lines = [" ".join(f"{x:.17g}" for x in np.concatenate([a[0], a[1], u[0], u[1]]))
             for a, u in zip(arm7_states, ur5_states)]
    output = run([executable], input="\n".join(lines) + "\n").stdout.splitlines()
    assert len(output) == 2 * len(lines)
    values = [np.array([float(x) for x in line.split()]) for line in output]
    worst_arm7 = check_terms_against_pinocchio(arm7, arm7_states, values[0::2], f"{label} arm7")
    worst_ur5 = check_terms_against_pinocchio(ur5, ur5_states, values[1::2], f"{label} ur5")
    report("toolchains", label, worst_scaled_error_arm7=worst_arm7, worst_scaled_error_ur5=worst_ur5,
           states=len(lines))
    assert_within_documented(worst_arm7, "toolchains", label, "worst_scaled_error_arm7")
    assert_within_documented(worst_ur5, "toolchains", label, "worst_scaled_error_ur5")


def include_flags() -> list[str]:
    return [f"-I{robot('arm7').crate_dir / 'include'}", f"-I{robot('ur5').crate_dir / 'include'}"]


@pytest.mark.parametrize("arm7_kind, ur5_kind", [("static", "shared"), ("shared", "static"), ("static", "static")])
def test_c_program_links_two_robots(arm7_kind, ur5_kind):
    BUILD.mkdir(parents=True, exist_ok=True)
    executable = BUILD / f"two_robots_c_{arm7_kind}_{ur5_kind}"
    run(["gcc", *C99_STRICT_FLAGS, "-O2", EXAMPLES / "c" / "two_robots.c", *include_flags(),
         *robot("arm7").link_flags(arm7_kind), *robot("ur5").link_flags(ur5_kind), *NATIVE_STATIC_LIBS,
         "-o", executable])
    two_robot_program(executable, f"C arm7 {arm7_kind} + ur5 {ur5_kind}")


@pytest.mark.parametrize("compiler", ["g++", "clang++"])
def test_cpp_program_links_two_robots(compiler):
    BUILD.mkdir(parents=True, exist_ok=True)
    executable = BUILD / f"two_robots_cpp_{compiler}"
    run([compiler, "-std=c++17", "-Wall", "-Wextra", "-pedantic", "-Werror", "-O2", "-I/usr/include/eigen3",
         EXAMPLES / "cpp" / "two_robots.cpp", *include_flags(),
         *robot("arm7").link_flags("shared"), *robot("ur5").link_flags("static"), *NATIVE_STATIC_LIBS,
         "-o", executable])
    two_robot_program(executable, f"C++ ({compiler}) arm7 shared + ur5 static")


@pytest.mark.parametrize("compiler", ["g++", "clang++"])
def test_cpp_header_needs_no_eigen(compiler, tmp_path):
    """Without Eigen on the include path (or with ROBOT_MODEL_NO_EIGEN) the header has no Eigen code."""
    source = tmp_path / "no_eigen.cpp"
    source.write_text(
        '#include "arm7.hpp"\n'
        "#ifdef ARM7_MODEL_EIGEN\n#error Eigen overloads without Eigen\n#endif\n"
        "static_assert(arm7::dof == 7, \"constexpr dof\");\n"
        "int main() {\n"
        "    std::array<double, arm7::dof> q{}, g{};\n"
        "    return arm7::gravity(q, g) == 0 && arm7::gravity(nullptr, g.data()) == -1 ? 0 : 1;\n"
        "}\n")
    for extra in [[], ["-I/usr/include/eigen3", "-DROBOT_MODEL_NO_EIGEN"]]:
        executable = tmp_path / "no_eigen"
        run([compiler, "-std=c++11", "-Wall", "-Wextra", "-pedantic", "-Werror", *extra, source,
             *include_flags(), *robot("arm7").link_flags("shared"), "-o", executable])
        run([executable])


def arm7_gravity_program_agrees(executable: Path, label: str) -> None:
    arm7 = robot("arm7")
    worst = 0.0
    for q, dq in arm7.states(5, label):
        output = run([executable, *[f"{x:.17g}" for x in q]]).stdout.split()
        ours = np.array([float(x) for x in output])
        expected = arm7.oracle.terms(q, dq).gravity
        np.testing.assert_allclose(ours, expected, rtol=RTOL, atol=ATOL, err_msg=label)
        worst = max(worst, worst_scaled_error(ours, expected))
    report("toolchains", label, worst_scaled_error=worst)
    assert_within_documented(worst, "toolchains", label, "worst_scaled_error")


def test_cmake_consumer_finds_the_package():
    arm7 = robot("arm7")
    build = BUILD / "cmake-consumer"
    shutil.rmtree(build, ignore_errors=True)
    run(["cmake", "-S", EXAMPLES / "cmake", "-B", build, f"-DCMAKE_PREFIX_PATH={arm7.crate_dir}",
         f"-Darm7_model_LIBRARY_DIR={arm7.shared.parent}", "-DCMAKE_BUILD_TYPE=Release"])
    run(["cmake", "--build", build])
    arm7_gravity_program_agrees(build / "gravity", "CMake consumer (arm7_model::arm7_model)")


def test_cmake_package_reports_missing_libraries(tmp_path):
    """Pointed at a directory without the libraries, find_package fails and says what to run."""
    arm7 = robot("arm7")
    result = subprocess.run(["cmake", "-S", EXAMPLES / "cmake", "-B", tmp_path / "build",
                             f"-DCMAKE_PREFIX_PATH={arm7.crate_dir}", f"-Darm7_model_LIBRARY_DIR={tmp_path}"],
                            capture_output=True, text=True)
    assert result.returncode != 0
    assert "cargo build --release" in result.stderr + result.stdout


def test_pkg_config_file_builds_the_consumer():
    arm7 = robot("arm7")
    flags = run(["pkg-config", "--cflags", "--libs", f"--define-variable=libdir={arm7.shared.parent}",
                 "arm7_model"], env=dict(os.environ, PKG_CONFIG_PATH=str(arm7.crate_dir))).stdout.split()
    executable = BUILD / "pkg_config_gravity"
    BUILD.mkdir(parents=True, exist_ok=True)
    run(["g++", "-std=c++17", "-Wall", "-Werror", EXAMPLES / "cmake" / "main.cpp", *flags,
         f"-Wl,-rpath,{arm7.shared.parent}", "-o", executable])
    arm7_gravity_program_agrees(executable, "pkg-config consumer")


def test_rust_example_builds_against_the_crate():
    arm7 = robot("arm7")
    project = BUILD / "rust-example"
    (project / "src").mkdir(parents=True, exist_ok=True)
    (project / "Cargo.toml").write_text(
        '[package]\nname = "arm7-rust-example"\nversion = "0.1.0"\nedition = "2021"\npublish = false\n\n'
        f'[dependencies]\narm7-model = {{ path = "{arm7.crate_dir}" }}\n'
        f'robot-model = {{ path = "{REPO_ROOT / "codegen" / "robot-model"}" }}\n\n[workspace]\n')
    main = project / "src" / "main.rs"
    if not main.is_file() or main.read_text() != (EXAMPLES / "rust" / "main.rs").read_text():
        shutil.copy(EXAMPLES / "rust" / "main.rs", main)
    env = dict(os.environ, CARGO_TARGET_DIR=str(GENERATED_TARGET_DIR))
    run(["cargo", "build", "--quiet", "--release", "--manifest-path", project / "Cargo.toml"], env=env)
    output = run([GENERATED_TARGET_DIR / "release" / "arm7-rust-example"]).stdout.split()
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7])
    np.testing.assert_allclose([float(x) for x in output], arm7.oracle.terms(q, np.zeros(7)).gravity,
                               rtol=RTOL, atol=ATOL)


def test_c99_program_links_two_robots_sources():
    """The C example, built from the two robots' C99 sources instead of their libraries."""
    sources = []
    for name in ["arm7", "ur5"]:
        case = CASES[name]
        sources.append(generate_c_source(case.urdf(), name, case.base, case.tip))
    executable = BUILD / "two_robots_c99"
    BUILD.mkdir(parents=True, exist_ok=True)
    run(["gcc", *C99_STRICT_FLAGS, "-O2", EXAMPLES / "c" / "two_robots.c",
         *[d / f"{n}.c" for d, n in zip(sources, ["arm7", "ur5"])], *[f"-I{d}" for d in sources],
         "-lm", "-o", executable])
    two_robot_program(executable, "C99 source arm7 + ur5")


class C99Model:
    """A robot's C99 source compiled by gcc and clang, next to its Rust-generated library."""

    def __init__(self, name: str):
        self.robot = robot(name)
        case = CASES[name]
        self.c_dir = generate_c_source(case.urdf(), name, case.base, case.tip)
        header = (self.c_dir / f"{name}.h").read_text()
        assert header == (self.robot.crate_dir / "include" / f"{name}.h").read_text(), \
            "the C99 source declares exactly the crate's C ABI"
        self.rust = GeneratedModel(self.robot.shared, self.robot.joint_names, name)
        self.compiled = {compiler: GeneratedModel(build_c_library(self.c_dir, name, compiler),
                                                  self.robot.joint_names, name)
                         for compiler in ["gcc", "clang"]}


@pytest.fixture(scope="module", params=C99_ROBOTS)
def c99(request) -> C99Model:
    return C99Model(request.param)


def outputs_of(model: GeneratedModel, function: str, q, dq) -> np.ndarray:
    n = model.dof
    if function == "forward_kinematics":
        return np.concatenate([x.ravel(order="F") for x in model.forward_kinematics(q)])
    if function == "terms":
        flat = np.zeros(terms_size(n))
        model._call("terms", *model._state(q, dq), flat)
        return flat
    takes_dq = function in ("jacobian_derivative", "jacobian_dot_qdot", "coriolis")
    value = getattr(model, function)(q, dq) if takes_dq else getattr(model, function)(q)
    return value.ravel(order="F")


def test_c99_source_equals_the_rust_code(c99):
    """Same operations in the same order: equal to 1e-15 relative on 1,000 states, every function."""
    states = c99.robot.states(C99_STATES, "c99-vs-rust")
    for compiler, model in c99.compiled.items():
        worst, identical, total = 0.0, 0, 0
        for q, dq in states:
            for function in FUNCTIONS:
                ours = outputs_of(model, function, q, dq)
                reference = outputs_of(c99.rust, function, q, dq)
                assert ours.shape == reference.shape
                difference = np.abs(ours - reference)
                assert np.all(difference <= 1e-15 * np.abs(reference)), \
                    f"{compiler} {function}: max relative {np.max(difference / np.maximum(np.abs(reference), 1e-300))}"
                worst = max(worst, float(np.max(difference / np.maximum(np.abs(reference), 1e-300))))
                identical += int(np.sum(ours == reference))
                total += ours.size
        report("C99 vs Rust", c99.robot.name, compiler=compiler, worst_relative_difference=worst,
               bit_identical_fraction=identical / total, states=len(states))
        # docs/validation.md (table c99-source) says bit for bit (x86-64: same libm, no FMA contraction).
        assert identical == total, f"{compiler}: {total - identical} of {total} outputs differ in the last bits"


def test_c99_source_agrees_with_pinocchio(c99):
    states = c99.robot.states(PINOCCHIO_STATES, "c99-vs-pinocchio")
    for compiler, model in c99.compiled.items():
        outputs = [outputs_of(model, "terms", q, dq) for q, dq in states]
        worst = check_terms_against_pinocchio(c99.robot, states, outputs, f"C99 {compiler}")
        for q, dq in states[:20]:
            np.testing.assert_allclose(model.jacobian_derivative(q, dq), c99.robot.oracle.terms(q, dq).jacobian_derivative,
                                       rtol=RTOL, atol=ATOL)
        report("C99 vs Pinocchio", c99.robot.name, compiler=compiler, worst_scaled_error=worst, states=len(states))
        assert_within_documented(worst, "C99 vs Pinocchio", c99.robot.name, "worst_scaled_error", compiler=compiler)


def test_c99_source_refuses_null_pointers(c99):
    model = c99.compiled["gcc"]
    out = np.zeros(model.dof)
    import ctypes

    assert model._functions["gravity"](None, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double))) == -1
    assert set(TERM_NAMES) <= set(model.terms(np.zeros(model.dof), np.zeros(model.dof)))
