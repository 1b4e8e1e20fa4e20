"""The docs tables of measured correctness figures, written from build/validation/figures.jsonl.

Every test that measures a figure appends a record to build/validation/figures.jsonl
(`tracking_metrics.report` in pytest, `fmu_conformance::figures::record_figures` in the
Rust tests): {"scenario": …, "robot": …, <keys such as law, quantity,
step_ms>, <figure>: value, …}. The tables of TABLES below are generated from those records:
in the docs each sits between

    <!-- BEGIN GENERATED TABLE <id> … -->
    <!-- END GENERATED TABLE <id> -->

and nothing inside those markers is typed by hand.

    python tests/figures_table.py            print the tables as they would be written
    python tests/figures_table.py --write    rewrite exactly the marked tables of docs/
    python tests/figures_table.py --check    exit 1 unless every marked table is what the
                                             records would render, each figure within 10×

A figure comes from the latest record (last line) that has its keys and its field, so a
partial test run followed by `--write` updates what that run measured. `--check` is run
by tests/run_all.sh after cargo test and pytest, which start from an empty figures.jsonl, so there it
compares the docs with that run only: it fails if a documented figure is not within
TOLERANCE_FACTOR of the fresh measurement (in either direction), if a marked table names a
figure the run did not record (no stale rows), and if a marked table's text, rows or
columns differ from the rendering in anything but the figures' values. tests/test_figures_table.py
plants such tables in a temporary copy and asserts the check exits non-zero.

The tests read the figures they are held to from the same tables (`documented`), so a
figure is typed nowhere: measured, recorded, rendered, and asserted against the next run.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from repo_paths import REPO_ROOT

FIGURES_PATH = REPO_ROOT / "build" / "validation" / "figures.jsonl"
# Every documented correctness figure is within this factor of the fresh measurement.
TOLERANCE_FACTOR = 10.0
CHECK_COMMAND = "tests/figures_table.py --check"
PYTEST = ".venv/bin/python -m pytest -q"


@dataclass(frozen=True)
class Figure:
    """One measured value: `field` of the latest record whose keys equal `match`, times `scale`,
    printed with `digits` significant digits. Values whose magnitude is at most `floor` (the
    rounding level of the quantity, e.g. a few ε of a scaled error) agree with each other."""

    match: tuple[tuple[str, object], ...]
    field: str
    digits: int = 2
    scale: float = 1.0
    floor: float = 0.0

    def key(self) -> tuple:
        return (self.match, self.field)

    def describe(self) -> str:
        return ", ".join(f"{k}={v!r}" for k, v in self.match) + f": {self.field}"


def fig(scenario: str, robot: str, field: str, digits: int = 2, scale: float = 1.0, floor: float = 0.0,
        **keys) -> Figure:
    return Figure(tuple(sorted({"scenario": scenario, "robot": robot, **keys}.items())), field, digits, scale, floor)


# Rounding levels (Figure.floor): below these a figure is round-off, and 0 and 7e-16 agree.
SCALED_ERROR_FLOOR = 1e-15  # ≈ 4.5 ε of a relative error
POSITION_FLOOR_UM = 1e-6  # 1 pm
ORIENTATION_FLOOR_RAD = 1e-12
POSITION_FLOOR_M = 1e-12
# One unit in the last place of 1.0: the urdf-model vs Pinocchio chain data agree to it.
ULP_OF_ONE_FLOOR = 2.3e-16
# Baxter's right arm is decoupled from the task: its drift is pure round-off.
BRANCH_DRIFT_FLOOR_RAD = 1e-17


# A table cell: a tuple of parts, each literal text (str) or a Figure, rendered in order.
Cell = tuple


def joined(*figures: Figure, separator: str = " / ") -> tuple:
    """'a / b / c' — one cell holding one figure per robot."""
    parts: list = []
    for k, figure in enumerate(figures):
        if k:
            parts.append(separator)
        parts.append(figure)
    return tuple(parts)


def as_cell(cell) -> Cell:
    return cell if isinstance(cell, tuple) else (cell,)


@dataclass(frozen=True)
class Table:
    """A docs table: its id (the markers' name), the page, the pytest files recording its
    figures, the header and the rows (each a list of cells; a cell is text and Figures)."""

    id: str
    page: str
    producers: tuple[str, ...]
    header: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...] = field(repr=False)

    def figures(self) -> list[Figure]:
        return [part for row in self.rows for cell in map(as_cell, row) for part in cell
                if isinstance(part, Figure)]

    def command(self) -> str:
        """The command(s) recording the figures: one pytest run of the Python producers
        (paths under tests/), then each `cargo test …` producer as given."""
        python = [producer for producer in self.producers if not producer.startswith("cargo ")]
        cargo = [producer for producer in self.producers if producer.startswith("cargo ")]
        return "; ".join(([f"{PYTEST} {' '.join(python)}"] if python else []) + cargo)


# --- number format --------------------------------------------------------------------

NUMBER = r"-?(?:\d{1,3}(?: \d{3})+|\d+)(?:\.\d+)?(?:e[-+]?\d+)?|nan|-?inf"


def format_number(value: float, digits: int) -> str:
    """`digits` significant digits; fixed notation for 1e-3 ≤ |v| < 1e5 (thousands grouped
    by a space: 9 020), otherwise 1.6e-15; exactly 0 is 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"not a number: {value!r}")
    value = float(value)
    if not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if value == 0.0:
        return "0"
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    exponent = int(exponent)
    if -3 <= exponent < 5:
        decimals = max(digits - 1 - exponent, 0)
        text = f"{float(mantissa + 'e' + str(exponent)):,.{decimals}f}"
        return text.replace(",", " ")
    return f"{mantissa}e{exponent}"


