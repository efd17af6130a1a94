#!/usr/bin/python3
"""Filters against the batch on one gyro_velocity log (thesis Section 4.2 on
the data `lieslam slam` solves): runs `lieslam filter` with each of the four
stereo filters and `lieslam slam --init=filter` with known and with estimated
landmarks over the same poses, and prints one Markdown table of their
accuracy against the ground truth (attitude and position RMSE and max, the
share of per-axis errors inside 3 sigma) and time (the filter's pass; the
batch's start plus solve, its marginals apart).

Usage: scripts/filter_vs_batch.py LOG [--window K1:K2] [--lieslam BINARY]
"""
import argparse
import re
import subprocess
import sys

FILTERS = ["mekf-c", "riekf-c", "mekf-rl", "riekf-rl"]
ACCURACY = re.compile(
    r"^estimate:\s+attitude RMSE\s+(\S+) deg, max\s+(\S+) deg; position RMSE\s+(\S+) m, "
    r"max\s+(\S+) m; (\S+)% of per-axis errors within 3 sigma", re.M)


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"filter_vs_batch.py: {' '.join(command)} failed:\n{result.stderr}")
    return result.stdout


def accuracy(out, command):
    match = ACCURACY.search(out)
    if match is None:
        sys.exit(f"filter_vs_batch.py: no accuracy line from {' '.join(command)} "
                 "(does the log have ground truth?)")
    return [float(v) for v in match.groups()]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("log")
    parser.add_argument("--window", default="")
    parser.add_argument("--lieslam", default="build/lieslam")
    args = parser.parse_args()
    window = [f"--window={args.window}"] if args.window else []
    rows = []
    for name in FILTERS:
        command = [args.lieslam, "filter", f"--data={args.log}", f"--filter={name}"] + window
        out = run(command)
        seconds = float(re.search(r", (\S+) ms$", out, re.M).group(1)) / 1e3
        rows.append((name.upper(), accuracy(out, command), seconds))
    for landmarks in ("known", "estimated"):
        command = [args.lieslam, "slam", f"--data={args.log}", "--init=filter",
                   f"--landmarks={landmarks}"] + window
        out = run(command)
        start = float(re.search(r"start filter \((\S+) s\)", out).group(1))
        solve = float(re.search(r"^cost .* after \d+ iterations \(.*\), (\S+) s$", out,
                                re.M).group(1))
        rows.append((f"batch, {landmarks} landmarks", accuracy(out, command),
                     start + solve))
    print(f"| estimator ({args.window or 'whole log'}) | attitude RMSE [deg] | "
          "attitude max [deg] | position RMSE [m] | position max [m] | "
          "inside 3 sigma | time [s] |")
    print("|---|---|---|---|---|---|---|")
    for name, (att, att_max, pos, pos_max, inside), seconds in rows:
        print(f"| {name} | {att:.3f} | {att_max:.2f} | {pos:.4f} | {pos_max:.4f} | "
              f"{inside:.2f}% | {seconds:.4f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
