"""Benchmark: the generated Python module against Pinocchio's Python bindings, side by side.

    .venv/bin/python tests/bench_python_module.py [--robots panda_tcp ur5 arm7] [--batch 10000]

For each robot, on the same random states (q within the joint limits, q̇ ∈ [−2, 2]):
- one call: `terms(q, dq)` (M, c, g, J, J̇q̇, p, R as a dict of NumPy arrays) against the
  Pinocchio calls that give M, c + g, J and J̇q̇ from Python: `crba` + `nonLinearEffects`
  + `computeFrameJacobian` + `forwardKinematics(q, v, 0)` + `getFrameClassicalAcceleration`;
- a batch of `--batch` states: `terms_batch(Q, DQ)` (fresh output arrays) and
  `terms_batch(Q, DQ, out=previous)` (filled in place) against a Python loop of those calls;
- the same with `out=` and `threads=0` (rows split over one thread per CPU core), timed in
  wall-clock time against the Pinocchio loop timed the same way (five calls in a row).
Times are the minimum over rounds of this thread's CPU time (robust on a loaded
machine), except the threaded batch and its Pinocchio loop (wall time: the workers'
CPU time is not the calling thread's). The rounds alternate between ours and Pinocchio's, so a slow spell of the shared
machine falls on both; each ratio is the median of the rounds' ratios. Prints a Markdown table (docs/benchmarks.md) and whether the issue-13
targets hold (one call ≥ 5×, batch ≥ 100×); exit status 1 if one does not.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import timeit
import zlib
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parent))

from pinocchio_oracle import LWA, PinocchioChain  # noqa: E402
from python_module import build_module  # noqa: E402
from robot_catalog import CHAINS  # noqa: E402

SINGLE_TARGET, BATCH_TARGET = 5.0, 100.0


def best_time(function, number: int, repeat: int) -> float:
    """Minimum over `repeat` runs of the time per call of `function` (called `number` times),
    in CPU time of this thread (`time.thread_time`): on a shared, loaded machine wall time
    mostly measures how often the scheduler ran us. Every call measured here runs on the
    calling thread (the batch releases the GIL but stays on it)."""
    return min(timeit.repeat(function, number=number, repeat=repeat, timer=time.thread_time)) / number


def alternating(functions, number: int, rounds: int, timer=time.thread_time) -> list[list[float]]:
    """Time per call of each of `functions` (each called `number` times per round), the
    functions taking turns in every round: one list of per-round times per function."""
    times = [[] for _ in functions]
    for _ in range(rounds):
        for k, function in enumerate(functions):
            times[k].append(timeit.timeit(function, number=number, timer=timer) / number)
    return times


def median_ratio(slower: list[float], faster: list[float]) -> float:
    """The median over rounds of slower / faster (both timed in each round)."""
    return float(np.median([s / f for s, f in zip(slower, faster)]))


def bench_robot(case, batch: int) -> dict[str, float]:
    urdf = case.urdf()
    module = build_module(urdf, case.name, case.base, case.tip)
    oracle = PinocchioChain(urdf, case.resolved_base(), case.resolved_tip(), list(module.JOINT_NAMES))
    model, data, tip = oracle.model, oracle.data, oracle.tip_id
    rng = np.random.default_rng(zlib.crc32(("bench" + case.name).encode()))
    states = [oracle.random_state(rng) for _ in range(batch)]
    Q = np.array([q for q, _ in states])
    DQ = np.array([dq for _, dq in states])
    pin_states = [(oracle.configuration(q), oracle.velocity(dq)) for q, dq in states]
    zero = np.zeros(model.nv)

    def pinocchio_call(q_pin, v):
        pin.crba(model, data, q_pin)
        pin.nonLinearEffects(model, data, q_pin, v)
        pin.computeFrameJacobian(model, data, q_pin, tip, LWA)
        pin.forwardKinematics(model, data, q_pin, v, zero)
        pin.getFrameClassicalAcceleration(model, data, tip, LWA)

    q0, dq0 = states[0]
    qp0, v0 = pin_states[0]
    single_ours, single_pin = alternating(
        [lambda: module.terms(q0, dq0), lambda: pinocchio_call(qp0, v0)], number=5_000, rounds=21)

    def pinocchio_loop():
        for q_pin, v in pin_states:
            pinocchio_call(q_pin, v)

    def ours_loop():
        for q, dq in states:
            module.terms(q, dq)

    out = module.terms_batch(Q, DQ)
    batch_ours, batch_out, batch_pin = alternating(
        [lambda: module.terms_batch(Q, DQ), lambda: module.terms_batch(Q, DQ, out=out), pinocchio_loop],
        number=1, rounds=5)
    # Five calls in a row per round: the first call after the single-threaded Pinocchio
    # loop also pays for waking the idle second core (~1 ms on this VM, docs/benchmarks.md).
    threaded_out, threaded_pin = alternating(
        [lambda: module.terms_batch(Q, DQ, out=out, threads=0), pinocchio_loop],
        number=5, rounds=5, timer=time.perf_counter)
    loop_ours = best_time(ours_loop, number=1, repeat=3)
    return {
        "dof": module.DOF, "single_ours": min(single_ours), "single_pin": min(single_pin),
        "single_ratio": median_ratio(single_pin, single_ours),
        "batch_ours": min(batch_ours), "batch_out": min(batch_out), "batch_pin": min(batch_pin),
        "batch_ratio": median_ratio(batch_pin, batch_ours), "out_ratio": median_ratio(batch_pin, batch_out),
        "threaded_out": min(threaded_out), "threaded_ratio": median_ratio(threaded_pin, threaded_out),
        "loop_ours": loop_ours,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=["panda_tcp", "ur5", "arm7"])
    parser.add_argument("--batch", type=int, default=10_000)
    args = parser.parse_args()
    cases = {case.name: case for case in CHAINS}
    print(f"load average {os.getloadavg()[0]:.2f}; pinocchio {pin.__version__}; numpy {np.__version__}; "
          f"batch {args.batch} states")
    print("| robot | N | `terms` one call | Pinocchio one call | ratio (median of rounds) | `terms_batch` |"
          " with `out=` | Pinocchio loop | ratio | ratio with `out=` | `out=`, threads=0 (wall) |"
          " its ratio (wall) | `terms` loop |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ok = True
    for name in args.robots:
        r = bench_robot(cases[name], args.batch)
        single_ratio, batch_ratio, out_ratio = r["single_ratio"], r["batch_ratio"], r["out_ratio"]
        ok &= single_ratio >= SINGLE_TARGET and batch_ratio >= BATCH_TARGET
        print(f"| {name} | {r['dof']} | {r['single_ours'] * 1e6:.2f} µs | {r['single_pin'] * 1e6:.2f} µs | "
              f"{single_ratio:.1f}× | {r['batch_ours'] * 1e3:.2f} ms | {r['batch_out'] * 1e3:.2f} ms | "
              f"{r['batch_pin'] * 1e3:.1f} ms | {batch_ratio:.0f}× | {out_ratio:.0f}× | "
              f"{r['threaded_out'] * 1e3:.2f} ms | {r['threaded_ratio']:.0f}× | "
              f"{r['loop_ours'] * 1e3:.1f} ms |", flush=True)
    print(f"targets (one call ≥ {SINGLE_TARGET:.0f}×, batch ≥ {BATCH_TARGET:.0f}×): {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