def parse_number(text: str) -> float:
    return float(text.replace(" ", ""))


# --- the tables -----------------------------------------------------------------------

PINOCCHIO_QUANTITIES = (("p", "position"), ("R", "rotation"), ("J", "jacobian"), ("J̇", "jacobian_derivative"),
                        ("J̇q̇", "jacobian_dot_qdot"), ("M", "mass_matrix"), ("c", "coriolis"), ("g", "gravity"),
                        ("ID", "inverse_dynamics"), ("FD (norm-wise)", "forward_dynamics (norm-wise)"),
                        ("FD residual", "forward_dynamics residual"))
PINOCCHIO_CHAINS = (("panda_link8", 7), ("panda_tcp", 7), ("ur5", 6), ("ur10", 6), ("kinova", 6), ("two_link", 2),
                    ("planar_4dof", 4), ("arm7", 7), ("chain12", 12))

OSID = "operational-space inverse dynamics"
PD = "Cartesian PD + g"
PD_DAMPING = "Cartesian PD + g + joint damping"
RESOLVED = "resolved acceleration"
TRACKING_FIELDS = (("rms_pos_um", 3, POSITION_FLOOR_UM), ("max_pos_um", 3, POSITION_FLOOR_UM),
                   ("rms_ori_rad", 2, ORIENTATION_FLOOR_RAD), ("max_ori_rad", 2, ORIENTATION_FLOOR_RAD))


def tracking_row(label: str, robots: tuple[str, ...], scenario: str, **keys) -> tuple:
    """label | robots | RMS pos | max pos | RMS ori | max ori, one value per robot in each cell."""
    return ((label,), (" / ".join(robots),),
            *(joined(*(fig(scenario, robot, name, digits, floor=floor, **keys) for robot in robots))
              for name, digits, floor in TRACKING_FIELDS))


def tracking_rows(label: str, robots: tuple[str, ...], scenario: str, **keys) -> tuple:
    return tuple(tracking_row(label, (robot,), scenario, **keys) for robot in robots)


def nullspace_row(label: str, robot: str) -> tuple:
    s = "nullspace posture"
    return ((label,), (robot,), ("tip drift max ", fig(s, robot, "drift_max_um", floor=POSITION_FLOOR_UM), " µm, orientation ",
                                 fig(s, robot, "ori_max_rad", floor=ORIENTATION_FLOOR_RAD), " rad; joints moved ",
                                 fig(s, robot, "joint_motion_rad"), " rad; ‖q − q_null‖ ",
                                 fig(s, robot, "posture_error_before"), " → ",
                                 fig(s, robot, "posture_error_after"), " rad"))


def singular_row(label: str, robot: str) -> tuple:
    s = "near-singular path"
    return ((label,), (robot,), ("σ_min down to ", fig(s, robot, "sigma_min_min"), ", max error on the way ",
                                 fig(s, robot, "max_pos_err_mm", 3), " mm, saturated a fraction ",
                                 fig(s, robot, "saturated_fraction"), " of the time, final error ",
                                 fig(s, robot, "final_max_pos_um", floor=POSITION_FLOOR_UM), " µm"))


REFERENCE_ROBOTS = ("arm7", "panda", "ur5")
PYTHON_MODULE_TERMS = (("p", "pos"), ("R", "rot"), ("J", "J"), ("J̇q̇", "jdqd"), ("M", "M"), ("c", "c"), ("g", "g"),
                       ("ID", "inverse_dynamics"), ("FD (norm-wise)", "forward_dynamics (norm-wise)"))
PYTHON_MODULE_MODELS = (("panda_tcp", "python module vs pinocchio"), ("ur5", "python module vs pinocchio"),
                        ("arm7", "python module vs pinocchio"), ("tiago_tree", "python module vs pinocchio (tree)"))

MIL_PHYSICS = "mil payload and stiffness"
# docs/campaigns.md "Tests": one row per campaign test; the figures are those test_mil_physics.py records.
CAMPAIGN_TESTS_ROWS = (
    (('`tests/test_mil_campaign_file.py`',),
     ('26 malformed campaign files (unknown key, wrong type, NaN, negative mass, empty sweep, unknown frame'
      ' and metric, duplicate sweep variable, unreachable scheduler, missing FMU, TOML syntax, …): one '
      'message naming the key and the line, exit code 2, nothing written; the sweep expansion is seeded, '
      'deterministic and respects each distribution',)),
    (('`tests/test_mil_native.py`',),
     ('native loop = FMPy master to 1e-12 (toy closed loop; arm7 with external inputs, payload and '
      "friction; arm7 internal circle); FMU errors come back with the FMU's message",)),
    (('`tests/test_mil_dask.py`',),
     ('real `dask scheduler` + two `dask worker` processes; a 40-run campaign with one worker SIGKILLed '
      'mid-run: every result once, identical to a one-worker run, each surviving worker having loaded each '
      'FMU once; the CLI on that scheduler; Ctrl-C (exit 130) then `--resume` recomputes none of the '
      'finished runs (counted); a SIGINT delivered inside `Future.result` keeps that run',)),
    (('`tests/test_mil_scenarios.py`',),
     ('minimum-jerk ends at home + offset and settles; circle and figure-eight start at the home tip with '
      'the right extent and are tracked to < 1 mm; a CSV line is fed as given (position and velocity); a '
      "run the FMU rejects is a failed run with the FMU's message; a campaign from a URDF builds its FMUs",)),
    (("`tests/test_mil_physics.py`",),
     ("an unmodelled 1 kg payload raises the RMS error (arm7, regulation, K_P 400) from ",
      fig(MIL_PHYSICS, "arm7", "rms_pos_without_m", floor=POSITION_FLOOR_M, kp=400.0), " m to ",
      fig(MIL_PHYSICS, "arm7", "rms_pos_payload_m", 3, scale=1e3, kp=400.0), " mm; ×4 K_P cuts it to ",
      fig(MIL_PHYSICS, "arm7", "rms_pos_payload_m", 3, scale=1e3, kp=1600.0), " mm, ",
      fig(MIL_PHYSICS, "arm7", "rms_ratio", 3, kp=1600.0), " of that (about a quarter: e = Λ̂⁻¹F / K_P)")),
    (('`tests/test_mil_report.py`',),
     ('the report in headless Chromium: verdict, table, plots drawn (pixels checked in the screenshot), no '
      'console message; the console capture itself catches a `console.error`',)),
)

