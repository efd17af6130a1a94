"""lieslam: state estimation on matrix Lie groups, on Ceres.

The groups (SO2, SE2, SO3, SE3, SE23, ExtendedPoseBias) with numpy arrays in
the project's storage and tangent order; the g2o pose-graph solve
(optimize_g2o) with the options of `lieslam pgo`; batch SLAM (slam) on logs
(read_log) and simulated data (simulate, simulate_continuous,
simulate_gyro_velocity) with the options of `lieslam slam`, per sample or on
keyframes (keyframes=, preintegration=); IMU preintegration (ImuNoiseDensity,
ImuPreintegration, ForsterPreintegration, noise_density_of); and the Monte
Carlo noise sweeps (montecarlo) of `lieslam montecarlo`, read back as numpy
record arrays; the SE(3) filters
(Se3Filter) and `lieslam filter`'s pass over a log (filter_log; the Section 4.2
stereo filters over a gyro_velocity log: stereo_filter_log); recorded IMU
folders in the ASL layout (read_recording), fixes drawn from their ground
truth (draw_fixes) and their solve with fixes on keyframes
(solve_recording).
"""
import os
from typing import Any, NamedTuple, Optional

import numpy as np

from ._lieslam import (SE2, SE3, SE23, SO2, SO3, Accuracy, Certificate,
                       ExtendedPoseBias, FilterLogResult, Se3Filter,
                       filter_log, PseudoMeasurementNoise, StereoCamera,
                       StereoFilterResult,
                       stereo_filter_log,
                       GyroVelocityDataset, GyroVelocitySlamResult,
                       ImuDataset, ImuSlamResult, InputError, MonteCarloRun,
                       ForsterPreintegration, ImuKeyframeSlamResult,
                       ImuNoiseDensity, ImuPreintegration, noise_density_of,
                       simulate_continuous,
                       PoseGraphResult, Start, __version__, montecarlo_merge,
                       optimize_g2o, read_log, run_montecarlo, simulate,
                       simulate_gyro_velocity, slam, read_recording,
                       draw_fixes, solve_recording)


class MonteCarloResult(NamedTuple):
    """A Monte Carlo run read back: one record per trial row (trials.csv:
    sweep, level_index, level, trial, approach, jacobians, final_cost,
    iterations, converged, the RMSEs, nees, time_s) and per summary row
    (summary.csv; None until the run has finished)."""
    out: str
    run: MonteCarloRun
    trials: "np.recarray[Any, Any]"
    summary: Optional["np.recarray[Any, Any]"]


def read_csv_records(path: str) -> "np.recarray[Any, Any]":
    """A CSV file with a header line as a numpy record array (text columns as
    str, empty numeric fields as nan)."""
    records = np.genfromtxt(path, delimiter=",", names=True, dtype=None,
                            encoding="utf-8", ndmin=1)
    return np.rec.array(records, copy=False)


def montecarlo(out: str, **options: Any) -> MonteCarloResult:
    """Runs `lieslam montecarlo` into the folder `out` (run_montecarlo's
    options) and reads its trials and summary as record arrays."""
    run = run_montecarlo(out, **options)
    summary_path = os.path.join(out, "summary.csv")
    summary = read_csv_records(summary_path) if run.finished else None
    return MonteCarloResult(out, run,
                            read_csv_records(os.path.join(out, "trials.csv")),
                            summary)


__all__ = ["SO2", "SE2", "SO3", "SE3", "SE23", "ExtendedPoseBias",
           "InputError", "PoseGraphResult", "Certificate", "optimize_g2o", "ImuDataset",
           "GyroVelocityDataset", "Accuracy", "Start", "ImuSlamResult",
           "GyroVelocitySlamResult", "read_log", "simulate",
           "simulate_continuous", "simulate_gyro_velocity", "slam",
           "ImuKeyframeSlamResult", "ImuNoiseDensity", "ImuPreintegration",
           "ForsterPreintegration", "noise_density_of", "MonteCarloRun",
           "MonteCarloResult", "run_montecarlo", "montecarlo",
           "montecarlo_merge", "read_csv_records", "Se3Filter",
           "FilterLogResult", "filter_log", "PseudoMeasurementNoise", "StereoCamera",
           "StereoFilterResult", "stereo_filter_log", "read_recording",
           "draw_fixes", "solve_recording", "__version__"]
