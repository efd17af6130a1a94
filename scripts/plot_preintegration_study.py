#!/usr/bin/python3
"""Figures of a lieslam preintegration-study run: the mean NEES of the
left-invariant, right-invariant and Forster preintegrated errors against the
level, for the 9-dof motion error and the 15-dof residual, with the two-sided
99% band of the mean of N chi-squared draws shaded.

Usage: scripts/plot_preintegration_study.py DIR [OTHER_DIR LABEL]...
Reads DIR/noise.csv and DIR/interval.csv (whichever exist) and writes
DIR/noise_nees.png and DIR/interval_nees.png. Each OTHER_DIR LABEL pair adds
that run's curves of the same sweep, dashed, named LABEL (e.g. the interval
sweep at 10x the noise). Needs Debian's python3-matplotlib.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

FORMS = (("left", "tab:blue", "left-invariant"),
         ("right", "tab:green", "right-invariant"),
         ("forster", "tab:red", "Forster"))
XLABEL = {"noise": "noise densities (x nominal)", "interval": "keyframe interval [s]"}
LINESTYLES = ("-", "--", ":", "-.")


def save_figure(fig, path):
    """Renames a finished temporary file onto `path`: never half a figure."""
    temporary = f"{path}.tmp.{os.getpid()}"
    try:
        fig.savefig(temporary, dpi=80, format="png")
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows, form, column):
    picked = sorted((int(r["level_index"]), float(r["level"]), float(r[column]))
                    for r in rows if r["formulation"] == form)
    return [p[1] for p in picked], [p[2] for p in picked]


def describe(rows, sweep):
    r = rows[0]
    if sweep == "noise":
        return f"interval {float(r['interval']):g} s"
    return f"noise x{float(r['density_scale']):g}"


def plot_sweep(sweep, runs, out_path):
    """runs: [(label, rows)], the first the main run."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
    for axis, dof in zip(axes, (9, 15)):
        rows = runs[0][1]
        x, low = series(rows, "left", f"band{dof}_low")
        _, high = series(rows, "left", f"band{dof}_high")
        axis.fill_between(x, low, high, color="gray", alpha=0.25,
                          label=f"99% band of the mean ({rows[0]['trials']} trials)")
        axis.axhline(dof, color="gray", linewidth=0.6)
        values = []
        for (label, run_rows), style in zip(runs, LINESTYLES):
            for form, color, name in FORMS:
                x, y = series(run_rows, form, f"mean_nees{dof}")
                values += y
                # Right on top of left (the two NEES are one number at the
                # true bias): draw it thinner, with markers, to keep both visible.
                width = 1.2 if form == "right" else 2.0
                marker = "x" if form == "right" else "o"
                axis.plot(x, y, color=color, linestyle=style, linewidth=width,
                          marker=marker, markersize=5,
                          label=f"{name}, {label or describe(run_rows, sweep)}")
        axis.set_xscale("log")
        if max(values + [dof]) / min(values + [dof]) > 10:
            axis.set_yscale("log")
        axis.set_xlabel(XLABEL[sweep])
        axis.set_ylabel(f"mean NEES ({dof}-dof, expected {dof})")
        axis.set_title(f"{'motion error' if dof == 9 else 'motion + bias residual'}, "
                       f"{dof} dof")
        axis.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    rows_of_legend = (len(labels) + 3) // 4
    fig.suptitle(f"Preintegration consistency, {sweep} sweep")
    fig.tight_layout(rect=(0, 0.045 * rows_of_legend + 0.02, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    save_figure(fig, out_path)
    plt.close(fig)


def main():
    args = sys.argv[1:]
    if not args or len(args) % 2 != 1:
        sys.exit("usage: plot_preintegration_study.py DIR [OTHER_DIR LABEL]...")
    directory = args[0]
    others = list(zip(args[1::2], args[2::2]))
    plotted = 0
    for sweep in ("noise", "interval"):
        path = os.path.join(directory, f"{sweep}.csv")
        if not os.path.exists(path):
            continue
        try:
            runs = [("", read_rows(path))]
            for other, label in others:
                other_path = os.path.join(other, f"{sweep}.csv")
                if os.path.exists(other_path):
                    runs.append((label, read_rows(other_path)))
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"plot_preintegration_study.py: {path}: {e}")
        if not runs[0][1]:
            sys.exit(f"plot_preintegration_study.py: {path}: no rows")
        plot_sweep(sweep, runs, os.path.join(directory, f"{sweep}_nees.png"))
        plotted += 1
    if plotted == 0:
        sys.exit(f"plot_preintegration_study.py: {directory}: no noise.csv or interval.csv")


if __name__ == "__main__":
    main()
