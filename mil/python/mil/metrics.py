"""Metrics of one run (names and meanings in mil.campaign_file.METRICS) and its verdict."""

from __future__ import annotations

import math

import numpy as np

from mil.cosim import CoSimulationResult


def orientation_error(reference: np.ndarray, actual: np.ndarray) -> np.ndarray:
    """Rotation angle between unit quaternions row by row (= 2 acos |⟨q_ref, q⟩|)."""
    reference = reference / np.linalg.norm(reference, axis=1, keepdims=True)
    actual = actual / np.linalg.norm(actual, axis=1, keepdims=True)
    # Same hemisphere, then 2·atan2(|q_ref − q|, |q_ref + q|): accurate also for tiny angles.
    sign = np.where(np.sum(reference * actual, axis=1) < 0, -1.0, 1.0)[:, None]
    difference = np.linalg.norm(reference - sign * actual, axis=1)
    total = np.linalg.norm(reference + sign * actual, axis=1)
    return 2.0 * np.arctan2(difference, total)


def run_metrics(result: CoSimulationResult, settings: dict[str, float],
                series_points: int = 400) -> tuple[dict[str, float], dict[str, list[float]]]:
    """All metrics of mil.campaign_file.METRICS, and the error series downsampled to about
    `series_points` samples (for the report's worst-run plots)."""
    dof = 0
    while f"controller.tau[{dof + 1}]" in result.signals:
        dof += 1
    p = result.vector("plant.p", 3)
    p_ref = result.vector("controller.p_ref", 3)
    err_pos = np.linalg.norm(p - p_ref, axis=1)
    err_ori = orientation_error(result.vector("controller.quat_ref", 4), result.vector("plant.quat", 4))
    tau = np.column_stack([result.signal(f"controller.tau[{i}]") for i in range(1, dof + 1)])
    window = result.time >= settings["window_start"] - 1e-12
    band = settings["settling_band"]
    outside = np.nonzero(err_pos > band)[0]
    if len(outside) == 0:
        settling = 0.0
    elif outside[-1] == len(err_pos) - 1:
        settling = math.inf
    else:
        settling = float(result.time[outside[-1] + 1])
    h = result.step
    metrics = {
        "rms_pos": float(np.sqrt(np.mean(err_pos[window] ** 2))),
        "max_pos": float(np.max(err_pos[window])),
        "rms_ori": float(np.sqrt(np.mean(err_ori[window] ** 2))),
        "max_ori": float(np.max(err_ori[window])),
        "final_pos": float(err_pos[-1]),
        "settling_time": settling,
        "peak_torque": float(np.max(np.abs(tau))),
        "peak_torque_rate": float(np.max(np.abs(np.diff(tau, axis=0))) / h) if len(tau) > 1 else 0.0,
        "saturation_time": float(np.sum(result.signal("controller.saturated")[:-1]) * h),
        "min_sigma": float(np.min(result.signal("controller.sigma_min"))),
        "status": float(np.max(result.signal("controller.status"))),
    }
    for name, value in metrics.items():
        if math.isnan(value):
            metrics[name] = math.inf  # a NaN never passes; inf says "unbounded" in the report
    stride = max(1, len(result.time) // series_points)
    series = {"time": result.time[::stride].tolist(), "err_pos": err_pos[::stride].tolist(),
              "err_ori": err_ori[::stride].tolist()}
    return metrics, series


def verdict(metrics: dict[str, float], criteria) -> tuple[bool, list[str]]:
    """(passed, the criteria it failed)."""
    failed = [criterion.describe() for criterion in criteria if not criterion.passes(metrics.get(criterion.metric))]
    return not failed, failed


def severity(metrics: dict[str, float], criteria) -> float:
    """How bad a run is, for picking the worst runs: the largest value/limit ratio over the
    criteria (limit/value for minimum bounds); the RMS position error without criteria."""
    if not criteria:
        return metrics.get("rms_pos", 0.0)
    worst = -math.inf
    for criterion in criteria:
        value = metrics.get(criterion.metric, math.inf)
        if not math.isfinite(value):
            return math.inf
        if criterion.max is not None:
            worst = max(worst, value / criterion.max if criterion.max > 0 else value - criterion.max + 1.0)
        if criterion.min is not None:
            worst = max(worst, criterion.min / value if value > 0 and criterion.min > 0 else criterion.min - value + 1.0)
    return worst
