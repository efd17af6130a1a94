#!/usr/bin/env python3
"""The Python package's overhead, measured against the C++ it calls.

1. SE(3) exp and log of N random elements: SE3.exp_many / SE3.log_many (numpy
   in, numpy out) against the C++ loops of `lieslam bench-groups` (the same
   component distribution, uniform in [-1, 1]): new result arrays against the
   C++ loops into fresh memory, and out= arrays against the loops into
   memory written before.
2. A pose-graph solve: lieslam.optimize_g2o against `lieslam pgo` on the same
   file, both the solve time each reports and the wall time of the whole call
   (the command's process, start-up included, against the Python call).

Each round runs the two sides back to back, so their ratio is measured on the
same machine state; the medians over the rounds are printed.

Usage: PYTHONPATH=build/python python3 scripts/bench_python.py \
           --binary build/lieslam --g2o FILE [--elements N --rounds R]
"""
import argparse
import re
import statistics
import subprocess
import time
from typing import Dict, List, Tuple

import numpy as np
import numpy.typing as npt

import lieslam

Array = npt.NDArray[np.float64]


def cpp_loops(binary: str, elements: int, repeats: int) -> Dict[str, float]:
    out = subprocess.run([binary, "bench-groups", f"--elements={elements}",
                          f"--repeats={repeats}"], check=True,
                         capture_output=True, text=True).stdout
    seconds = {}
    for name in ("exp", "log"):
        for fresh, key in (("", name), (", fresh output", name + " new")):
            match = re.search(rf"{name} loop{fresh}: .* median ([0-9.]+) s", out)
            assert match is not None, out
            seconds[key] = float(match.group(1))
    return seconds


def python_calls(tangents: Array, repeats: int) -> Dict[str, float]:
    times: Dict[str, List[float]] = {"exp": [], "log": [], "exp new": [],
                                     "log new": []}
    storage_out = np.empty((len(tangents), 7))
    log_out = np.empty((len(tangents), 6))
    for _ in range(repeats):
        start = time.perf_counter()
        storage = lieslam.SE3.exp_many(tangents)
        times["exp new"].append(time.perf_counter() - start)
        start = time.perf_counter()
        logs = lieslam.SE3.log_many(storage)
        times["log new"].append(time.perf_counter() - start)
        del storage, logs
        start = time.perf_counter()
        lieslam.SE3.exp_many(tangents, out=storage_out)
        times["exp"].append(time.perf_counter() - start)
        start = time.perf_counter()
        lieslam.SE3.log_many(storage_out, out=log_out)
        times["log"].append(time.perf_counter() - start)
    return {key: statistics.median(values) for key, values in times.items()}


def cli_pgo(binary: str, path: str) -> Tuple[float, float]:
    start = time.perf_counter()
    out = subprocess.run([binary, "pgo", path], check=True,
                         capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    match = re.search(r"^time: total ([0-9.]+) s", out, re.MULTILINE)
    assert match is not None, out
    solve = float(match.group(1))
    return solve, wall


def python_pgo(path: str) -> Tuple[float, float]:
    start = time.perf_counter()
    result = lieslam.optimize_g2o(path)
    wall = time.perf_counter() - start
    return result.solve_time, wall


def main() -> None:
    parser = argparse.ArgumentParser(description="the Python package's "
                                     "overhead against the C++")
    parser.add_argument("--binary", required=True)
    parser.add_argument("--g2o", required=True)
    parser.add_argument("--elements", type=int, default=1000000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()

    rng = np.random.default_rng(1)
    tangents = rng.uniform(-1.0, 1.0, size=(args.elements, 6))
    ratios: Dict[str, List[float]] = {}
    for round_index in range(args.rounds):
        cpp = cpp_loops(args.binary, args.elements, args.repeats)
        py = python_calls(tangents, args.repeats)
        for name in cpp:
            ratios.setdefault(name, []).append(py[name] / cpp[name])
            print(f"round {round_index}: SE3 {name} of {args.elements}: "
                  f"C++ loop {cpp[name]:.4f} s, Python {py[name]:.4f} s, "
                  f"ratio {py[name] / cpp[name]:.3f}")
    for name, values in ratios.items():
        print(f"SE3 {name}: median ratio Python / C++ "
              f"{statistics.median(values):.3f} over {args.rounds} rounds "
              f"(range {min(values):.3f} to {max(values):.3f})")

    python_pgo(args.g2o)  # first touch of the file and the allocator
    solve_ratios, wall_ratios = [], []
    for round_index in range(args.rounds):
        cli_solve, cli_wall = cli_pgo(args.binary, args.g2o)
        py_solve, py_wall = python_pgo(args.g2o)
        solve_ratios.append(py_solve / cli_solve)
        wall_ratios.append(py_wall / cli_wall)
        print(f"round {round_index}: pgo solve CLI {cli_solve:.4f} s, Python "
              f"{py_solve:.4f} s; whole call CLI {cli_wall:.4f} s, Python "
              f"{py_wall:.4f} s")
    print(f"pgo: median ratio Python / CLI, solve "
          f"{statistics.median(solve_ratios):.4f}, whole call "
          f"{statistics.median(wall_ratios):.4f} over {args.rounds} rounds")


if __name__ == "__main__":
    main()
