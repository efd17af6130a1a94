#!/usr/bin/python3
"""Figures of a lieslam smoother run on a recorded folder: the trajectory
against the ground truth, the attitude, velocity and position errors of every
keyframe with their 3-sigma envelopes, and the bias errors with theirs.

Usage: scripts/plot_recorded.py EVALUATION.csv TRAJECTORY.tum TRUTH.csv OUT.png
[TITLE]
EVALUATION.csv is slam's --evaluation_output (per estimator and keyframe: the
errors and sigmas in the pose axes), TRAJECTORY.tum its --output, TRUTH.csv
the folder's state_groundtruth_estimate0/data.csv (or mocap0 / leica0). The
forward filter's position error is drawn beside the smoother's. Also prints
the smoother's mean attitude error about the body axes (a constant one is a
mounting offset between the ground truth's frame and the IMU's) and its
attitude RMSE once that mean is removed. Needs Debian's python3-matplotlib
and python3-numpy.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402

BLOCKS = (("att", "attitude [deg]", 180.0 / math.pi),
          ("vel", "velocity [m/s]", 1.0),
          ("pos", "position [m]", 1.0),
          ("bg", "gyro bias [rad/s]", 1.0),
          ("ba", "accel bias [m/s^2]", 1.0))


def save_figure(fig, path):
    """Renames a finished temporary file onto `path`: never half a figure."""
    temporary = path + ".part.png"
    fig.savefig(temporary, dpi=70)
    os.replace(temporary, path)


def read_evaluation(path, estimator):
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None,
                         encoding="utf-8")
    rows = data[data["estimator"] == estimator]
    if rows.size == 0:
        sys.exit(f"{path}: no evaluated keyframes of the {estimator}")
    return rows


def main(argv):
    if len(argv) not in (5, 6):
        sys.exit(__doc__)
    evaluation = read_evaluation(argv[1], "smoother")
    trajectory = np.loadtxt(argv[2], comments="#")
    truth = np.loadtxt(argv[3], delimiter=",", comments="#")
    title = argv[5] if len(argv) > 5 else ""
    other = read_evaluation(argv[1], "filter")
    attitude = np.stack([evaluation[f"err_att_{a}"] for a in "xyz"], 1)
    offset = attitude.mean(0)
    rest = attitude - offset
    print("smoother attitude error: mean about the body axes [deg] "
          + " ".join(f"{math.degrees(v):+.3f}" for v in offset)
          + f"; RMSE {math.degrees(np.sqrt((attitude ** 2).sum(1).mean())):.3f}"
          + f" deg, {math.degrees(np.sqrt((rest ** 2).sum(1).mean())):.3f} deg"
          + " without the mean")
    t0 = evaluation["t_ns"][0]
    seconds = (evaluation["t_ns"] - t0) * 1e-9

    fig = plt.figure(figsize=(13, 11))
    grid = fig.add_gridspec(4, 2)
    top = fig.add_subplot(grid[0:2, 0])
    top.plot(truth[:, 1], truth[:, 2], color="0.6", lw=2.5, label="ground truth")
    top.plot(trajectory[:, 1], trajectory[:, 2], color="tab:blue", lw=1,
             label="smoother")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.legend()
    top.set_title("trajectory (top view)")
    places = [grid[0, 1], grid[1, 1], grid[2, 0], grid[2, 1], grid[3, 0]]
    for (name, label, scale), place in zip(BLOCKS, places):
        ax = fig.add_subplot(place)
        for axis, color in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
            error = evaluation[f"err_{name}_{axis}"] * scale
            sigma = evaluation[f"sigma_{name}_{axis}"] * scale
            ax.plot(seconds, error, color=color, lw=0.8, label=axis)
            if np.all(np.isfinite(sigma)):
                ax.plot(seconds, 3 * sigma, color=color, lw=0.6, ls=":")
                ax.plot(seconds, -3 * sigma, color=color, lw=0.6, ls=":")
            if name == "pos":
                ax.plot((other["t_ns"] - t0) * 1e-9,
                        other[f"err_{name}_{axis}"] * scale, color=color,
                        lw=0.6, ls="--")
        ax.set_ylabel(label)
        ax.set_xlabel("time [s]")
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    ax = fig.add_subplot(grid[3, 1])
    norm = np.sqrt(sum(evaluation[f"err_pos_{a}"] ** 2 for a in "xyz"))
    ax.plot(seconds, norm, color="tab:blue", label="smoother")
    if other.size:
        other_norm = np.sqrt(sum(other[f"err_pos_{a}"] ** 2 for a in "xyz"))
        ax.plot((other["t_ns"] - t0) * 1e-9, other_norm, color="tab:orange",
                label="forward filter")
    ax.set_ylabel("|position error| [m]")
    ax.set_xlabel("time [s]")
    ax.legend(fontsize=7)
    fig.suptitle(title + " (errors against the ground truth, 3-sigma dotted)")
    fig.tight_layout()
    save_figure(fig, argv[4])


if __name__ == "__main__":
    main(sys.argv)
