"""Benchmarks of the campaign tool (figures in docs/benchmarks.md):

1. one arm7 co-simulation at 1 kHz (circle, OSID, 5 s): native Rust loop vs the FMPy master,
   side by side in this process: wall and CPU time, × real time;
2. campaign throughput: docs/examples/arm7_payload_friction.toml (24 runs, each of
   --duration simulated seconds, 2 s in the file) on a LocalCluster of 1 and of 2 workers.

    .venv/bin/python tests/bench_mil.py [--repeat N] [--duration S]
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


def throughput(duration: float) -> None:
    example = REPO_ROOT / "docs" / "examples" / "arm7_payload_friction.toml"
    text = example.read_text()
    if "duration = 2.0" not in text:
        raise SystemExit(f"{example}: no `duration = 2.0` to replace")
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out, tempfile.TemporaryDirectory() as copy_dir:
            campaign = Path(copy_dir) / example.name
            # The file's FMU paths are relative to its own folder: make them absolute in the copy.
            copied = text.replace("duration = 2.0", f"duration = {duration!r}")
            copied = copied.replace('"../../build/', f'"{REPO_ROOT}/build/')
            campaign.write_text(copied)
            started = time.perf_counter()
            done = subprocess.run([str(Path(sys.executable).parent / "mil"), "campaign", "run", str(campaign),
                                   "--workers", str(workers), "--out", out, "--no-report"],
                                  capture_output=True, text=True)
            wall = time.perf_counter() - started
            if done.returncode not in (0, 1):
                raise SystemExit(done.stderr)
            import pyarrow.parquet as pq

            runs = pq.read_table(Path(out) / "runs.parquet")
            compute = sum(runs["wall_time"].to_pylist())
            print(f"{workers} worker(s): {runs.num_rows} runs × {duration:g} s simulated in {wall:.1f} s wall "
                  f"including cluster start-up ({runs.num_rows / wall:.2f} runs/s, "
                  f"{runs.num_rows * duration / wall:.1f} simulated s per s); summed run time {compute:.1f} s; "
                  f"load {load()}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per campaign run")
    arguments = parser.parse_args()
    print(f"cpus {os.cpu_count()}, load {load()}")
    cosim_speed(arguments.repeat)
    throughput(arguments.duration)