TOOLCHAIN_PROGRAMS = ("C arm7 static + ur5 shared", "C arm7 shared + ur5 static", "C arm7 static + ur5 static",
                      "C++ (g++) arm7 shared + ur5 static", "C++ (clang++) arm7 shared + ur5 static",
                      "C99 source arm7 + ur5")
TOOLCHAIN_GRAVITY_PROGRAMS = ("CMake consumer (arm7_model::arm7_model)", "pkg-config consumer")
C99_ROBOTS = ("arm7", "panda_link8", "ur5", "chain12")
C99_COMPILERS = ("gcc", "clang")

TREE_QUANTITIES = (("p", "position"), ("R", "rotation"), ("J", "jacobian"), ("J̇q̇", "jacobian_dot_qdot"),
                   ("p (frame 0)", "position (frame 0)"), ("J̇ (frame 0)", "jacobian_derivative (frame 0)"),
                   ("M", "mass_matrix"), ("c", "coriolis"), ("g", "gravity"), ("ID", "inverse_dynamics"),
                   ("FD (norm-wise)", "forward_dynamics (norm-wise)"))
TREE_ROBOTS = ("baxter_tree", "icub_tree", "talos_tree", "tiago_tree", "allegro_tree", "spatial_tree")

FMI_CRATE_LOOP = "fmi-crate closed loop, minimum jerk 5 cm"
COULOMB = "plant coulomb friction"
# A joint held by Coulomb friction does not move at all (0 rad); 1 prad is still "held".
HELD_JOINT_FLOOR_RAD = 1e-12
# Counts that are 0 (leaked bytes, controller errors) agree only with 0.
COUNT_FLOOR = 0.5
# Resident memory moves in pages and allocator arenas: growth below 100 kB is "flat"
# (the soak test asserts ≤ 1 MB).
RESIDENT_FLOOR_KB = 100.0

INDEPENDENT_PLANT = "controller FMU on a Pinocchio ABA plant, circle"
INDEPENDENT_TORQUE = "full OSID torque vs independent Pinocchio implementation"
LIBCOSIM_ROBOTS = ("arm7", "panda")

