#!/usr/bin/python3
"""The largest and RMS position error of each estimator inside a time window
of a lieslam smoother run on a recorded folder (e.g. a fix outage).

Usage: scripts/recorded_gap_error.py EVALUATION.csv T1 T2
EVALUATION.csv is slam's --evaluation_output; the window is [T1, T2) seconds
after its first keyframe (the first fix). Needs Debian's python3-numpy.
"""
import sys

import numpy as np


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    data = np.genfromtxt(argv[1], delimiter=",", names=True, dtype=None,
                         encoding="utf-8")
    begin, end = float(argv[2]), float(argv[3])
    t0 = data["t_ns"].min()
    for estimator in dict.fromkeys(data["estimator"]):
        rows = data[data["estimator"] == estimator]
        seconds = (rows["t_ns"] - t0) * 1e-9
        inside = rows[(seconds >= begin) & (seconds < end)]
        if inside.size == 0:
            print(f"{estimator}: no keyframe in [{begin}, {end}) s")
            continue
        norm = np.sqrt(sum(inside[f"err_pos_{a}"] ** 2 for a in "xyz"))
        print(f"{estimator}: {inside.size} keyframes in [{begin}, {end}) s, "
              f"position error max {norm.max():.4f} m, RMS "
              f"{np.sqrt((norm ** 2).mean()):.4f} m")


if __name__ == "__main__":
    main(sys.argv)
