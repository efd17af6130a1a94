#!/usr/bin/python3
"""Plots an estimated trajectory against the ground truth.

    /usr/bin/python3 scripts/plot_trajectory.py EST.tum TRUTH.tum \
        [--sigmas SIGMAS.csv] [--label NAME] [--also NAME=OTHER.tum ...] -o OUT.png

EST.tum and TRUTH.tum: TUM trajectories ("t x y z qx qy qz qw", body-to-world,
as `lieslam slam --output/--truth_output` write them), matched line by line.
Left: top view (x, y) of both. Right: the six per-axis errors of the
estimate, attitude Log(C_hat^T C) about the body axes and position r - r_hat
along the world axes (the axes `lieslam slam` counts its 3-sigma share in,
the same for both perturbations), with the 3-sigma envelopes of SIGMAS.csv
(`lieslam slam --sigma_output`) when given. Each --also adds another
estimate of the same poses (`lieslam filter --output` beside the batch's)
to both sides, without its envelope. Needs Debian's
python3-matplotlib, python3-numpy and python3-scipy.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

COLOURS = ["tab:blue", "tab:green", "tab:purple", "tab:orange"]
AXES = ["attitude x [deg]", "attitude y [deg]", "attitude z [deg]",
        "position x [m]", "position y [m]", "position z [m]"]


def load_tum(path):
    data = np.loadtxt(path, ndmin=2)
    if data.shape[1] != 8:
        raise ValueError(f"{path}: expected 8 columns (t x y z qx qy qz qw)")
    return data


def load_sigmas(path):
    return np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)


def axis_errors(estimate, truth):
    """Attitude about the body axes and position along the world axes."""
    errors = []
    for e, t in zip(estimate, truth):
        c_hat = Rotation.from_quat(e[4:8]).as_matrix()
        c = Rotation.from_quat(t[4:8]).as_matrix()
        phi = Rotation.from_matrix(c_hat.T @ c).as_rotvec()
        errors.append(np.concatenate([phi, t[1:4] - e[1:4]]))
    return np.array(errors)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("estimate")
    parser.add_argument("truth")
    parser.add_argument("--sigmas", help="lieslam slam --sigma_output CSV")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    parser.add_argument("--title", default="")
    parser.add_argument("--label", default="estimate",
                        help="legend name of ESTIMATE")
    parser.add_argument("--also", action="append", default=[],
                        metavar="NAME=FILE.tum",
                        help="another estimate of the same poses")
    args = parser.parse_args()
    try:
        estimate = load_tum(args.estimate)
        truth = load_tum(args.truth)
        if estimate.shape != truth.shape:
            raise ValueError("estimate and truth have different lengths")
        others = []
        for item in args.also:
            name, equals, path = item.partition("=")
            if not equals or not name or not path:
                raise ValueError(f"--also {item}: expected NAME=FILE.tum")
            other = load_tum(path)
            if other.shape != truth.shape:
                raise ValueError(f"{path}: not the same poses as the truth")
            others.append((name, other))
        sigmas = None
        if args.sigmas:
            sigmas = load_sigmas(args.sigmas)
            if sigmas.shape != (len(estimate), 7):
                raise ValueError(f"{args.sigmas}: expected t and 6 sigmas per pose")
    except (OSError, ValueError) as e:
        print(f"plot_trajectory: {e}", file=sys.stderr)
        return 1
    errors = axis_errors(estimate, truth)
    time = estimate[:, 0] - estimate[0, 0]
    scale = np.array([180.0 / np.pi] * 3 + [1.0] * 3)

    figure = plt.figure(figsize=(13, 6.5))
    grid = figure.add_gridspec(3, 3, width_ratios=[1.4, 1, 1])
    top = figure.add_subplot(grid[:, 0])
    top.plot(truth[:, 1], truth[:, 2], "k-", lw=1.0, label="truth")
    top.plot(estimate[:, 1], estimate[:, 2], "r-", lw=0.8, label=args.label)
    other_errors = []
    for (name, other), colour in zip(others, COLOURS):
        top.plot(other[:, 1], other[:, 2], "-", color=colour, lw=0.8, label=name)
        other_errors.append((name, colour, axis_errors(other, truth)))
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(loc="best")
    top.set_title("top view" + (f": {args.title}" if args.title else ""))
    for axis in range(6):
        ax = figure.add_subplot(grid[axis % 3, 1 + axis // 3])
        ax.plot(time, errors[:, axis] * scale[axis], "r-", lw=0.6, label=args.label)
        for name, colour, other in other_errors:
            ax.plot(time, other[:, axis] * scale[axis], "-", color=colour, lw=0.6,
                    label=name)
        if sigmas is not None:
            envelope = 3.0 * sigmas[:, 1 + axis] * scale[axis]
            ax.fill_between(time, -envelope, envelope, color="0.8",
                            label="3 sigma")
            inside = np.mean(np.abs(errors[:, axis]) <= 3.0 * sigmas[:, 1 + axis])
            ax.set_title(f"{100 * inside:.1f}% inside 3 sigma", fontsize=9)
        ax.set_ylabel(AXES[axis])
        if axis % 3 == 2:
            ax.set_xlabel("time [s]")
        if axis == 0 and other_errors:
            ax.legend(loc="best", fontsize=7)
    figure.tight_layout()
    figure.savefig(args.output, dpi=80)
    return 0


if __name__ == "__main__":
    sys.exit(main())
