"""Benchmarks of the campaign tool (figures in docs/benchmarks.md):

1. one arm7 co-simulation at 1 kHz (circle, OSID, 5 s): native Rust loop vs the FMPy master,
   side by side in this process: wall and CPU time, × real time;
2. campaign throughput: docs/examples/arm7_payload_friction.toml (24 runs × 2 s) on a
   LocalCluster of 1 and of 2 workers.

    .venv/bin/python tests/bench_mil.py [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mil.campaign_file import load_campaign  # noqa: E402
from mil.runs import expand_sweep, make_context, simulation_for  # noqa: E402
from mil_fixtures import campaign_text, write_campaign  # noqa: E402
from repo_paths import REPO_ROOT  # noqa: E402


def load() -> str:
    return open("/proc/loadavg").read().split()[0]


def cosim_speed(repeat: int) -> None:
    with tempfile.TemporaryDirectory() as directory:
        text = campaign_text(scenario='type = "circle"\nduration = 5.0\nradius = 0.1\nfrequency = 0.5', sweep="")
        campaign = load_campaign(write_campaign(Path(directory), text))
        for backend in ("native", "fmpy"):
            context = make_context(campaign, backend)
            simulation = simulation_for(context, expand_sweep(campaign)[0], campaign.controller_fmu,
                                        campaign.plant_fmu)
            simulation.run()  # warm: extraction and loading
            best_wall = best_cpu = float("inf")
            for _ in range(repeat if backend == "native" else max(1, repeat // 3)):
                wall, cpu = time.perf_counter(), time.process_time()
                simulation.run()
                best_wall = min(best_wall, time.perf_counter() - wall)
                best_cpu = min(best_cpu, time.process_time() - cpu)
            steps = round(simulation.stop_time / simulation.step)
            print(f"{backend:6s}: 5 s at 1 kHz in {best_wall:.3f} s wall ({simulation.stop_time / best_wall:.1f}× real "
                  f"time), {best_cpu:.3f} s CPU ({simulation.stop_time / best_cpu:.1f}× real time), "
                  f"{best_wall / steps * 1e6:.1f} µs per step; load {load()}")


def throughput() -> None:
    example = REPO_ROOT / "docs" / "examples" / "arm7_payload_friction.toml"
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            started = time.perf_counter()
            done = subprocess.run([str(Path(sys.executable).parent / "mil"), "campaign", "run", str(example),
                                   "--workers", str(workers), "--out", out, "--no-report"],
                                  capture_output=True, text=True)
            wall = time.perf_counter() - started
            if done.returncode not in (0, 1):
                raise SystemExit(done.stderr)
            import pyarrow.parquet as pq

            runs = pq.read_table(Path(out) / "runs.parquet")
            compute = sum(runs["wall_time"].to_pylist())
            print(f"{workers} worker(s): {runs.num_rows} runs × 2 s simulated in {wall:.1f} s wall including "
                  f"cluster start-up ({runs.num_rows / wall:.2f} runs/s, {runs.num_rows * 2 / wall:.1f} simulated s "
                  f"per s); summed run time {compute:.1f} s; load {load()}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    arguments = parser.parse_args()
    print(f"cpus {os.cpu_count()}, load {load()}")
    cosim_speed(arguments.repeat)
    throughput()
