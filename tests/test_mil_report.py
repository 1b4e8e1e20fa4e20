"""The campaign report in a real headless Chromium: it renders, shows the verdict, the pass/fail
table and the plots, and the page logs nothing to the console (it has no script; any
console message — an error, a blocked resource — fails). The console capture itself is
checked on a page that does log an error."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from mil_browser import load
from mil_fixtures import campaign_text, write_campaign

VENV_BIN = Path(sys.executable).parent


@pytest.fixture(scope="module")
def campaign_dir(tmp_path_factory):
    directory = tmp_path_factory.mktemp("report")
    path = write_campaign(directory, campaign_text())
    out = directory / "out"
    done = subprocess.run([str(VENV_BIN / "mil"), "campaign", "run", str(path), "--workers", "1", "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode in (0, 1), done.stderr
    return out


def colour_fraction(image: np.ndarray, rgb: str) -> float:
    target = np.array([int(rgb[i:i + 2], 16) / 255 for i in (1, 3, 5)])
    return float(np.mean(np.all(np.abs(image[..., :3] - target) < 0.02, axis=-1)))


def test_report_renders_verdict_table_and_plots_without_console_messages(campaign_dir, tmp_path):
    summary = json.loads((campaign_dir / "summary.json").read_text())
    page = load(campaign_dir / "report.html", tmp_path / "report.png")
    assert page.console == [], f"console messages: {page.console}"
    assert f'id="verdict" class="verdict">{summary["verdict"]}</p>' in page.dom
    assert page.dom.count("<img ") >= 3 and page.dom.count('src="data:image/png;base64,') >= 3
    assert page.dom.count("<tr>") >= 1 + summary["runs"]
    assert "test campaign" in page.dom and "[[sweep.grid]]" in page.dom  # the campaign file is echoed
    image = imread(page.screenshot)
    badge = "#1a7f37" if summary["verdict"] == "PASS" else "#cf222e"
    assert colour_fraction(image, badge) > 1e-4, "the verdict badge is drawn"
    assert colour_fraction(image, "#4c72b0") > 1e-3, "the histogram plots are drawn"


def test_console_capture_sees_an_error(tmp_path):
    page = tmp_path / "bad.html"
    page.write_text('<!DOCTYPE html><html><body><p>x</p><script>console.error("boom-1234")</script></body></html>')
    assert any("boom-1234" in message for message in load(page, tmp_path / "bad.png", 400, 300).console)


def test_report_command_rewrites_the_report(campaign_dir):
    (campaign_dir / "report.html").unlink()
    done = subprocess.run([str(VENV_BIN / "mil"), "campaign", "report", str(campaign_dir)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode in (0, 1), done.stderr
    assert (campaign_dir / "report.html").is_file()
    bad = subprocess.run([str(VENV_BIN / "mil"), "campaign", "report", str(campaign_dir / "nothing")],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "not a campaign output directory" in bad.stderr
