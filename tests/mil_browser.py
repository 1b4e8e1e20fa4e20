"""Open a page in headless Chromium (Debian's package): screenshot, rendered DOM and every
console message the page produced.

    python tests/mil_browser.py PAGE.html SCREENSHOT.png [WIDTH HEIGHT]
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--enable-logging=stderr", "--v=0", "--hide-scrollbars"]
CONSOLE = re.compile(r":CONSOLE[:(]\d*\)?\]? ?(.*)")


@dataclass
class PageLoad:
    dom: str
    console: list[str]
    screenshot: Path


def chromium() -> str:
    path = shutil.which("chromium")
    if path is None:
        raise RuntimeError("chromium is not installed (tests/setup_system.sh installs it)")
    return path


def _run(arguments: list[str]) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory(prefix="mil-chromium-") as profile:
        return subprocess.run([chromium(), *FLAGS, f"--user-data-dir={profile}", *arguments],
                              capture_output=True, text=True, timeout=120)


def load(page: Path, screenshot: Path, width: int = 1280, height: int = 2400) -> PageLoad:
    """Screenshot the page, dump its DOM after load, collect console messages of both loads."""
    url = Path(page).resolve().as_uri()
    shot = _run([f"--window-size={width},{height}", f"--screenshot={screenshot}", url])
    dom = _run(["--dump-dom", url])
    console = [m.group(1) for line in (shot.stderr + dom.stderr).splitlines() if (m := CONSOLE.search(line))]
    if not Path(screenshot).is_file():
        raise RuntimeError(f"chromium wrote no screenshot: {shot.stderr[-2000:]}")
    return PageLoad(dom.stdout, console, Path(screenshot))


if __name__ == "__main__":
    size = [int(v) for v in sys.argv[3:5]] or [1280, 2400]
    result = load(Path(sys.argv[1]), Path(sys.argv[2]), *size)
    print(f"screenshot {result.screenshot}; console messages: {result.console or 'none'}")
