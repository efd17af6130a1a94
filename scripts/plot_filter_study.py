#!/usr/bin/python3
"""Figures of a lieslam filter-study sweep, like thesis Figures 4.4 to 4.12 and
4.16 to 4.19: for each pair (an invariant filter and its MEKF), the mean
attitude and position RMSE against the level with the band holding the middle
80% of the trials, and the mean MEKF-minus-filter difference with its 80%
band (positive: the invariant filter did better).

Usage: scripts/plot_filter_study.py DIR [XLABEL]   (reads DIR/trials.csv,
writes DIR/<filter>.png; needs Debian's python3-matplotlib)
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

# Each invariant filter (own initialization) and the MEKF it is compared with.
PAIRS = {"LIEKF": "MEKF-L", "RIEKF": "MEKF-R", "RIEKF (bias)": "MEKF (bias)"}


def quantile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def band(values):
    return (sum(values) / len(values), quantile(values, 0.1), quantile(values, 0.9))


def save_figure(fig, path):
    """Renames a finished temporary file onto `path`: never half a figure."""
    temporary = f"{path}.tmp.{os.getpid()}"
    try:
        fig.savefig(temporary, dpi=80, format="png")
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: plot_filter_study.py DIR [XLABEL]")
    directory = sys.argv[1]
    xlabel = sys.argv[2] if len(sys.argv) == 3 else "noise level"
    path = os.path.join(directory, "trials.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_filter_study.py: {path}: {e.strerror}")
    # (filter, level_index) -> trial -> (attitude, position); level_index -> level
    runs = defaultdict(dict)
    levels = {}
    for r in rows:
        key = (r["filter"], int(r["level_index"]))
        runs[key][int(r["trial"])] = (float(r["attitude_rmse"]), float(r["position_rmse"]))
        levels[int(r["level_index"])] = float(r["level"])
    indices = sorted(levels)
    x = [levels[i] for i in indices]
    for invariant, mekf in PAIRS.items():
        if (invariant, indices[0]) not in runs:
            continue
        fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
        for column, (state, unit) in enumerate((("attitude", "rad"), ("position", "m"))):
            for name, color in ((mekf, "tab:red"), (invariant, "tab:blue")):
                stats = [band([v[column] for v in runs[(name, i)].values()]) for i in indices]
                axes[0, column].plot(x, [s[0] for s in stats], color=color, label=name)
                axes[0, column].fill_between(x, [s[1] for s in stats], [s[2] for s in stats],
                                             color=color, alpha=0.2)
            stats = [band([runs[(mekf, i)][t][column] - runs[(invariant, i)][t][column]
                           for t in runs[(invariant, i)]]) for i in indices]
            axes[1, column].plot(x, [s[0] for s in stats], color="k")
            axes[1, column].fill_between(x, [s[1] for s in stats], [s[2] for s in stats],
                                         color="k", alpha=0.2)
            axes[1, column].axhline(0.0, color="gray", linewidth=0.5)
            axes[0, column].set_ylabel(f"mean {state} RMSE [{unit}]")
            axes[1, column].set_ylabel(f"{mekf} - {invariant} [{unit}]")
            axes[1, column].set_xlabel(xlabel)
        axes[0, 0].legend()
        fig.suptitle(f"{invariant} against {mekf}: means and 80% bands")
        fig.tight_layout()
        name = invariant.replace(" ", "_").replace("(", "").replace(")", "")
        save_figure(fig, os.path.join(directory, f"{name}.png"))
        plt.close(fig)


if __name__ == "__main__":
    main()