TABLES = (
    Table(
        "pinocchio-agreement", "validation.md", ("tests/test_pinocchio_agreement.py",),
        ("chain", "DOF", *(symbol for symbol, _ in PINOCCHIO_QUANTITIES)),
        tuple(((chain,), (str(dof),),
               *((fig("pinocchio agreement", chain, "worst_scaled_error", floor=SCALED_ERROR_FLOOR,
                      quantity=quantity),)
                 for _, quantity in PINOCCHIO_QUANTITIES))
              for chain, dof in PINOCCHIO_CHAINS)),
    Table(
        "cosim-tracking", "validation.md",
        ("tests/test_cosim_scenarios.py", "tests/test_cosim_tree_single_task.py"),
        ("scenario", "robot", "RMS pos", "max pos", "RMS ori", "max ori"),
        (*tracking_rows("circle, OSID, 1 ms", ("arm7", "panda", "ur5"), "circle OSID 1 ms"),
         *tracking_rows("circle, OSID, 1 ms", ("baxter",), "circle"),
         *tracking_rows("figure-eight ±0.3 rad yaw, OSID, 1 ms", ("arm7", "panda", "ur5"), "figure-eight OSID 1 ms"),
         *tracking_rows("circle, resolved acceleration", ("arm7", "panda"), "circle other law", law=RESOLVED),
         *tracking_rows("circle, Cartesian PD + g", ("arm7", "panda"), "circle other law", law=PD),
         *tracking_rows("circle, PD + g + joint damping", ("arm7", "panda"), "circle other law", law=PD_DAMPING),
         *tracking_rows("controller's own circle (`reference = 2`)", ("arm7",), "internal circle generator"),
         *tracking_rows("controller's own figure-eight (`reference = 3`, ±0.3 rad)", ("arm7",),
                        "internal figure-eight generator"),
         tracking_row("circle, OSID, 2 ms step", ("arm7", "panda"), "communication step", step_ms=2.0),
         tracking_row("circle, OSID, 5 ms step", ("arm7", "panda"), "communication step", step_ms=5.0),
         *tracking_rows("circle, 1 kg payload unknown to the controller", ("arm7", "panda", "ur5"),
                        "1 kg payload mismatch"),
         tracking_row("regulation, OSID, error in [3.5, 4] s", ("arm7", "panda", "ur5"), "regulation", law=OSID),
         tracking_row("regulation, Cartesian PD + g, error in [3.5, 4] s", ("arm7", "panda", "ur5"), "regulation",
                      law=PD))),
    Table(
        "cosim-other-scenarios", "validation.md",
        ("tests/test_cosim_scenarios.py", "tests/test_cosim_tree_single_task.py", "tests/test_reference_osid.py"),
        ("scenario", "robot", "figures"),
        (nullspace_row("nullspace posture change (`q_null[1]` +0.5 rad)", "arm7"),
         nullspace_row("nullspace posture change (`q_null[1]` +0.5 rad)", "panda"),
         singular_row("path to the wrist singularity and back", "ur5"),
         singular_row("path to the stretched elbow and back", "arm7"),
         (("kp 100 → 400 at t = 2 s against the payload",), ("arm7",),
          ("RMS offset ", fig("gain change", "arm7", "offset_before_um", 3, scale=1e-3), " mm → ",
           fig("gain change", "arm7", "offset_after_um", 3, scale=1e-3), " mm (ratio ",
           fig("gain change", "arm7", "ratio", 3), "; 1/4 expected from e = a/K_P)")),
         (("right arm while the left gripper tracks the circle (single-task FMU on the whole tree)",), ("baxter",),
          ("max joint drift from its start ",
           fig("circle", "baxter", "right_arm_drift_rad", floor=BRANCH_DRIFT_FLOOR_RAD),
           " rad (another branch: M block diagonal between the arms)")),
         (("Python reference OSID on a Pinocchio plant (`test_reference_osid.py`)",), (" / ".join(REFERENCE_ROBOTS),),
          ("circle RMS ", *joined(*(fig("reference OSID circle", r, "rms_pos_um", 3) for r in REFERENCE_ROBOTS)),
           " µm, figure-eight ",
           *joined(*(fig("reference OSID figure_eight", r, "rms_pos_um", 3) for r in REFERENCE_ROBOTS)),
           " µm: the FMUs reproduce a plain implementation of the law — asserted in §8 (same plant, RMS within "
           "1 %, paths within 2e-7 m)")))),
    Table(
        "plant-effects-closed-loop", "validation.md", ("tests/test_plant_effects.py",),
        ("effect", "scenario", "without", "with"),
        ((("stiction",),
          ("1 cm step under Cartesian PD + g (law 2, `gains_for`), `coulomb` = 1.5 N·m on every joint, "
           "max error over 2.5 … 3 s",),
          (fig("stiction under PD + g", "arm7", "offset_without_m", floor=POSITION_FLOOR_M), " m"),
          ("**", fig("stiction under PD + g", "arm7", "offset_with_m"), " m** (sticks short of the goal)")),
         (("velocity noise",),
          ("OSID holding home, RMS position error over 0.5 … 1.5 s, `noise_dq_std` σ on every joint",),
          (fig("velocity noise", "arm7", "rms_position_m", floor=POSITION_FLOOR_M, noise_dq_std=0.0), " m (σ = 0)"),
          (fig("velocity noise", "arm7", "rms_position_m", noise_dq_std=1e-3), " m (σ = 1e-3 rad/s), ",
           fig("velocity noise", "arm7", "rms_position_m", noise_dq_std=1e-2), " m (σ = 1e-2): ∝ σ")),
         (("output latency",),
          ("OSID holding a 2 cm step, largest stable K_P of 100 … 1e5 (×4 steps; stable = max error < 1 mm "
           "over 1.2 … 1.5 s)",),
          (fig("largest stable gain", "arm7", "largest_stable_kp", delay_steps=0), " (the top of the sweep: "
           "every gain stable)"),
          ("**", fig("largest stable gain", "arm7", "largest_stable_kp", delay_steps=5),
           "** with 5 ms delay (K_P = ", fig("largest stable gain", "arm7", "first_unstable_kp", 3, delay_steps=5),
           " oscillates: ", fig("largest stable gain", "arm7", "first_unstable_max_error_m", scale=1e3,
                                delay_steps=5), " mm)")))),
    Table(
        "python-module-agreement", "python.md", ("tests/test_python_module.py",),
        ("model", *(symbol for symbol, _ in PYTHON_MODULE_TERMS)),
        tuple(((model,), *((fig(scenario, model, "worst_scaled_error", floor=SCALED_ERROR_FLOOR, term=term),)
                           for _, term in PYTHON_MODULE_TERMS))
              for model, scenario in PYTHON_MODULE_MODELS)),
    Table(
        "c-toolchains", "validation.md", ("tests/test_c_toolchains.py",),
        ("program", "arm7", "UR5"),
        (*(((program,), (fig("toolchains", program, "worst_scaled_error_arm7", floor=SCALED_ERROR_FLOOR),),
            (fig("toolchains", program, "worst_scaled_error_ur5", floor=SCALED_ERROR_FLOOR),))
           for program in TOOLCHAIN_PROGRAMS),
         *(((f"{program}, g(q) only",), (fig("toolchains", program, "worst_scaled_error", floor=SCALED_ERROR_FLOOR),),
            ("—",))
           for program in TOOLCHAIN_GRAVITY_PROGRAMS))),
    Table(
        "c99-source", "validation.md", ("tests/test_c_toolchains.py",),
        ("robot", "C99 = Rust: fraction of outputs bit-identical (gcc / clang)",
         "C99 vs Rust: worst relative difference (gcc / clang)", "C99 vs Pinocchio: worst scaled error (gcc / clang)"),
        tuple(((robot,),
               joined(*(fig("C99 vs Rust", robot, "bit_identical_fraction", 3, compiler=c) for c in C99_COMPILERS)),
               joined(*(fig("C99 vs Rust", robot, "worst_relative_difference", floor=SCALED_ERROR_FLOOR, compiler=c)
                        for c in C99_COMPILERS)),
               joined(*(fig("C99 vs Pinocchio", robot, "worst_scaled_error", floor=SCALED_ERROR_FLOOR, compiler=c)
                        for c in C99_COMPILERS)))
              for robot in C99_ROBOTS)),
    Table(
        "pinocchio-tree-agreement", "codegen.md", ("tests/test_pinocchio_tree_agreement.py",),
        ("tree", *(symbol for symbol, _ in TREE_QUANTITIES)),
        tuple(((tree,), *((fig("pinocchio tree agreement", tree, "worst_scaled_error", floor=SCALED_ERROR_FLOOR,
                              quantity=quantity),)
                          for _, quantity in TREE_QUANTITIES))
              for tree in TREE_ROBOTS)),
    Table(
        "independent-plant", "validation.md", ("tests/test_independent_plant.py",),
        ("robot", "circle RMS / max, FMU on a Pinocchio plant (µm)", "same loop, plain Python law: RMS (µm)",
         "tip paths apart (m)", "full OSID torque vs independent implementation (relative)"),
        tuple(((robot,),
               (fig(INDEPENDENT_PLANT, robot, "rms_pos_um", 3), " / ", fig(INDEPENDENT_PLANT, robot, "max_pos_um", 3)),
               (fig(INDEPENDENT_PLANT, robot, "plain_law_rms_pos_um", 3),),
               (fig(INDEPENDENT_PLANT, robot, "max_path_difference_m", floor=POSITION_FLOOR_M),),
               (fig(INDEPENDENT_TORQUE, robot, "worst_relative", floor=SCALED_ERROR_FLOOR),))
              for robot in ("arm7", "ur5"))),
    Table(
        "libcosim", "validation.md", ("tests/test_libcosim.py",),
        ("robot", "libcosim vs FMPy (same Jacobi scheme): worst relative, every output", "τ", "q",
         "Gauss–Seidel vs libcosim: q difference (relative)", "RMS position error over [0.5, 1] s: libcosim / "
         "Gauss–Seidel (mm)"),
        tuple(((robot,),
               (fig("libcosim vs fmpy", robot, "worst_all outputs", floor=SCALED_ERROR_FLOOR),),
               (fig("libcosim vs fmpy", robot, "worst_tau", floor=SCALED_ERROR_FLOOR),),
               (fig("libcosim vs fmpy", robot, "worst_q", floor=SCALED_ERROR_FLOOR),),
               (fig("libcosim vs gauss-seidel", robot, "q_difference"),),
               (fig("libcosim vs gauss-seidel", robot, "rms_err_pos_libcosim", 3, scale=1e3), " / ",
                fig("libcosim vs gauss-seidel", robot, "rms_err_pos_gauss_seidel", 3, scale=1e3)))
              for robot in LIBCOSIM_ROBOTS)),
    Table(
        "fmu-interop", "validation.md", ("tests/test_fmu_interop.py",),
        ("check (FMPy)", "arm7", "panda"),
        (*(((f"plant alone (`simulate_fmu`, τ = 0, {label}) vs Pinocchio RK4: max abs Δq at 0.2 s (rad)",),
            *((fig("plant alone vs pinocchio rk4", robot, "max_q_difference_rad", floor=1e-15, variant=variant),
               " (fell ", fig("plant alone vs pinocchio rk4", robot, "fall_rad", 3, variant=variant), " rad)")
              for robot in ("arm7", "panda")))
           for variant, label in (("bare", "bare"), ("payload", "1 kg payload"), ("friction", "viscous friction"))),
         (("controller alone (`simulate_fmu`) at home at rest: max abs(τ − g) (N·m)",),
          *((fig("controller alone holds gravity", robot, "max_tau_minus_g_nm", floor=1e-15),)
            for robot in ("arm7", "panda"))),
         (("FMPy SSP master, minimum-jerk move: final position error (µm)",),
          (fig("ssp minimum-jerk", "arm7", "final_error_m", scale=1e6, floor=POSITION_FLOOR_M), " after ",
           fig("ssp minimum-jerk", "arm7", "move_m", 3, scale=1e3), " mm"), ("—",)))),
    Table(
        "urdf-chain-crosscheck", "validation.md", ("tests/test_urdf_chain_crosscheck.py",),
        ("chain", "joints", "max abs difference (placements, axes, masses, COMs, inertias, tip frame)"),
        tuple(((chain,), (str(dof),),
               (fig("chain vs pinocchio reduced model", chain, "max_abs_difference", floor=ULP_OF_ONE_FLOOR),))
              for chain, dof in PINOCCHIO_CHAINS)),
    Table(
        "plant-effects-open-loop", "validation.md", ("tests/test_plant_effects.py",),
        ("effect", "FMU vs Pinocchio: max abs Δq (rad)", "the effect itself: change of q (rad)"),
        ((("armature, 0.5 s from q̇₀ ≠ 0",),
          (fig("armature free motion vs pinocchio", "arm7", "max_q_difference_rad", floor=1e-15),),
          (fig("armature free motion vs pinocchio", "arm7", "effect_rad"),)),
         (("mass/inertia scaling, free fall 0.2 s",),
          (fig("scaled bodies free fall vs pinocchio", "arm7", "max_q_difference_rad", floor=1e-15),),
          (fig("scaled bodies free fall vs pinocchio", "arm7", "effect_rad"),)))),
    Table(
        "mil-native", "validation.md", ("tests/test_mil_native.py",),
        ("run", "native loop vs FMPy master: worst relative difference over every signal and step"),
        tuple(((run,),
               (fig("native loop vs fmpy", run, "worst_relative_difference", floor=SCALED_ERROR_FLOOR),))
              for run in ("toy closed loop", "arm7 regulation, external inputs, payload, friction",
                          "arm7 internal circle"))),
    Table("campaign-tests", "campaigns.md", ("tests/test_mil_physics.py",), ("test", "what it shows"),
          CAMPAIGN_TESTS_ROWS),
    Table(
        "fmu-interop-rust", "validation.md", ("cargo test --release -p fmu-interop-tests",),
        ("check (crates.io `fmi` 0.8 importer)", "arm7"),
        ((("closed loop through the `fmi` crate's API (minimum-jerk 5 cm in 1 s, 2 s at 1 ms): the "
           "controller's final `err_pos`",), (fig(FMI_CRATE_LOOP, "arm7", "final_err_pos_m", floor=POSITION_FLOOR_M),
                                             " m")),
         (("the same run: the plant's tip from the target",),
          (fig(FMI_CRATE_LOOP, "arm7", "final_plant_error_m", floor=POSITION_FLOOR_M), " m")))),
    Table(
        "plant-effects-rust", "validation.md", ("cargo test --release -p fmu-plant --test real_robot",),
        ("effect", "check", "measured"),
        ((("numeric model",),
          ("CRBA/RNEA on the exported bodies at scale 1 vs the generated M, c + g (20 random states, with and "
           "without a 1.3 kg payload): max relative difference",),
          (fig("plant numeric model vs generated", "arm7", "worst_relative_difference", floor=SCALED_ERROR_FLOOR),)),
         (("Coulomb, below the level",),
          ("joint 4 at `coulomb` = 2 N·m under exact gravity compensation plus 0.9 × 2 N·m for 1 s: largest joint motion",),
          (fig(COULOMB, "arm7", "held_max_dq_rad", floor=HELD_JOINT_FLOOR_RAD), " rad (without friction it moves ",
           fig(COULOMB, "arm7", "free_dq_rad"), " rad)")),
         (("Coulomb, above the level",),
          ("1.5 × 2 N·m: Δq(20 ms) against ½ (M⁻¹)₄₄ · 1 N·m · t²",),
          (fig(COULOMB, "arm7", "slide_dq_rad", 4), " rad, relative error ",
           fig(COULOMB, "arm7", "slide_relative_error"))),
         (("sensor noise",),
          ("10⁴ steps at `noise_q_std` = 1e-3 rad, `noise_dq_std` = 2e-2 rad/s: worst relative error of a "
           "joint's sample standard deviation",),
          (fig("plant sensor noise", "arm7", "worst_std_relative_error"),)),
         (("hard stops",),
          ("from 0.01 rad below its upper limit, joint 1 pushed with 20 N·m into it (k = 1e4 N·m/rad, d = 50): past the "
           "limit after 1 s",),
          (fig("plant hard stop", "arm7", "past_limit_rad"), " rad (τ/k = 2e-3 plus the other joints' reaction; "
           "without stops ", fig("plant hard stop", "arm7", "past_limit_without_rad", 3), " rad)")))),
    Table(
        "fmi-fuzz-soak", "validation.md",
        ("cargo test --release -p fmu-controller --test fmi_fuzz", "cargo test --release -p fmu-controller --test soak"),
        ("run", "measured"),
        ((("fuzz: seeded random calls of all 34 functions against the state-machine model",),
          (fig("fmi fuzz", "arm7", "calls", 3, scale=1e-3), " thousand calls, ", fig("fmi fuzz", "arm7", "ok", 5), " Ok, ",
           fig("fmi fuzz", "arm7", "successful_steps", 4), " successful steps, ",
           fig("fmi fuzz", "arm7", "controller_errors", floor=COUNT_FLOOR), " controller errors; after freeing "
           "everything ", fig("fmi fuzz", "arm7", "leaked_bytes", floor=COUNT_FLOOR), " bytes leaked")),
         (("soak: one instance, set q, set q̇ → `fmi2DoStep` → get τ",),
          (fig("fmi soak", "arm7", "steps", scale=1e-6), " million steps: resident memory grew by ",
           fig("fmi soak", "arm7", "resident_growth_kb", floor=RESIDENT_FLOOR_KB), " kB after the warm-up, live heap by ",
           fig("fmi soak", "arm7", "live_heap_growth_bytes", floor=COUNT_FLOOR), " bytes; largest τ component ",
           fig("fmi soak", "arm7", "max_abs_tau_nm"), " N·m")))),
)
TABLES_BY_ID = {table.id: table for table in TABLES}


