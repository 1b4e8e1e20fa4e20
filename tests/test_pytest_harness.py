"""The harness itself: no skipped, xfailed, xpassed or collection-skipped test leaves the run green.

Each case plants, beside a passing test, one file with a non-passing outcome in a
temporary directory that holds copies of this directory's conftest.py and pytest.ini,
runs pytest on it in a subprocess and asserts a non-zero exit (and that the planted
outcome is named as a failure). A control case with only passing tests must exit 0.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent

PASSING = "def test_passes():\n    assert 1 + 1 == 2\n"

NOT_PASSING = {
    "skip_marker": """
        import pytest
        @pytest.mark.skip(reason="planted")
        def test_skipped():
            assert True
    """,
    "skipif_marker": """
        import pytest
        @pytest.mark.skipif(True, reason="planted")
        def test_skipped():
            assert True
    """,
    "skip_call": """
        import pytest
        def test_skipped():
            pytest.skip("planted")
    """,
    "skipping_fixture": """
        import pytest
        @pytest.fixture
        def resource():
            pytest.skip("planted: resource missing")
        def test_needs_resource(resource):
            assert True
    """,
    "xfail_marker": """
        import pytest
        @pytest.mark.xfail(reason="planted")
        def test_expected_to_fail():
            assert False
    """,
    "xfail_marker_not_run": """
        import pytest
        @pytest.mark.xfail(run=False, reason="planted")
        def test_not_run():
            assert False
    """,
    "xfail_call": """
        import pytest
        def test_expected_to_fail():
            pytest.xfail("planted")
    """,
    "xpass_strict": """
        import pytest
        @pytest.mark.xfail(reason="planted")
        def test_unexpected_pass():
            assert True
    """,
    "xpass_not_strict": """
        import pytest
        @pytest.mark.xfail(strict=False, reason="planted")
        def test_unexpected_pass():
            assert True
    """,
    "module_importorskip": """
        import pytest
        pytest.importorskip("a_module_that_does_not_exist_anywhere")
        def test_never_collected():
            assert True
    """,
    "module_skip": """
        import pytest
        pytest.skip("planted", allow_module_level=True)
        def test_never_collected():
            assert True
    """,
}


def run_planted(tmp_path: Path, planted: str | None) -> subprocess.CompletedProcess:
    shutil.copy(HERE / "conftest.py", tmp_path / "conftest.py")
    shutil.copy(HERE / "pytest.ini", tmp_path / "pytest.ini")
    (tmp_path / "test_passing.py").write_text(PASSING)
    if planted is not None:
        (tmp_path / "test_planted.py").write_text(textwrap.dedent(planted))
    return subprocess.run([sys.executable, "-m", "pytest", "-q", str(tmp_path)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("case", sorted(NOT_PASSING))
def test_a_planted_non_passing_test_fails_the_run(tmp_path, case):
    result = run_planted(tmp_path, NOT_PASSING[case])
    output = result.stdout + result.stderr
    assert result.returncode != 0, f"{case}: pytest exited 0\n{output}"
    assert any(f"{kind} test_planted.py" in output for kind in ("FAILED", "ERROR")), output


def test_only_passing_tests_pass_the_run(tmp_path):
    result = run_planted(tmp_path, None)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "1 passed" in result.stdout
