"""Running a campaign on Dask distributed: a LocalCluster (one single-threaded worker
process per core by default) or an existing scheduler.

Each run is one task keyed by its run key, so the scheduler never holds two copies of the
same run; the run context (FMU bytes, fixed parameters) is scattered to every worker once
and each worker loads the FMUs once. When a worker dies, the scheduler reschedules the
tasks it held on the remaining workers (up to distributed.scheduler.allowed-failures
times); results are stored as they arrive, keyed, so none is lost or kept twice.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable, Iterator

from mil.runs import RunContext, execute_run


class SchedulerUnreachable(RuntimeError):
    pass


@contextlib.contextmanager
def sigint_deferred() -> Iterator[None]:
    """Hold a Ctrl-C (SIGINT) back until the block is done, then raise it as
    KeyboardInterrupt: storing a result and counting it happen together or not at all, so
    the execution summary always counts exactly the runs that were stored."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set (and only run) in the main thread
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, _frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received and previous is not signal.SIG_IGN:
        raise KeyboardInterrupt


def check_reachable(address: str, timeout: float = 3.0) -> None:
    """Open (and close) a TCP connection to tcp://HOST:PORT."""
    host, port = address.split("://", 1)[1].rsplit(":", 1)
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except OSError as error:
        raise SchedulerUnreachable(f"cannot reach the Dask scheduler at {address}: {error}") from None


class Progress:
    """A one-line progress bar with ETA on stderr (a line every 10 % when not a terminal)."""

    def __init__(self, total: int, already: int, stream=sys.stderr):
        self.total, self.done, self.already = total, already, already
        self.started = time.monotonic()
        self.stream = stream
        self.tty = stream.isatty()
        self.last_decile = -1

    def update(self, done: int, passed: int) -> None:
        self.done = done
        elapsed = time.monotonic() - self.started
        new = done - self.already
        rate = new / elapsed if elapsed > 0 else 0.0
        remaining = (self.total - done) / rate if rate > 0 else float("inf")
        eta = "--:--" if remaining == float("inf") else time.strftime("%H:%M:%S", time.gmtime(remaining))
        fraction = done / self.total if self.total else 1.0
        width = 30
        bar = "#" * int(fraction * width) + "-" * (width - int(fraction * width))
        line = (f"[{bar}] {done}/{self.total} runs {fraction:4.0%}  {passed} of the new passed  "
                f"{rate:5.1f} runs/s  ETA {eta}")
        if self.tty:
            self.stream.write("\r" + line)
            self.stream.flush()
        elif int(fraction * 10) != self.last_decile:
            self.last_decile = int(fraction * 10)
            self.stream.write(line + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


@dataclass
class ExecutionOutcome:
    computed: int
    interrupted: bool
    duplicates_dropped: int
    not_executed: list[str]


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def run_on_dask(context: RunContext, todo: list[tuple[int, str, dict[str, Any]]],
                on_result: Callable[[dict[str, Any]], bool], *, workers: int | None = None,
                scheduler: str | None = None, progress: Progress | None = None,
                passed_so_far: Callable[[], int] = lambda: 0) -> ExecutionOutcome:
    """Run `todo` (index, key, values) and hand every result to on_result (which stores it
    and says whether it was new). Ctrl-C (SIGINT) cancels what has not finished."""
    import dask
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    computed = duplicates = 0
    not_executed: list[str] = []
    interrupted = False
    with dask.config.set({"distributed.worker.daemon": False, "distributed.scheduler.allowed-failures": 5,
                          "distributed.admin.tick.limit": "30s"}):
        if scheduler is not None:
            check_reachable(scheduler)
            client = Client(scheduler, timeout="10s")
        else:
            # The worker processes start with SIGINT ignored (inherited): Ctrl-C in a terminal
            # reaches the whole process group, and only this client decides what stops.
            previous_handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1,
                                       processes=True, dashboard_address=":0", host="127.0.0.1", silence_logs=40)
            finally:
                signal.signal(signal.SIGINT, previous_handler)
            client = Client(cluster)
        previous_handler = signal.getsignal(signal.SIGINT)
        futures: list[Any] = []
        try:
            # A KeyboardInterrupt is only taken while waiting for the next result: inside
            # a call that waits on the client's event loop (scatter, map, result), it races
            # with distributed's own clean-up (`sync` can run its cancel callback before
            # the coroutine has begun, and logs a NameError traceback).
            if todo:
                with sigint_deferred():
                    context_future = client.scatter(context, broadcast=True, hash=False)
                    futures = client.map(execute_run, [context_future] * len(todo),
                                         [i for i, _, _ in todo], [k for _, k, _ in todo],
                                         [v for _, _, v in todo], key=[f"mil-run-{k}" for _, k, _ in todo],
                                         pure=False)
            for future in as_completed(futures):
                with sigint_deferred():
                    try:
                        record = future.result()
                    except Exception as error:  # noqa: BLE001 — e.g. KilledWorker, a worker without mil
                        # The run could not be executed (not: it ran and failed). Keep going;
                        # it stays unfinished, so --resume retries it.
                        not_executed.append(f"{future.key}: {type(error).__name__}: {error}")
                        record = None
                    if record is not None:
                        if on_result(record):
                            computed += 1
                        else:
                            duplicates += 1
                    future.release()
                if progress and record is not None:
                    progress.update(progress.already + computed, passed_so_far())
        except KeyboardInterrupt:
            interrupted = True
            signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not break the clean-up
            if futures:
                client.cancel(futures)
        finally:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                client.close(timeout=10)
                if cluster is not None:
                    cluster.close(timeout=10)
            finally:
                signal.signal(signal.SIGINT, previous_handler)
    return ExecutionOutcome(computed, interrupted, duplicates, not_executed)
