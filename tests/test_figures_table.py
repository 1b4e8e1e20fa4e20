"""The generated docs tables (tests/figures_table.py) can fail: on a temporary copy of docs/
and of a figures file, `figures_table.py --check` exits non-zero for a documented figure 100×
off, a figure the run did not record, a row typed in by hand and missing markers, and exits 0
within the 10× tolerance. The tables of docs/ are exactly what `--write` renders."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import figures_table
from figures_table import TABLES, documented_values, format_number
from repo_paths import REPO_ROOT

SCRIPT = REPO_ROOT / "tests" / "figures_table.py"


def records_of(values: dict[tuple, float]) -> list[dict]:
    """One record per figure key set, holding the figures the docs show (a run that measured
    exactly the documented values)."""
    records: dict[tuple, dict] = {}
    for (match, name), value in values.items():
        records.setdefault(match, dict(match))[name] = value
    return list(records.values())


def write_records(path: Path, records: list[dict]) -> Path:
    path.write_text("".join(json.dumps(record) + "\n" for record in records))
    return path


@pytest.fixture()
def copy(tmp_path) -> tuple[Path, Path]:
    """(docs copy, figures file of a run that measured what the docs show)."""
    docs = tmp_path / "docs"
    docs.mkdir()
    for page in {table.page for table in TABLES}:
        shutil.copy(REPO_ROOT / "docs" / page, docs / page)
    return docs, write_records(tmp_path / "figures.jsonl", records_of(documented_values(docs)))


def run_check(docs: Path, figures: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), "--check", "--docs", str(docs), "--figures", str(figures)],
                          capture_output=True, text=True, cwd=REPO_ROOT)


def first_table_row(page: Path, table_id: str) -> tuple[int, list[str]]:
    lines = page.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"<!-- BEGIN GENERATED TABLE {table_id}"))
    return start + 3, lines


def test_the_docs_tables_are_exactly_what_write_renders(copy):
    """--write from records holding the documented values reproduces docs/ byte for byte:
    the tables are in the generated form (format, row order, caption), nothing typed by hand."""
    docs, figures = copy
    before = {page.name: page.read_text() for page in docs.iterdir()}
    result = subprocess.run([sys.executable, str(SCRIPT), "--write", "--docs", str(docs), "--figures", str(figures)],
                            capture_output=True, text=True, cwd=REPO_ROOT)
    assert result.returncode == 0, result.stderr
    assert {page.name: page.read_text() for page in docs.iterdir()} == before


def test_the_check_passes_on_the_documented_run(copy):
    result = run_check(*copy)
    assert result.returncode == 0, result.stderr


def test_a_documented_figure_100_times_off_fails_the_check(copy):
    docs, figures = copy
    row, lines = first_table_row(docs / "validation.md", "pinocchio-agreement")
    cells = figures_table.split_row(lines[row])
    value = figures_table.parse_number(cells[2])  # panda_link8, p
    assert value > 0
    cells[2] = format_number(100 * value, 2)
    lines[row] = figures_table.markdown_row(cells)
    (docs / "validation.md").write_text("\n".join(lines) + "\n")
    result = run_check(docs, figures)
    assert result.returncode != 0
    assert "not within 10×" in result.stderr and "panda_link8" in result.stderr, result.stderr


def test_a_fresh_measurement_100_times_off_fails_and_5_times_passes(copy, tmp_path):
    docs, figures = copy
    records = [json.loads(line) for line in figures.read_text().splitlines()]
    target = next(r for r in records if r["scenario"] == "circle OSID 1 ms" and r["robot"] == "arm7")
    for factor, fails in ((100.0, True), (5.0, False), (0.05, True)):
        changed = [dict(r, rms_pos_um=r["rms_pos_um"] * factor) if r is target else r for r in records]
        result = run_check(docs, write_records(tmp_path / f"run_{factor}.jsonl", changed))
        assert (result.returncode != 0) == fails, (factor, result.stderr)


def test_a_figure_the_run_did_not_record_fails_the_check(copy, tmp_path):
    docs, figures = copy
    records = [json.loads(line) for line in figures.read_text().splitlines()]
    kept = [r for r in records if not (r["scenario"] == "velocity noise" and r.get("noise_dq_std") == 1e-2)]
    assert len(kept) == len(records) - 1
    result = run_check(docs, write_records(tmp_path / "partial.jsonl", kept))
    assert result.returncode != 0
    assert "not recorded by this run" in result.stderr and "noise_dq_std=0.01" in result.stderr, result.stderr


def test_a_row_typed_into_a_generated_table_fails_the_check(copy):
    docs, figures = copy
    row, lines = first_table_row(docs / "validation.md", "cosim-tracking")
    lines.insert(row, "| circle, OSID, 1 ms | kuka | 3.00 | 5.00 | 6.0e-5 | 9.0e-5 |")
    (docs / "validation.md").write_text("\n".join(lines) + "\n")
    result = run_check(docs, figures)
    assert result.returncode != 0
    assert "cosim-tracking" in result.stderr, result.stderr


def test_a_table_without_its_markers_fails_the_check(copy):
    docs, figures = copy
    page = docs / "validation.md"
    last = [table.id for table in TABLES if table.page == "validation.md"]
    last.sort(key=lambda table_id: page.read_text().index(f"<!-- END GENERATED TABLE {table_id} -->"))
    page.write_text(page.read_text().replace(f"<!-- END GENERATED TABLE {last[-1]} -->\n", ""))
    result = run_check(docs, figures)
    assert result.returncode != 0
    assert f"{last[-1]} has no END marker" in result.stderr, result.stderr


@pytest.mark.parametrize(("value", "digits", "text"), [
    (1.6e-15, 2, "1.6e-15"), (0.0, 2, "0"), (3.5462, 3, "3.55"), (9019.8, 3, "9 020"), (14328.3, 3, "14 300"),
    (0.0369, 2, "0.037"), (6.5e-5, 2, "6.5e-5"), (1e5, 2, "1.0e5"), (0.009, 2, "0.0090"), (-2.5e-3, 2, "-0.0025")])
def test_number_format_is_deterministic_and_parses_back(value, digits, text):
    assert format_number(value, digits) == text
    assert figures_table.parse_number(text) == pytest.approx(value, rel=10 ** (1 - digits))
