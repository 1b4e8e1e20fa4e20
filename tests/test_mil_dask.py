"""Campaigns on real Dask processes: a `dask scheduler` and two `dask worker` subprocesses
on 127.0.0.1, a 40-run campaign with one worker SIGKILLed mid-run (every result exactly once
and bit-identical to a one-worker local run), the CLI against that scheduler, and Ctrl-C +
--resume (nothing finished is recomputed, counted)."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from mil.campaign_file import load_campaign
from mil.execution import run_on_dask
from mil.native_loop import loaded_fmus
from mil.runs import expand_sweep, make_context, run_key
from mil_fixtures import campaign_text, write_campaign

VENV_BIN = Path(sys.executable).parent

FORTY_RUNS = campaign_text(scenario='type = "regulation"\nduration = 0.6\noffset = [0.02, 0.0, 0.0]',
                           sweep="""[[sweep.grid]]
variable = "plant.payload_mass"
values = [0.0, 0.5, 1.0, 1.5, 2.0]

[[sweep.random]]
variable = "plant.friction[2]"
distribution = "uniform"
low = 0.0
high = 2.0

[[sweep.random]]
variable = "controller.kp"
distribution = "choice"
values = [100.0, 200.0, 400.0, 800.0]

[sweep]
samples = 8
""")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def dask_cluster(tmp_path_factory):
    """A real scheduler and two single-threaded workers (no nanny: a killed worker stays dead)."""
    logs = tmp_path_factory.mktemp("dask_logs")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    processes = [subprocess.Popen([str(VENV_BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                   "--dashboard-address", ":0", "--no-show"],
                                  stdout=open(logs / "scheduler.log", "w"), stderr=subprocess.STDOUT, env=env)]
    deadline = time.monotonic() + 60
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            if time.monotonic() > deadline or processes[0].poll() is not None:
                raise RuntimeError((logs / "scheduler.log").read_text())
            time.sleep(0.2)
    for name in ("w1", "w2"):
        processes.append(subprocess.Popen([str(VENV_BIN / "dask"), "worker", address, "--nthreads", "1",
                                           "--nworkers", "1", "--no-nanny", "--name", name, "--host", "127.0.0.1",
                                           "--dashboard-address", ":0"],
                                          stdout=open(logs / f"{name}.log", "w"), stderr=subprocess.STDOUT, env=env))
    from distributed import Client

    with Client(address, timeout="30s") as client:
        client.wait_for_workers(2, timeout=60)
    yield address, processes
    for process in reversed(processes):
        if process.poll() is None:
            process.terminate()
    for process in processes:
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()


def keyed_runs(campaign, context):
    fingerprint = context.fingerprint()
    return [(i, run_key(fingerprint, values), values) for i, values in enumerate(expand_sweep(campaign))]


def test_killed_worker_loses_and_duplicates_nothing(dask_cluster, tmp_path):
    from distributed import Client

    address, processes = dask_cluster
    campaign = load_campaign(write_campaign(tmp_path, FORTY_RUNS))
    context = make_context(campaign)
    todo = keyed_runs(campaign, context)
    assert len(todo) == 40

    received: list[dict] = []
    killed: list[str] = []
    monitor = Client(address, timeout="10s")
    pids = monitor.run(os.getpid)  # worker address → pid

    def on_result(record):
        received.append(record)
        # Kill once both workers have delivered results (with runs this short, one worker can
        # finish the first four alone while the other is still loading its FMUs).
        if not killed and len(received) >= 4 and len({r["worker"] for r in received}) == 2:
            busy = [w for w, keys in monitor.processing().items() if keys]
            victim = busy[0] if busy else next(iter(pids))
            os.kill(pids[victim], signal.SIGKILL)
            killed.append(victim)
        return True

    outcome = run_on_dask(context, todo, on_result, scheduler=address)
    # Each surviving worker process extracted and loaded each FMU exactly once for all its runs.
    loaded = monitor.run(loaded_fmus)
    monitor.close()
    assert list(loaded.values()) == [sorted([f"{context.controller_sha256[:16]}_controller.fmu",
                                             f"{context.plant_sha256[:16]}_plant.fmu"])], loaded
    assert killed, "a worker was killed"
    dead = [p for p in processes[1:] if p.poll() is not None]
    assert len(dead) == 1 and dead[0].returncode == -signal.SIGKILL
    keys = [r["run_key"] for r in received]
    assert sorted(keys) == sorted(k for _, k, _ in todo), "every run exactly once"
    assert len(set(keys)) == 40 and outcome.computed == 40 and not outcome.interrupted
    workers = {r["worker"] for r in received}
    assert len(workers) == 2, f"both workers computed runs before the kill: {workers}"

    local: list[dict] = []
    run_on_dask(context, todo, lambda r: local.append(r) or True, workers=1)
    by_key = {r["run_key"]: r for r in local}
    for record in received:
        reference = by_key[record["run_key"]]
        assert record["metrics"] == reference["metrics"], "results independent of worker count and placement"
        assert record["series"] == reference["series"]
    # The sweep did something: payload raises the error.
    errors = {}
    for record in received:
        errors.setdefault(record["values"]["plant.payload_mass"], []).append(record["metrics"]["final_pos"])
    assert max(errors[2.0]) > min(errors[0.0])


def mil(*arguments, **kwargs):
    return subprocess.run([str(VENV_BIN / "mil"), *map(str, arguments)], capture_output=True, text=True,
                          timeout=300, **kwargs)


def test_cli_runs_on_an_existing_scheduler_and_reports(dask_cluster, tmp_path):
    address, processes = dask_cluster
    if sum(p.poll() is None for p in processes[1:]) == 0:
        pytest.fail("no live worker left")
    path = write_campaign(tmp_path, campaign_text())
    out = tmp_path / "out"
    done = mil("campaign", "run", path, "--scheduler", address, "--out", out)
    assert done.returncode in (0, 1), done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == summary["finished"] == 8
    assert ("PASS" if done.returncode == 0 else "FAIL") == summary["verdict"]
    runs = pq.read_table(out / "runs.parquet")
    assert runs.num_rows == 8 and len(set(runs["run_key"].to_pylist())) == 8
    assert (out / "report.html").is_file() and pq.read_table(out / "worst_series.parquet").num_rows > 0
    # A second run into the same directory must not mix results.
    again = mil("campaign", "run", path, "--scheduler", address, "--out", out)
    assert again.returncode == 2 and "--resume" in again.stderr


def test_ctrl_c_keeps_finished_runs_and_resume_recomputes_none_of_them(tmp_path):
    path = write_campaign(tmp_path, FORTY_RUNS.replace("duration = 0.6", "duration = 1.0"))
    out = tmp_path / "out"
    env = {**os.environ, "MIL_FLUSH_EVERY_RUNS": "1"}
    # Its own process group, signalled as a whole: what Ctrl-C in a terminal does (the local
    # cluster's worker processes get the SIGINT too and must leave the stopping to the client).
    # SIGINT at its default disposition, as in a terminal: a test runner started in the
    # background of a non-interactive shell (`… &`) inherits SIGINT ignored, and so would mil.
    process = subprocess.Popen([str(VENV_BIN / "mil"), "campaign", "run", str(path), "--workers", "2", "--out",
                                str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                               start_new_session=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 180
    while len(list((out / "parts").glob("part-*.parquet"))) < 3:
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "no runs finished"
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert "--resume" in stderr and "Traceback" not in stderr, stderr
    first = json.loads((out / "last_execution.json").read_text())
    assert first["interrupted"] and 3 <= first["computed"] < 40, first
    kept = pq.read_table(out / "runs.parquet")
    assert kept.num_rows == first["computed"]
    finished_keys = set(kept["run_key"].to_pylist())

    resumed = mil("campaign", "run", path, "--workers", "2", "--out", out, "--resume", env=env)
    assert resumed.returncode in (0, 1), resumed.stderr
    second = json.loads((out / "last_execution.json").read_text())
    assert second["skipped"] == len(finished_keys), second
    assert second["computed"] == 40 - len(finished_keys), second
    assert second["duplicates_dropped"] == 0
    runs = pq.read_table(out / "runs.parquet")
    assert runs.num_rows == 40 and len(set(runs["run_key"].to_pylist())) == 40
    assert finished_keys <= set(runs["run_key"].to_pylist())


def test_ctrl_c_while_a_result_is_fetched_keeps_that_result(dask_cluster, tmp_path, monkeypatch):
    """A SIGINT that lands inside Future.result (a call that waits on the client's event
    loop) is held until the result is stored and counted, then stops the campaign: the run
    is kept, and distributed's sync() never sees the KeyboardInterrupt it cannot clean up
    after."""
    import distributed

    address, _ = dask_cluster
    campaign = load_campaign(write_campaign(tmp_path, campaign_text()))
    context = make_context(campaign)
    todo = keyed_runs(campaign, context)[:4]
    fetch = distributed.Future.result

    def interrupted_fetch(self, *args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)
        return fetch(self, *args, **kwargs)

    monkeypatch.setattr(distributed.Future, "result", interrupted_fetch)
    # Python's own Ctrl-C handler, also when the test runner inherited SIGINT ignored.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    stored = []
    try:
        outcome = run_on_dask(context, todo, lambda r: stored.append(r) or True, scheduler=address)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert outcome.interrupted and outcome.computed == 1 == len(stored), outcome
    assert stored[0]["run_key"] in {key for _, key, _ in todo}


def test_runs_that_cannot_execute_are_reported_not_fatal(dask_cluster, tmp_path):
    """A worker-side failure outside the co-simulation (here: a corrupt FMU archive) leaves
    those runs unfinished and named, instead of aborting the campaign with a traceback."""
    import dataclasses

    address, _ = dask_cluster
    campaign = load_campaign(write_campaign(tmp_path, campaign_text()))
    context = make_context(campaign)
    broken = dataclasses.replace(context, controller_bytes=b"not a zip archive", controller_sha256="0" * 64)
    todo = keyed_runs(campaign, context)[:3]
    stored = []
    outcome = run_on_dask(broken, todo, lambda r: stored.append(r) or True, scheduler=address)
    assert stored == [] and outcome.computed == 0
    assert len(outcome.not_executed) == 3 and all("BadZipFile" in m for m in outcome.not_executed), outcome
