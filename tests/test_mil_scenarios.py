"""Each campaign scenario drives the controller as documented (docs/campaigns.md): the
reference starts at the home tip and ends where it should, OSID tracks it, a CSV trajectory
is fed as given, and a run the FMU rejects becomes a failed run with the FMU's message."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mil.campaign_file import load_campaign
from mil.metrics import run_metrics
from mil.runs import execute_run, make_context, run_key, simulation_for
from mil_fixtures import campaign_text, write_campaign


def run(tmp_path, scenario: str, extra: str = ""):
    campaign = load_campaign(write_campaign(tmp_path, campaign_text(scenario=scenario, sweep="", extra=extra)))
    context = make_context(campaign)
    result = simulation_for(context, {}, campaign.controller_fmu, campaign.plant_fmu).run()
    metrics, _ = run_metrics(result, context.metrics)
    return context, result, metrics


def test_minimum_jerk_moves_by_the_offset_and_settles(tmp_path):
    context, result, metrics = run(tmp_path, 'type = "minimum_jerk"\nduration = 1.2\nmove_time = 0.8\n'
                                             'offset = [0.05, -0.03, 0.02]')
    p_ref = result.vector("controller.p_ref", 3)
    np.testing.assert_allclose(p_ref[0], context.home_position, atol=1e-12)
    np.testing.assert_allclose(p_ref[-1], np.add(context.home_position, [0.05, -0.03, 0.02]), atol=1e-12)
    assert metrics["max_pos"] < 1e-3 and metrics["final_pos"] < 1e-4 and metrics["status"] == 0


@pytest.mark.parametrize("shape", ["circle", "figure_eight"])
def test_paths_start_at_home_and_are_tracked(tmp_path, shape):
    extra = "tilt = 0.2\n" if shape == "figure_eight" else ""
    context, result, metrics = run(tmp_path, f'type = "{shape}"\nduration = 2.0\nradius = 0.08\nfrequency = 0.5\n'
                                             + extra)
    p_ref = result.vector("controller.p_ref", 3)
    np.testing.assert_allclose(p_ref[0], context.home_position, atol=1e-9)
    extent = np.ptp(p_ref[:, :2], axis=0)
    assert extent.max() == pytest.approx(0.16, abs=2e-3)
    assert metrics["rms_pos"] < 1e-3 and metrics["status"] == 0
    if shape == "figure_eight":
        assert metrics["max_ori"] < 0.05 and np.ptp(result.vector("controller.quat_ref", 4), axis=0).max() > 0.05


def test_csv_trajectory_is_fed_relative_to_home(tmp_path):
    times = np.linspace(0.0, 1.0, 11)
    rows = "\n".join(f"{t:.3f},{0.02 * t:.6f},0.0,{-0.01 * t:.6f}" for t in times)
    (tmp_path / "line.csv").write_text("t,x,y,z\n" + rows + "\n")
    context, result, metrics = run(tmp_path, 'type = "csv"\nduration = 1.0\nfile = "line.csv"',
                                   extra="[metrics]\nwindow_start = 0.2\n")
    p_d = result.vector("input.p_d", 3)
    np.testing.assert_allclose(p_d[-1], np.add(context.home_position, [0.02, 0.0, -0.01]), atol=1e-12)
    np.testing.assert_allclose(result.vector("input.v_d", 6)[500, :3], [0.02, 0.0, -0.01], atol=1e-9)
    assert metrics["rms_pos"] < 1e-3 and metrics["status"] == 0


def test_a_run_the_fmu_rejects_is_a_failed_run_with_the_message(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, campaign_text(sweep="")))
    context = make_context(campaign)
    record = execute_run(context, 0, run_key(context.fingerprint(), {}), {"plant.payload_mass": -1.0})
    assert "fmi2SetReal" in record["error"]
    assert all(math.isinf(value) for value in record["metrics"].values())


def test_campaign_from_a_urdf_builds_its_fmus(tmp_path):
    """robot.urdf + tip: mil builds the FMUs with build-fmus (here: cargo run in this
    repository), validates the parameters against them and keeps them in DIR/fmus. Named
    arm7 so that build-fmus reuses the cargo cache of tests/fmu_builds.sh arm7 (~10 s)."""
    import subprocess
    import sys
    from pathlib import Path

    from repo_paths import MODELS_DIR

    text = campaign_text(sweep='[[sweep.grid]]\nvariable = "plant.payload_mass"\nvalues = [0.0, 0.5]\n')
    robot_start, robot_end = text.index("[robot]"), text.index("[controller]")
    text = (text[:robot_start] + f'[robot]\nurdf = "{MODELS_DIR / "arm7.urdf"}"\ntip = "tcp"\nname = "arm7"\n'
            + text[text.index("home = ", robot_start):robot_end] + text[robot_end:])
    path = write_campaign(tmp_path, text)
    out = tmp_path / "out"
    done = subprocess.run([str(Path(sys.executable).parent / "mil"), "campaign", "run", str(path), "--workers", "1",
                           "--out", str(out)], capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert sorted(p.name for p in (out / "fmus").iterdir()) == ["arm7_controller.fmu", "arm7_plant.fmu"]
    import pyarrow.parquet as pq

    assert pq.read_table(out / "runs.parquet").num_rows == 2
