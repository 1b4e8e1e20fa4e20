"""Tracking figures of a co-simulation run: plant pose vs reference pose."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mil.cosim import CoSimulationResult
from rotations import rotation_angle_between


@dataclass(frozen=True)
class TrackingFigures:
    """RMS and maximum of the position error [m] and orientation error [rad] in a window."""

    rms_position: float
    max_position: float
    rms_orientation: float
    max_orientation: float

    def __str__(self) -> str:
        return (f"position RMS {self.rms_position * 1e6:.2f} µm, max {self.max_position * 1e6:.2f} µm; "
                f"orientation RMS {self.rms_orientation:.2e} rad, max {self.max_orientation:.2e} rad")


def desired_pose(result: CoSimulationResult, source: str) -> tuple[np.ndarray, np.ndarray]:
    """Reference pose rows: source 'input' (p_d/quat_d fed from Python) or 'controller' (p_ref/quat_ref)."""
    if source == "input":
        return result.vector("input.p_d", 3), result.vector("input.quat_d", 4)
    if source == "controller":
        return result.vector("controller.p_ref", 3), result.vector("controller.quat_ref", 4)
    raise ValueError(f"unknown reference source {source!r}")


def pose_errors(result: CoSimulationResult, source: str = "input") -> tuple[np.ndarray, np.ndarray]:
    """‖p − p_d‖ and the angle of R_dᵀR per point, from the *plant's* pose outputs."""
    p_desired, quat_desired = desired_pose(result, source)
    position_error = np.linalg.norm(result.vector("plant.p", 3) - p_desired, axis=1)
    orientation_error = rotation_angle_between(quat_desired, result.vector("plant.quat", 4))
    return position_error, orientation_error


def tracking_figures(result: CoSimulationResult, start: float = 1.0, end: float | None = None,
                     source: str = "input") -> TrackingFigures:
    """RMS/max errors over start ≤ t ≤ end (default: after the 1 s settling window)."""
    position_error, orientation_error = pose_errors(result, source)
    window = result.time >= start - 1e-12
    if end is not None:
        window &= result.time <= end + 1e-12
    if not np.any(window):
        raise ValueError(f"no samples in [{start}, {end}]")
    position, orientation = position_error[window], orientation_error[window]
    return TrackingFigures(
        rms_position=float(np.sqrt(np.mean(position**2))),
        max_position=float(np.max(position)),
        rms_orientation=float(np.sqrt(np.mean(orientation**2))),
        max_orientation=float(np.max(orientation)),
    )


def report(scenario: str, robot: str, **figures: float | str) -> None:
    """Print measured figures and append them to build/validation/figures.jsonl (for docs/validation.md)."""
    import json

    from repo_paths import REPO_ROOT

    print(f"[{scenario} / {robot}] " + ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                                                for k, v in figures.items()))
    path = REPO_ROOT / "build" / "validation" / "figures.jsonl"
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a") as file:
        file.write(json.dumps({"scenario": scenario, "robot": robot, **figures}) + "\n")


def figures_dict(figures: TrackingFigures) -> dict[str, float]:
    return {"rms_pos_um": figures.rms_position * 1e6, "max_pos_um": figures.max_position * 1e6,
            "rms_ori_rad": figures.rms_orientation, "max_ori_rad": figures.max_orientation}
