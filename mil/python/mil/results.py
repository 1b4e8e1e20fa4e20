"""A campaign's output directory.

    DIR/campaign.toml        the campaign file as run (echoed in the report)
    DIR/manifest.json        campaign name, fingerprint, run count, swept variables, criteria
    DIR/parts/part-*.parquet finished runs as they arrive (each file written atomically)
    DIR/runs.parquet         one row per run (swept values, metrics, verdict, wall time, worker)
    DIR/worst_series.parquet the error time series of the worst runs (long format)
    DIR/report.html          the report (mil campaign report DIR rewrites it)

Parts are what --resume reads: a run whose key is in a part is finished. A key is written
at most once (duplicates from a retried task are dropped on arrival and on reading).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from mil.campaign_file import METRICS
from mil.metrics import severity, verdict

# A part file is written after this many new runs or seconds, whichever comes first
# (MIL_FLUSH_EVERY_RUNS / MIL_FLUSH_EVERY_SECONDS override them).
FLUSH_EVERY_RUNS = int(os.environ.get("MIL_FLUSH_EVERY_RUNS", "25"))
FLUSH_EVERY_SECONDS = float(os.environ.get("MIL_FLUSH_EVERY_SECONDS", "2.0"))


def _table(records: list[dict[str, Any]], variables: list[str]) -> pa.Table:
    columns: dict[str, list] = {"run_index": [], "run_key": []}
    for variable in variables:
        columns[variable] = []
    for metric in METRICS:
        columns[metric] = []
    columns.update(error=[], wall_time=[], worker=[], series_time=[], series_err_pos=[], series_err_ori=[])
    for record in records:
        columns["run_index"].append(record["run_index"])
        columns["run_key"].append(record["run_key"])
        for variable in variables:
            columns[variable].append(float(record["values"][variable]))
        for metric in METRICS:
            columns[metric].append(float(record["metrics"][metric]))
        columns["error"].append(record.get("error", ""))
        columns["wall_time"].append(record["wall_time"])
        columns["worker"].append(record["worker"])
        columns["series_time"].append(record["series"]["time"])
        columns["series_err_pos"].append(record["series"]["err_pos"])
        columns["series_err_ori"].append(record["series"]["err_ori"])
    schema = pa.schema([("run_index", pa.int64()), ("run_key", pa.string())]
                       + [(v, pa.float64()) for v in variables] + [(m, pa.float64()) for m in METRICS]
                       + [("error", pa.string()), ("wall_time", pa.float64()), ("worker", pa.string()),
                          ("series_time", pa.list_(pa.float64())), ("series_err_pos", pa.list_(pa.float64())),
                          ("series_err_ori", pa.list_(pa.float64()))])
    return pa.table(columns, schema=schema)


def write_atomically(table: pa.Table, path: Path) -> None:
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    pq.write_table(table, temporary)
    os.replace(temporary, path)


class ResultStore:
    def __init__(self, directory: Path, variables: list[str]):
        self.directory = Path(directory)
        self.parts = self.directory / "parts"
        self.variables = variables
        self.pending: list[dict[str, Any]] = []
        self.last_flush = time.monotonic()
        self.finished_keys: set[str] = set()

    def open(self, manifest: dict[str, Any], campaign_text: str) -> None:
        self.parts.mkdir(parents=True, exist_ok=True)
        (self.directory / "campaign.toml").write_text(campaign_text)
        (self.directory / "manifest.json").write_text(json.dumps(manifest, indent=2))
        self.finished_keys = set(read_parts(self.directory)["run_key"].to_pylist()) if self.part_files() else set()

    def part_files(self) -> list[Path]:
        return sorted(self.parts.glob("part-*.parquet"))

    def add(self, record: dict[str, Any]) -> bool:
        """Keep a finished run; False (and nothing kept) if its key is already stored."""
        if record["run_key"] in self.finished_keys:
            return False
        self.finished_keys.add(record["run_key"])
        self.pending.append(record)
        if len(self.pending) >= FLUSH_EVERY_RUNS or time.monotonic() - self.last_flush > FLUSH_EVERY_SECONDS:
            self.flush()
        return True

    def flush(self) -> None:
        if self.pending:
            number = len(self.part_files()) + 1
            while (self.parts / f"part-{number:06d}.parquet").exists():
                number += 1
            write_atomically(_table(self.pending, self.variables), self.parts / f"part-{number:06d}.parquet")
            self.pending = []
        self.last_flush = time.monotonic()


def read_parts(directory: Path) -> pa.Table:
    """Every finished run in DIR/parts, one row per key (first occurrence), by run index."""
    files = sorted((Path(directory) / "parts").glob("part-*.parquet"))
    if not files:
        raise FileNotFoundError(f"{directory} holds no finished runs (no parts/part-*.parquet)")
    table = pa.concat_tables([pq.read_table(f) for f in files], promote_options="default")
    seen: set[str] = set()
    keep = []
    for i, key in enumerate(table["run_key"].to_pylist()):
        if key not in seen:
            seen.add(key)
            keep.append(i)
    table = table.take(keep)
    return table.sort_by("run_index")


def finalise(directory: Path, manifest: dict[str, Any], criteria) -> dict[str, Any]:
    """Write runs.parquet (with verdicts) and worst_series.parquet; return the summary."""
    table = read_parts(directory)
    rows = table.to_pylist()
    passed, failed_criteria, scores = [], [], []
    for row in rows:
        ok, failed = verdict(row, criteria)
        if row.get("error"):
            ok, failed = False, [f"error: {row['error']}"] + failed
        passed.append(ok)
        failed_criteria.append("; ".join(failed))
        scores.append(severity(row, criteria))
    runs = table.drop_columns(["series_time", "series_err_pos", "series_err_ori"])
    runs = runs.append_column("passed", pa.array(passed)).append_column("failed", pa.array(failed_criteria))
    runs = runs.append_column("severity", pa.array(scores, pa.float64()))
    write_atomically(runs, Path(directory) / "runs.parquet")
    order = sorted(range(len(rows)), key=lambda i: (-scores[i], rows[i]["run_index"]))
    worst = order[: manifest.get("worst_runs", 5)]
    long: dict[str, list] = {"run_index": [], "run_key": [], "time": [], "err_pos": [], "err_ori": []}
    for i in worst:
        row = rows[i]
        n = len(row["series_time"])
        long["run_index"] += [row["run_index"]] * n
        long["run_key"] += [row["run_key"]] * n
        long["time"] += row["series_time"]
        long["err_pos"] += row["series_err_pos"]
        long["err_ori"] += row["series_err_ori"]
    write_atomically(pa.table(long, schema=pa.schema([("run_index", pa.int64()), ("run_key", pa.string()),
                                                      ("time", pa.float64()), ("err_pos", pa.float64()),
                                                      ("err_ori", pa.float64())])),
                     Path(directory) / "worst_series.parquet")
    total = manifest["runs"]
    fraction = sum(passed) / total if total else 0.0
    complete = len(rows) == total
    summary = {"runs": total, "finished": len(rows), "passed": sum(passed), "pass_fraction": fraction,
               "required_fraction": manifest["pass_fraction"], "complete": complete,
               "verdict": "PASS" if complete and fraction >= manifest["pass_fraction"] - 1e-12 else
               ("INCOMPLETE" if not complete else "FAIL"),
               "worst_runs": [rows[i]["run_index"] for i in worst]}
    (Path(directory) / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary
