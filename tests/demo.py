"""Demo: co-simulate the default robot's controller and plant FMUs tracking a circle.

Operational-space inverse dynamics at 1 kHz follows a 0.1 m, 0.5 Hz circle at constant
orientation (fed from Python as p_d, quat_d, v_d, a_d). Prints the RMS/max position and
orientation errors after the 1 s settling window and writes to build/demo/:
path.png (desired vs actual path), error.png (errors over time) and run.csv.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from repo_paths import REPO_ROOT  # noqa: E402
from scenarios import LAW_NAMES, LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS, ROBOTS, periodic_path, run_tracking  # noqa: E402
from tracking_metrics import pose_errors, tracking_figures  # noqa: E402


def plot_path(result, out: Path, title: str) -> None:
    desired, actual = result.vector("input.p_d", 3), result.vector("plant.p", 3)
    figure, axes = plt.subplots(1, 2, figsize=(11, 5))
    for axis, (i, j, label) in zip(axes, [(0, 1, "top view (x, y)"), (0, 2, "side view (x, z)")]):
        axis.plot(desired[:, i], desired[:, j], "k--", linewidth=2, label="desired")
        axis.plot(actual[:, i], actual[:, j], "C1", linewidth=1, label="actual (plant)")
        magnified = desired + 1000.0 * (actual - desired)
        axis.plot(magnified[:, i], magnified[:, j], "C0", linewidth=0.8, alpha=0.7,
                  label="actual, error ×1000")
        axis.set_xlabel("xyz"[i] + " [m]")
        axis.set_ylabel("xyz"[j] + " [m]")
        axis.set_title(label)
        axis.axis("equal")
        axis.grid(True)
        axis.legend()
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(out, dpi=120)
    plt.close(figure)


def plot_errors(result, out: Path, settling: float, title: str) -> None:
    position_error, orientation_error = pose_errors(result)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    top.semilogy(result.time, np.maximum(position_error, 1e-12) * 1e6)
    top.set_ylabel("position error [µm]")
    bottom.semilogy(result.time, np.maximum(orientation_error, 1e-15))
    bottom.set_ylabel("orientation error [rad]")
    bottom.set_xlabel("time [s]")
    for axis in (top, bottom):
        axis.axvspan(0, settling, color="0.9", label="settling window")
        axis.grid(True, which="both")
        axis.legend(loc="upper right")
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(out, dpi=120)
    plt.close(figure)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="arm7", choices=sorted(ROBOTS))
    parser.add_argument("--law", type=int, default=LAW_OPERATIONAL_SPACE_INVERSE_DYNAMICS, choices=sorted(LAW_NAMES))
    parser.add_argument("--duration", type=float, default=6.0, help="simulated time [s]")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    parser.add_argument("--settling", type=float, default=1.0, help="excluded from the figures [s]")
    parser.add_argument("--out", type=Path, default=REPO_ROOT / "build" / "demo")
    args = parser.parse_args()

    robot = ROBOTS[args.robot]
    result = run_tracking(robot, periodic_path(robot, "circle"), stop_time=args.duration,
                          law=args.law, step=args.step)
    figures = tracking_figures(result, start=args.settling)
    args.out.mkdir(parents=True, exist_ok=True)
    title = (f"{args.robot}: {LAW_NAMES[args.law]}, circle r = 0.1 m at 0.5 Hz, "
             f"step {args.step * 1e3:g} ms")
    plot_path(result, args.out / "path.png", title)
    plot_errors(result, args.out / "error.png", args.settling, title)
    result.write_csv(args.out / "run.csv")

    print(title)
    print(f"after the {args.settling:g} s settling window:")
    print(f"  position error    RMS {figures.rms_position * 1e6:9.3f} µm   max {figures.max_position * 1e6:9.3f} µm")
    print(f"  orientation error RMS {figures.rms_orientation:9.3e} rad  max {figures.max_orientation:9.3e} rad")
    print(f"plots: {args.out / 'path.png'}, {args.out / 'error.png'}; samples: {args.out / 'run.csv'}")
    if not all(np.isfinite([figures.rms_position, figures.max_position])):
        print("error: the co-simulation produced non-finite values", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
