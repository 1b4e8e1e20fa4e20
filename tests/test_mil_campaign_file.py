"""Malformed campaign files: each gives one message naming the key and its line, exit code 2,
and writes nothing (mil campaign run, in-process and as a real subprocess)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from mil.campaign_file import CampaignError, key_lines, load_campaign
from mil.cli import main
from mil_fixtures import campaign_text, write_campaign

BASE = campaign_text()


def _replace(old: str, new: str) -> str:
    assert old in BASE, old
    return BASE.replace(old, new, 1)


def line_of(text: str, fragment: str) -> int:
    """Line of the first occurrence of fragment ('2:fragment' for the second)."""
    nth, _, fragment = fragment.partition(":") if fragment[:2] == "2:" else ("1", "", fragment)
    seen = 0
    for number, line in enumerate(text.splitlines(), start=1):
        if fragment in line:
            seen += 1
            if seen == int(nth):
                return number
    raise AssertionError(f"{fragment!r} not in the text")


# (case id, campaign text, key the message must name, fragment of the line it must name, words)
CASES = [
    ("unknown top-level key", BASE + '\n[planet]\nmass = 1\n', "planet", "[planet]", "unknown key"),
    ("unknown scenario key", _replace("duration = 0.3", "duration = 0.3\nspeed = 2.0"), "scenario.speed",
     "speed = 2.0", "unknown key"),
    ("wrong type", _replace("duration = 0.3", 'duration = "long"'), "scenario.duration", 'duration = "long"',
     "must be a number"),
    ("NaN", _replace("duration = 0.3", "duration = nan"), "scenario.duration", "duration = nan", "finite"),
    ("NaN in a parameter", _replace("law = 4", "law = 4\nerr_clip_pos = nan"), "controller.err_clip_pos",
     "err_clip_pos = nan", "finite"),
    ("negative mass", _replace("payload_mass = 0.0", "payload_mass = -1.0"), "plant.payload_mass",
     "payload_mass = -1.0", "below its minimum"),
    ("negative mass in a sweep", _replace("values = [0.0, 1.0]", "values = [0.0, -1.0]"),
     "sweep.grid[0].values[1]", "values = [0.0, -1.0]", "below its minimum"),
    ("empty sweep", _replace("values = [0.0, 1.0]", "values = []"), "sweep.grid[0].values", "values = []",
     "empty sweep"),
    ("unknown frame", None, "robot.tip", 'tip = "flange_that_is_not_there"', "not a link"),
    ("unknown metric", _replace("status = { max = 0 }", "status = { max = 0 }\novershoot = { max = 0.1 }"),
     "acceptance.overshoot", "overshoot = { max = 0.1 }", "unknown metric"),
    ("duplicate sweep variable", _replace('variable = "plant.friction[2]"', 'variable = "plant.payload_mass"'),
     "sweep.random[0].variable", '2:variable = "plant.payload_mass"', "swept twice"),
    ("unknown plant parameter", _replace("payload_mass = 0.0", "payload_mass = 0.0\nbacklash = 0.1"),
     "plant.backlash", "backlash = 0.1", "no parameter"),
    ("unknown swept parameter", _replace('variable = "plant.friction[2]"', 'variable = "plant.friction[9]"'),
     "sweep.random[0].variable", 'variable = "plant.friction[9]"', "no parameter"),
    ("wrong array length", _replace("law = 4", "law = 4\nkp = [1.0, 2.0]"), "controller.kp", "kp = [1.0, 2.0]",
     "6 entries"),
    ("integer parameter given a float", _replace("law = 4", "law = 4.5"), "controller.law", "law = 4.5",
     "Integer"),
    ("missing FMU", _replace("arm7_plant.fmu", "arm7_plant_missing.fmu"), "robot.plant_fmu", "plant_fmu =",
     "does not exist"),
    ("unknown scenario type", _replace('type = "regulation"', 'type = "spiral"'), "scenario.type",
     'type = "spiral"', "unknown scenario"),
    ("unknown distribution", _replace('distribution = "uniform"', 'distribution = "gamma"'),
     "sweep.random[0].distribution", 'distribution = "gamma"', "unknown distribution"),
    ("random without samples", _replace("samples = 4", ""), "sweep.samples", None, "is required"),
    ("uniform low above high", _replace("high = 1.0", "high = -1.0"), "sweep.random[0].high", "high = -1.0",
     "above low"),
    ("step not dividing duration", _replace("duration = 0.3", "duration = 0.3\nstep = 0.007"), "scenario.step",
     "step = 0.007", "evenly"),
    ("bad scheduler address", BASE + '\n[execution]\nscheduler = "localhost"\n', "execution.scheduler",
     'scheduler = "localhost"', "tcp://HOST:PORT"),
    ("unreachable scheduler", BASE + '\n[execution]\nscheduler = "tcp://127.0.0.1:9"\n', "execution.scheduler",
     'scheduler = "tcp://127.0.0.1:9"', "cannot reach"),
    ("TOML syntax error", _replace("law = 4", "law = = 4"), "(syntax)", "law = = 4", "not valid TOML"),
    ("criterion without bounds", _replace("status = { max = 0 }", "status = { }"), "acceptance.status",
     "status = { }", "needs min and/or max"),
    ("reserved reference parameter", _replace("law = 4", "law = 4\nref_radius = 0.2"), "controller.ref_radius",
     "ref_radius = 0.2", "[scenario]"),
]


def _urdf_case(tmp_path: Path) -> str:
    from repo_paths import MODELS_DIR

    text = BASE.split("[robot]")[0] + f'[robot]\nurdf = "{MODELS_DIR / "arm7.urdf"}"\ntip = "flange_that_is_not_there"\n'
    return text + "\n[controller]" + BASE.split("[controller]")[1]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_malformed_campaign_is_rejected_with_key_and_line(case, tmp_path, capsys):
    name, text, key, fragment, words = case
    if text is None:
        text = _urdf_case(tmp_path)
    path = write_campaign(tmp_path, text)
    out = tmp_path / "out"
    before = sorted(p.name for p in tmp_path.iterdir())
    workers = [] if "[execution]" in text else ["--workers", "1"]  # --workers would override the file's scheduler
    code = main(["campaign", "run", str(path), "--out", str(out), *workers])
    message = capsys.readouterr().err.strip()
    assert code == 2, message
    assert len(message.splitlines()) == 1, f"one message, got: {message}"
    assert f"key '{key}'" in message, message
    assert words in message, message
    if fragment is not None:
        assert f"(line {line_of(text, fragment)})" in message, message
    assert not out.exists(), "nothing may be written"
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_cli_exit_code_and_message_from_a_real_process(tmp_path):
    path = write_campaign(tmp_path, _replace("payload_mass = 0.0", "payload_mass = -1.0"))
    done = subprocess.run([sys.executable, "-m", "mil.cli", "campaign", "run", str(path), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert re.search(r"key 'plant.payload_mass' \(line \d+\)", done.stderr), done.stderr
    assert not (tmp_path / "out").exists()


def test_unreachable_scheduler_option_is_named(tmp_path, capsys):
    path = write_campaign(tmp_path, BASE)
    code = main(["campaign", "run", str(path), "--out", str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:9"])
    message = capsys.readouterr().err
    assert code == 2 and "key '--scheduler'" in message and "cannot reach" in message, message
    assert not (tmp_path / "out").exists()


def test_valid_campaign_loads_with_expanded_parameters(tmp_path):
    text = _replace("law = 4", "law = 4\nkp = [100.0, 200.0, 300.0, 10.0, 20.0, 30.0]\nuse_damping_ratio = true")
    campaign = load_campaign(write_campaign(tmp_path, text))
    assert campaign.controller["kp[3]"] == 300.0 and campaign.controller["use_damping_ratio"] == 1.0
    assert campaign.swept_variables == ["plant.payload_mass", "plant.friction[2]"]
    assert campaign.samples == 4 and len(campaign.home) == 7


def test_key_lines_follow_tables_and_arrays_of_tables():
    text = '[a]\nx = 1\n[[s.g]]\nv = "p"\n[[s.g]]\nv = "q"\n[b]\n"k[1]" = 2\nt = { lo = 1, hi = 2 }\n'
    lines = key_lines(text)
    assert lines["a.x"] == 2 and lines["s.g[0].v"] == 4 and lines["s.g[1].v"] == 6
    assert lines["b.k[1]"] == 8 and lines["b.t.hi"] == 9


def test_campaign_error_carries_key_and_line(tmp_path):
    with pytest.raises(CampaignError) as error:
        load_campaign(write_campaign(tmp_path, _replace("duration = 0.3", "duration = -0.3")))
    assert error.value.key == "scenario.duration" and error.value.line is not None


def test_sweep_expansion_is_seeded_and_respects_the_distributions(tmp_path):
    from mil.runs import expand_sweep

    sweep = """[[sweep.grid]]
