"""Shared pieces of the mil campaign tests: a small valid campaign file on the arm7 FMUs."""

from __future__ import annotations

from pathlib import Path

from repo_paths import fmu_path

PANDA_READY = "[0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]"


def campaign_text(*, scenario: str = 'type = "regulation"\nduration = 0.3\noffset = [0.0, 0.0, 0.02]',
                  sweep: str | None = None, acceptance: str = "rms_pos = { max = 0.01 }\nstatus = { max = 0 }",
                  controller: str = "law = 4", plant: str = "payload_mass = 0.0", extra: str = "") -> str:
    """A valid campaign on build/fmus/arm7 (8 runs by default: 2 × 4 random draws)."""
    if sweep is None:
        sweep = """[[sweep.grid]]
variable = "plant.payload_mass"
values = [0.0, 1.0]

[[sweep.random]]
variable = "plant.friction[2]"
distribution = "uniform"
low = 0.0
high = 1.0

[sweep]
samples = 4
"""
    return f"""[campaign]
name = "test campaign"
seed = 3

[robot]
controller_fmu = "{fmu_path('arm7', 'controller')}"
plant_fmu = "{fmu_path('arm7', 'plant')}"
home = {PANDA_READY}

[controller]
{controller}

[plant]
{plant}

[scenario]
{scenario}

[acceptance]
{acceptance}

{sweep}
{extra}
"""


def write_campaign(directory: Path, text: str, name: str = "campaign.toml") -> Path:
    path = Path(directory) / name
    path.write_text(text)
    return path
