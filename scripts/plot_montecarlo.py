#!/usr/bin/python3
"""Figures of a lieslam montecarlo run (docs/MONTE_CARLO.md), like thesis
Figures 5.2 to 5.6: for each sweep, the mean RMSE of every state against the
noise level, one line per approach and Jacobian mode, and the percentage of
trials converged against the iteration at the sweep's highest level, and
(for runs with --nees) the average NEES against the level.

Usage: scripts/plot_montecarlo.py DIR   (writes DIR/<sweep>_rmse.png and
DIR/<sweep>_convergence.png, DIR/<sweep>_nees.png; needs Debian's python3-matplotlib)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

STATES = [
    ("attitude_deg", "attitude RMSE [deg]"),
    ("velocity", "velocity RMSE [m/s]"),
    ("position", "position RMSE [m]"),
    ("gyro_bias", "gyro bias RMSE [rad/s]"),
    ("accel_bias", "accel. bias RMSE [m/s$^2$]"),
    ("landmark", "landmark RMSE [m]"),
]
LEVEL_LABELS = {
    "gyro": "gyro noise $s_g$ [rad/s]",
    "accel": "accelerometer noise $s_a$ [m/s$^2$]",
    "gyro_bias": "gyro bias noise $s_{bg}$ [rad/s$^2$]",
    "accel_bias": "accel. bias noise $s_{ba}$ [m/s$^3$]",
    "landmark": "landmark noise $s_y$ [m]",
}


def save_figure(fig, path):
    """Writes the PNG to a temporary file beside `path` and renames it, so that
    an interrupted run never leaves a half-written figure."""
    temporary = f"{path}.tmp.{os.getpid()}"
    try:
        fig.savefig(temporary, dpi=80, format="png")
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def line_style(jacobians):
    return "-" if jacobians == "exact" else "--"


def line_width(approach):
    """Approaches 4 to 6 often coincide with 1 to 3 (docs/MONTE_CARLO.md,
    "Equivalent approaches"): thin lines over thick ones keep both visible."""
    return 2.6 if approach <= 3 else 1.0


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_montecarlo.py DIR")
    directory = sys.argv[1]
    path = os.path.join(directory, "summary.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_montecarlo.py: {path}: {e.strerror}")
    sweeps = sorted({r["sweep"] for r in rows}, key=list(LEVEL_LABELS).index)
    for sweep in sweeps:
        sweep_rows = [r for r in rows if r["sweep"] == sweep]
        series = sorted({(int(r["approach"]), r["jacobians"]) for r in sweep_rows})

        fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
        for ax, (state, label) in zip(axes.flat, STATES):
            for approach, jacobians in series:
                points = sorted(
                    (float(r["level"]), float(r[f"mean_rmse_{state}"]))
                    for r in sweep_rows
                    if int(r["approach"]) == approach and r["jacobians"] == jacobians
            and r["mean_nees"] not in ("", "nan", "-nan"))
                ax.plot(*zip(*points), line_style(jacobians), marker=".",
                        color=f"C{approach - 1}", linewidth=line_width(approach),
                        label=f"A{approach} {jacobians}")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel(LEVEL_LABELS[sweep])
        axes[0][0].legend(fontsize=7, ncol=2)
        fig.suptitle(f"lieslam montecarlo: mean RMSE against {sweep} noise")
        fig.tight_layout()
        save_figure(fig, os.path.join(directory, f"{sweep}_rmse.png"))
        plt.close(fig)

        top = max(float(r["level"]) for r in sweep_rows)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        # Stop the axis a little after the last series reaches its final value.
        last_change = 0
        for approach, jacobians in series:
            row = next(r for r in sweep_rows
                       if int(r["approach"]) == approach
                       and r["jacobians"] == jacobians and float(r["level"]) == top)
            columns = sorted((int(k.rsplit("_", 1)[1]), float(v)) for k, v in row.items()
                             if k.startswith("converged_pct_by_iteration_"))
            final = columns[-1][1]
            last_change = max(last_change,
                              next(i for i, v in columns if v == final))
            ax.step(*zip(*columns), line_style(jacobians), where="post",
                    color=f"C{approach - 1}", linewidth=line_width(approach), label=f"A{approach} {jacobians}")
        ax.set_xlabel("iteration")
        ax.set_ylabel("trials converged [%]")
        ax.set_xlim(0, last_change + 3)
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        ax.set_title(f"convergence at {sweep} noise {top:g}")
        fig.tight_layout()
        save_figure(fig, os.path.join(directory, f"{sweep}_convergence.png"))
        plt.close(fig)

        plot_nees(directory, sweep, sweep_rows, series)


def plot_nees(directory, sweep, sweep_rows, series):
    """Average NEES of the final state against the level, with its 95% band."""
    if all(r["mean_nees"] in ("", "nan", "-nan") for r in sweep_rows):
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for approach, jacobians in series:
        points = sorted(
            (float(r["level"]), float(r["mean_nees"]), float(r["nees_lower_95"]),
             float(r["nees_upper_95"]))
            for r in sweep_rows
            if int(r["approach"]) == approach and r["jacobians"] == jacobians
            and r["mean_nees"] not in ("", "nan", "-nan"))
        levels, nees, lower, upper = zip(*points)
        ax.plot(levels, nees, line_style(jacobians), marker=".",
                color=f"C{approach - 1}", linewidth=line_width(approach), label=f"A{approach} {jacobians}")
    ax.fill_between(levels, lower, upper, color="gray", alpha=0.2,
                    label="95% bounds")
    ax.set_yscale("log")
    ax.set_xlabel(LEVEL_LABELS[sweep])
    ax.set_ylabel("average NEES of the final state [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(f"consistency against {sweep} noise (15 DOF)")
    fig.tight_layout()
    save_figure(fig, os.path.join(directory, f"{sweep}_nees.png"))
    plt.close(fig)


if __name__ == "__main__":
    main()
