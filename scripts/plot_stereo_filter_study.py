#!/usr/bin/python3
"""Figures of the stereo filter studies of thesis Section 4.2.4 (lieslam
filter-study --sweep=stereo-attitude | stereo | stereo-real):

- a swept run (several levels, Figure 4.13): the mean attitude and position
  RMSE of each filter against the initial attitude sigma of P0 in degrees,
  with the band holding the middle 80% of the trials;
- a single-level run (Figures 4.14, 4.15): per filter the mean attitude and
  position RMSE with error bars holding 80% of the trials (10% to 90%).

Also writes DIR/shares.md: for every ordered pair of filters and each
level, the share of trials in which the first had the lower RMSE (the
thesis's "outperformed in N% of the trials").

Usage: scripts/plot_stereo_filter_study.py DIR OUT.png [TITLE]
(reads DIR/trials.csv; needs Debian's python3-matplotlib)
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

from plot_filter_study import band, save_figure  # noqa: E402  (same folder)

FILTERS = ["MEKF-C", "RIEKF-C", "MEKF-RL", "RIEKF-RL"]
COLOURS = {"MEKF-C": "tab:red", "RIEKF-C": "tab:blue", "MEKF-RL": "tab:orange",
           "RIEKF-RL": "tab:green"}
STATES = (("attitude", "rad"), ("position", "m"))


def shares_table(runs, indices, levels):
    lines = ["| level | filter | beats | attitude | position |", "|---|---|---|---|---|"]
    for i in indices:
        for a in FILTERS:
            for b in FILTERS:
                if a == b:
                    continue
                trials = runs[(a, i)]
                wins = [sum(trials[t][c] < runs[(b, i)][t][c] for t in trials) /
                        len(trials) for c in (0, 1)]
                lines.append(f"| {levels[i]:.4g} | {a} | {b} | {100 * wins[0]:.1f}% | "
                             f"{100 * wins[1]:.1f}% |")
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: plot_stereo_filter_study.py DIR OUT.png [TITLE]")
    directory, output = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) == 4 else ""
    path = os.path.join(directory, "trials.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_stereo_filter_study.py: {path}: {e.strerror}")
    runs = defaultdict(dict)  # (filter, level_index) -> trial -> (att, pos)
    levels = {}
    for r in rows:
        if r["filter"] not in FILTERS:
            sys.exit(f"plot_stereo_filter_study.py: {path}: not a stereo study "
                     f"(filter {r['filter']})")
        key = (r["filter"], int(r["level_index"]))
        runs[key][int(r["trial"])] = (float(r["attitude_rmse"]), float(r["position_rmse"]))
        levels[int(r["level_index"])] = float(r["level"])
    indices = sorted(levels)
    with open(os.path.join(directory, "shares.md"), "w") as f:
        f.write(shares_table(runs, indices, levels))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    if len(indices) > 1:
        x = [math.degrees(levels[i]) for i in indices]
        for column, (state, unit) in enumerate(STATES):
            for name in FILTERS:
                stats = [band([v[column] for v in runs[(name, i)].values()]) for i in indices]
                style = "-" if name.endswith("-RL") else "--"
                axes[column].plot(x, [s[0] for s in stats], style, color=COLOURS[name],
                                  label=name)
                axes[column].fill_between(x, [s[1] for s in stats], [s[2] for s in stats],
                                          color=COLOURS[name], alpha=0.12)
            axes[column].set_xlabel("initial attitude sigma of P0 [deg]")
            axes[column].set_ylabel(f"mean {state} RMSE [{unit}]")
            axes[column].set_yscale("log")
    else:
        i = indices[0]
        for column, (state, unit) in enumerate(STATES):
            for k, name in enumerate(FILTERS):
                mean, low, high = band([v[column] for v in runs[(name, i)].values()])
                axes[column].bar(k, mean, color=COLOURS[name], alpha=0.7)
                axes[column].errorbar(k, mean, yerr=[[mean - low], [high - mean]],
                                      color="k", capsize=6)
            axes[column].set_xticks(range(len(FILTERS)))
            axes[column].set_xticklabels(FILTERS)
            axes[column].set_ylabel(f"mean {state} RMSE [{unit}]")
    axes[0].legend() if len(indices) > 1 else None
    trials = len(next(iter(runs.values())))
    fig.suptitle(f"{title} ({trials} trials{' per level' if len(indices) > 1 else ''}; "
                 "bands and bars: 10% to 90% of the trials)")
    fig.tight_layout()
    save_figure(fig, output)
    plt.close(fig)


if __name__ == "__main__":
    main()