# --- records --------------------------------------------------------------------------

def read_records(path: Path) -> list[dict]:
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: run the tests that record the figures first")
    records = []
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if line.strip():
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as error:
                raise ValueError(f"{path}:{number}: not a JSON record ({error})") from error
    return records


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return float(a) == float(b)
    return a == b


def measured_values(records: list[dict], figures: list[Figure]) -> dict[tuple, float]:
    """Figure key → value (in the record's unit) of the latest record with the figure's keys and
    field; figures no record has are left out."""
    values = {}
    for figure in figures:
        for record in reversed(records):
            if figure.field in record and all(_same(record.get(k), v) for k, v in figure.match):
                values[figure.key()] = float(record[figure.field])
                break
    return values


# --- rendering and parsing ------------------------------------------------------------

def begin_marker(table: Table) -> str:
    return (f"<!-- BEGIN GENERATED TABLE {table.id}: written by tests/figures_table.py --write from "
            f"build/validation/figures.jsonl; do not edit by hand -->")


def end_marker(table: Table) -> str:
    return f"<!-- END GENERATED TABLE {table.id} -->"


def caption(table: Table) -> str:
    return (f"*Generated from the figures recorded by `{table.command()}` "
            f"(`python tests/figures_table.py --write`); `{CHECK_COMMAND}` in tests/run_all.sh fails the run "
            f"unless every figure is within {TOLERANCE_FACTOR:g}× of that run's measurement.*")