variable = "plant.payload_mass"
values = [0.0, 1.0, 2.0]

[[sweep.random]]
variable = "plant.friction[1]"
distribution = "uniform"
low = 0.2
high = 0.3

[[sweep.random]]
variable = "controller.kp_null"
distribution = "normal"
mean = 10.0
std = 1.0

[[sweep.random]]
variable = "controller.law"
distribution = "choice"
values = [2, 4, 5]

[sweep]
samples = 50
"""
    runs = expand_sweep(load_campaign(write_campaign(tmp_path, campaign_text(sweep=sweep))))
    assert len(runs) == 150
    assert [r["plant.payload_mass"] for r in runs[::50]] == [0.0, 1.0, 2.0]  # grid slowest
    assert runs[:50] == [dict(r, **{"plant.payload_mass": 0.0}) for r in runs[50:100]]  # same draws per point
    assert all(0.2 <= r["plant.friction[1]"] < 0.3 for r in runs)
    normal = [r["controller.kp_null"] for r in runs[:50]]
    assert 9.0 < sum(normal) / 50 < 11.0 and len(set(normal)) == 50
    assert {r["controller.law"] for r in runs} == {2, 4, 5}
    assert expand_sweep(load_campaign(tmp_path / "campaign.toml")) == runs  # deterministic
    other = write_campaign(tmp_path, campaign_text(sweep=sweep).replace("seed = 3", "seed = 4"), "other.toml")
    assert expand_sweep(load_campaign(other)) != runs
