"""Physics sanity of campaign runs: an unmodelled 1 kg payload raises the tracking error, and
×4 stiffness cuts it to about a quarter.

Operational-space inverse dynamics without the payload in its model: at rest the payload's
weight F is balanced by the PD term only, Λ̂ K_P e = F, so the static error e = Λ̂⁻¹F / K_P
falls as 1/K_P (docs/control.md); with ζ = 1 the damping follows K_D = 2√K_P. It is not
exactly ¼: the nullspace posture spring (K_q, not scaled) also holds part of the deflected
configuration, and Λ̂ is evaluated there. The figures are recorded (scenario "mil payload
and stiffness") and shown in the generated "Tests" table of docs/campaigns.md
(tests/figures_table.py); the errors with the payload and the ratio are asserted within 2×
of what that table shows."""

from __future__ import annotations

import pytest

from mil.campaign_file import load_campaign
from mil.runs import execute_run, expand_sweep, make_context, run_key
from figures_table import documented
from mil_fixtures import campaign_text, write_campaign
from tracking_metrics import report

SCENARIO = "mil payload and stiffness"
# Deterministic runs: held within 2× of the documented figure (the project allows 10×).
DOCUMENTED_FACTOR = 2.0

TEXT = campaign_text(scenario='type = "regulation"\nduration = 1.5', acceptance="final_pos = { max = 0.001 }",
                     extra="[metrics]\nwindow_start = 1.0\n", sweep="""[[sweep.grid]]
variable = "plant.payload_mass"
values = [0.0, 1.0]

[[sweep.grid]]
variable = "controller.kp"
values = [400.0, 1600.0]
""")


@pytest.fixture(scope="module")
def errors(tmp_path_factory):
    campaign = load_campaign(write_campaign(tmp_path_factory.mktemp("physics"), TEXT))
    context = make_context(campaign)
    out = {}
    for index, values in enumerate(expand_sweep(campaign)):
        record = execute_run(context, index, run_key(context.fingerprint(), values), values)
        out[(values["plant.payload_mass"], values["controller.kp"])] = record["metrics"]
    return out


def test_unmodelled_payload_raises_the_tracking_error(errors):
    without, with_payload = errors[(0.0, 400.0)], errors[(1.0, 400.0)]
    print(f"rms_pos without payload {without['rms_pos']:.3e} m, with 1 kg {with_payload['rms_pos']:.3e} m")
    report(SCENARIO, "arm7", rms_pos_without_m=without["rms_pos"], rms_pos_payload_m=with_payload["rms_pos"],
           kp=400.0)
    assert with_payload["rms_pos"] > 1e-3
    assert with_payload["rms_pos"] > 20 * without["rms_pos"]
    shown = documented(SCENARIO, "arm7", "rms_pos_payload_m", kp=400.0)
    assert shown / DOCUMENTED_FACTOR <= with_payload["rms_pos"] <= DOCUMENTED_FACTOR * shown


def test_four_times_the_stiffness_cuts_the_error_to_a_quarter(errors):
    soft, stiff = errors[(1.0, 400.0)], errors[(1.0, 1600.0)]
    ratio = stiff["rms_pos"] / soft["rms_pos"]
    print(f"rms_pos with 1 kg: K_P 400 {soft['rms_pos']:.3e} m, K_P 1600 {stiff['rms_pos']:.3e} m, ratio {ratio:.4f}")
    final_ratio = stiff["final_pos"] / soft["final_pos"]
    report(SCENARIO, "arm7", rms_pos_payload_m=stiff["rms_pos"], rms_ratio=ratio, final_ratio=final_ratio, kp=1600.0)
    assert 0.22 < ratio < 0.30
    assert 0.22 < final_ratio < 0.30
    shown = documented(SCENARIO, "arm7", "rms_pos_payload_m", kp=1600.0)
    assert shown / DOCUMENTED_FACTOR <= stiff["rms_pos"] <= DOCUMENTED_FACTOR * shown
    shown_ratio = documented(SCENARIO, "arm7", "rms_ratio", kp=1600.0)
    assert abs(ratio - shown_ratio) <= 0.1 * shown_ratio, f"ratio {ratio:.4f}, documented {shown_ratio}"