def render_cell(cell: Cell, values: dict[tuple, float]) -> str:
    text = "".join(part if isinstance(part, str) else format_number(values[part.key()] * part.scale, part.digits)
                   for part in cell)
    if "|" in text or "\n" in text:
        raise ValueError(f"a generated cell may not hold '|' or a line break: {text!r}")
    return text


def markdown_row(cells: list[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def render_block(table: Table, values: dict[tuple, float]) -> list[str]:
    """The lines between the markers (markers included)."""
    missing = [figure.describe() for figure in table.figures() if figure.key() not in values]
    if missing:
        raise MissingFigures(table, missing)
    lines = [begin_marker(table), markdown_row(list(table.header)), "|" + "---|" * len(table.header)]
    lines += [markdown_row([render_cell(cell, values) for cell in map(as_cell, row)]) for row in table.rows]
    lines += ["", caption(table), end_marker(table)]
    return lines


class MissingFigures(Exception):
    def __init__(self, table: Table, missing: list[str]):
        self.table, self.missing = table, missing
        super().__init__(f"table {table.id}: {len(missing)} figure(s) not recorded in figures.jsonl "
                         f"(run `{table.command()}`), e.g. {missing[0]}")


def cell_pattern(cell: Cell) -> re.Pattern:
    return re.compile("".join(re.escape(part) if isinstance(part, str) else f"({NUMBER})" for part in cell))


def split_row(line: str) -> list[str]:
    line = line.strip()
    if not (line.startswith("|") and line.endswith("|")):
        raise ValueError(f"not a table row: {line!r}")
    return [cell.strip() for cell in line[1:-1].split("|")]


MARKER = re.compile(r"<!-- (BEGIN|END) GENERATED TABLE ([\w-]+)")


def find_blocks(text: str, page: str) -> dict[str, tuple[int, int]]:
    """Table id → (index of the BEGIN line, index of the END line) in text.splitlines()."""
    blocks, open_id, start = {}, None, 0
    for index, line in enumerate(text.splitlines()):
        match = MARKER.match(line.strip())
        if not match:
            continue
        kind, table_id = match.groups()
        if table_id not in TABLES_BY_ID:
            raise ValueError(f"{page}:{index + 1}: unknown generated table {table_id!r} (not in figures_table.TABLES)")
        if kind == "BEGIN":
            if open_id is not None:
                raise ValueError(f"{page}:{index + 1}: table {table_id} begins inside table {open_id}")
            if table_id in blocks:
                raise ValueError(f"{page}:{index + 1}: table {table_id} appears twice")
            open_id, start = table_id, index
        else:
            if open_id != table_id:
                raise ValueError(f"{page}:{index + 1}: END of {table_id} without its BEGIN")
            blocks[table_id], open_id = (start, index), None
    if open_id is not None:
        raise ValueError(f"{page}: table {open_id} has no END marker")
    return blocks


def parse_block(table: Table, lines: list[str], page: str) -> dict[tuple, float]:
    """Figure key → documented value of a marked block; ValueError naming the first line that
    is not what the table's rendering would be (apart from the figures' values)."""
    if lines[0] != begin_marker(table):
        raise ValueError(f"{page}: table {table.id}: the BEGIN marker is not {begin_marker(table)!r}")
    expected_header = [markdown_row(list(table.header)), "|" + "---|" * len(table.header)]
    if lines[1:3] != expected_header:
        raise ValueError(f"{page}: table {table.id}: the header is not {expected_header[0]!r}")
    body = lines[3:3 + len(table.rows)]
    rest = lines[3 + len(table.rows):]
    if len(body) < len(table.rows) or not all(line.startswith("|") for line in body):
        raise ValueError(f"{page}: table {table.id}: {len([l for l in body if l.startswith('|')])} rows, "
                         f"the table has {len(table.rows)}")
    if rest[:2] != ["", caption(table)] or rest[2:] != [end_marker(table)]:
        extra = [line for line in rest if line.startswith("|")]
        what = f"a row the table does not have: {extra[0]!r}" if extra else "the text after the rows differs"
        raise ValueError(f"{page}: table {table.id}: {what}")
    values = {}
    for number, (line, row) in enumerate(zip(body, table.rows), 1):
        cells = split_row(line)
        row = [as_cell(cell) for cell in row]
        if len(cells) != len(row):
            raise ValueError(f"{page}: table {table.id}, row {number}: {len(cells)} cells, expected {len(row)}")
        for text, cell in zip(cells, row):
            match = cell_pattern(cell).fullmatch(text)
            if match is None:
                expected = "".join(p if isinstance(p, str) else "<figure>" for p in cell)
                raise ValueError(f"{page}: table {table.id}, row {number}: {text!r} is not of the form {expected!r}")
            for figure, number_text in zip((p for p in cell if isinstance(p, Figure)), match.groups()):
                values[figure.key()] = parse_number(number_text) / figure.scale
    return values


def documented_values(docs_dir: Path) -> dict[tuple, float]:
    """Figure key → the value (in the record's unit) the marked tables of docs_dir show."""
    values = {}
    for page in sorted({table.page for table in TABLES}):
        text = (docs_dir / page).read_text()
        lines = text.splitlines()
        for table_id, (start, end) in find_blocks(text, page).items():
            values.update(parse_block(TABLES_BY_ID[table_id], lines[start:end + 1], page))
    return values


@lru_cache(maxsize=None)
def _documented_in_repo() -> dict[tuple, float]:
    return documented_values(REPO_ROOT / "docs")


def documented(scenario: str, robot: str, field: str, **keys) -> float:
    """The value docs/ shows for a figure (its generated table), in the record's unit, for the
    tests to assert against."""
    figure = fig(scenario, robot, field, **keys)
    values = _documented_in_repo()
    if figure.key() not in values:
        raise KeyError(f"no generated docs table shows {figure.describe()} (tests/figures_table.py TABLES)")
    return values[figure.key()]


def assert_within_documented(measured: float, scenario: str, robot: str, field: str, *,
                             factor: float = TOLERANCE_FACTOR, floor: float = 0.0, **keys) -> None:
    """Asserts measured ≤ factor × the value docs/ shows for the figure (values at most `floor`,
    round-off, always pass): a test's hold on its own documented figure."""
    shown = documented(scenario, robot, field, **keys)
    assert measured <= max(factor * shown, floor), (
        f"{scenario} / {robot}: {field} {measured:.3g} is more than {factor:g}× the documented {shown:.3g}")


# --- check and write ------------------------------------------------------------------

def within_tolerance(documented_value: float, measured: float, floor: float = 0.0) -> bool:
    """Equal, both at most `floor` in magnitude, or of one sign and within TOLERANCE_FACTOR of
    each other."""
    if documented_value == measured or (abs(documented_value) <= floor and abs(measured) <= floor):
        return True
    if not (math.isfinite(documented_value) and math.isfinite(measured)):
        return False
    if documented_value == 0.0 or measured == 0.0 or (documented_value > 0) != (measured > 0):
        return False
    ratio = documented_value / measured
    return 1.0 / TOLERANCE_FACTOR <= ratio <= TOLERANCE_FACTOR


def check(docs_dir: Path, records: list[dict]) -> list[str]:
    """Every problem of the marked tables against the records (empty: the docs hold)."""
    problems = []
    for page in sorted({table.page for table in TABLES}):
        text = (docs_dir / page).read_text()
        lines = text.splitlines()
        try:
            blocks = find_blocks(text, page)
        except ValueError as error:
            problems.append(str(error))
            continue
        for table in (t for t in TABLES if t.page == page):
            if table.id not in blocks:
                problems.append(f"{page}: table {table.id} has no BEGIN/END GENERATED TABLE markers")
                continue
            start, end = blocks[table.id]
            try:
                shown = parse_block(table, lines[start:end + 1], page)
            except ValueError as error:
                problems.append(str(error))
                continue
            fresh = measured_values(records, table.figures())
            for figure in table.figures():
                where = f"{page}: table {table.id}: {figure.describe()}"
                if figure.key() not in fresh:
                    problems.append(f"{where}: shown as {shown[figure.key()]:g} but not recorded by this run "
                                    f"(`{table.command()}`)")
                elif not within_tolerance(shown[figure.key()], fresh[figure.key()], figure.floor):
                    problems.append(f"{where}: documented {shown[figure.key()]:.3g}, measured "
                                    f"{fresh[figure.key()]:.3g} (not within {TOLERANCE_FACTOR:g}×)")
    return problems


def write(docs_dir: Path, records: list[dict]) -> list[str]:
    """Rewrites every marked table whose figures are all recorded; returns the problems
    (tables left as they were)."""
    problems = []
    for page in sorted({table.page for table in TABLES}):
        path = docs_dir / page
        text = path.read_text()
        lines = text.splitlines()
        blocks = find_blocks(text, page)
        for table in sorted((t for t in TABLES if t.page == page), key=lambda t: -blocks.get(t.id, (-1, 0))[0]):
            if table.id not in blocks:
                problems.append(f"{page}: table {table.id} has no BEGIN/END GENERATED TABLE markers; "
                                f"add them where the table goes")
                continue
            try:
                block = render_block(table, measured_values(records, table.figures()))
            except MissingFigures as error:
                problems.append(f"{page}: {error} — left as it was")
                continue
            start, end = blocks[table.id]
            lines[start:end + 1] = block
        new_text = "\n".join(lines) + ("\n" if text.endswith("\n") else "")
        if new_text != text:
            path.write_text(new_text)
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true", help="rewrite the marked tables of the docs")
    mode.add_argument("--check", action="store_true", help="fail unless the marked tables hold for the records")
    parser.add_argument("--figures", type=Path, default=FIGURES_PATH, help="the records (figures.jsonl)")
    parser.add_argument("--docs", type=Path, default=REPO_ROOT / "docs", help="the docs directory")
    args = parser.parse_args(argv)
    try:
        records = read_records(args.figures)
    except (FileNotFoundError, ValueError) as error:
        print(error, file=sys.stderr)
        return 1
    if args.check:
        problems = check(args.docs, records)
        for problem in problems:
            print(f"figures check: {problem}", file=sys.stderr)
        count = sum(len(table.figures()) for table in TABLES)
        if not problems:
            print(f"figures check: {len(TABLES)} generated tables, {count} figures, each within "
                  f"{TOLERANCE_FACTOR:g}× of {args.figures}")
        return 1 if problems else 0
    if args.write:
        problems = write(args.docs, records)
        for problem in problems:
            print(problem, file=sys.stderr)
        return 1 if problems else 0
    status = 0
    for table in TABLES:
        try:
            print("\n".join(render_block(table, measured_values(records, table.figures()))) + "\n")
        except MissingFigures as error:
            print(error, file=sys.stderr)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
