"""pytest configuration: only passing tests pass the run.

A skipped test (marker, `pytest.skip()`, `skipif`, a skipping fixture), an expected
failure (`xfail` marker or `pytest.xfail()`), an unexpected pass (xpass, strict or not)
and a skipped collection (module-level `pytest.importorskip` or
`pytest.skip(allow_module_level=True)`) each make the run fail: the report is turned
into a failure, and `pytest_sessionfinish` sets a non-zero exit status as a backstop if
any such outcome was seen. tests/test_pytest_harness.py checks this by planting each
kind of test in a temporary directory and running pytest on it.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

# Every non-passing outcome seen in this session: (node id, what happened).
_NOT_PASSED: list[tuple[str, str]] = []


def _reason(report) -> str:
    longrepr = report.longrepr
    if isinstance(longrepr, tuple):
        return str(longrepr[-1])
    return str(longrepr) if longrepr is not None else ""


def _fail(report, what: str) -> None:
    """Marks `report` failed, with `what` as its message, and records it."""
    _NOT_PASSED.append((report.nodeid, what))
    report.outcome = "failed"
    if hasattr(report, "wasxfail"):
        # pytest counts a failed report carrying `wasxfail` as an expected failure.
        del report.wasxfail
    report.longrepr = f"{what} — only passing tests pass this run (tests/conftest.py)"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Skips, xfails and xpasses of a test phase become failures."""
    outcome = yield
    report = outcome.get_result()
    wasxfail = getattr(report, "wasxfail", None)
    if wasxfail is not None:
        kind = "xpassed" if report.passed else "xfailed"
        _fail(report, f"{kind} test ({wasxfail or 'no reason given'})")
    elif report.skipped:
        _fail(report, f"skipped test: {_reason(report)}")


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    """A skipped collection (module-level importorskip or skip) becomes a collection error."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped:
        _fail(report, f"skipped collection of {collector.nodeid or collector}: {_reason(report)}")


def pytest_sessionfinish(session, exitstatus):
    """Backstop: a non-passing outcome that slipped past the report hooks still fails the run."""
    if _NOT_PASSED and exitstatus == pytest.ExitCode.OK:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    if _NOT_PASSED:
        terminalreporter.section("not passed (each fails the run)")
        for nodeid, what in _NOT_PASSED:
            terminalreporter.write_line(f"{nodeid}: {what}")
