// The harness of `lieslam bench-keyframes`: the per-sample batch and the
// keyframe solves (left-invariant, right-invariant, Forster) on the same
// simulated logs, timed in one run with the repeats interleaved, and their
// accuracy at the keyframe states over several trials; and the long-run
// figure (preintegrating every sample, building and solving the keyframe
// problem) for the scale benchmark.
#ifndef LIESLAM_BENCH_KEYFRAME_BENCHMARK_H_
#define LIESLAM_BENCH_KEYFRAME_BENCHMARK_H_

#include <functional>
#include <string>
#include <vector>

#include "lieslam/imu/keyframes.h"
#include "lieslam/solver/solve.h"

namespace lieslam {

struct KeyframeBenchOptions {
  int approach = 1;
  imu::KeyframeSchedule schedule;
  int repeats = 5;  // timed solves of the first trial's log, per formulation
  int trials = 1;   // logs whose accuracy is averaged
  SolveOptions solve;
};

// One formulation: "per-sample" or a preintegrated error's name.
struct FormulationResult {
  std::string name;
  int states = 0;
  int iterations = 0;      // first trial
  double final_cost = 0.0; // first trial
  // Whole solve (problem built, start computed, solved) on the first trial:
  // median, min and max over the repeats, s.
  double median_seconds = 0.0;
  double min_seconds = 0.0;
  double max_seconds = 0.0;
  // Means over the trials of each trial's RMSE at the keyframe states.
  Accuracy mean_accuracy;
  int converged_trials = 0;
};

// `make(trial)` gives the log of trial 0, 1, ...; each must have ground
// truth. Rows: per-sample, then left, right, forster.
std::vector<FormulationResult> RunKeyframeBench(
    const std::function<imu::Dataset(int)>& make,
    const KeyframeBenchOptions& options);

struct KeyframeScaleResult {
  int samples = 0;
  int keyframes = 0;
  int measurements = 0;
  // Medians over the repeats, s: preintegrating every sample, the whole
  // problem build (preintegration included), the start, the solve, and all
  // of it.
  double preintegration = 0.0;
  double build = 0.0;
  double start = 0.0;
  double solve = 0.0;
  double total = 0.0;
  int iterations = 0;
  Accuracy accuracy;
};

KeyframeScaleResult RunKeyframeScale(const imu::Dataset& data,
                                     const imu::KeyframeOptions& keyframes,
                                     const SolveOptions& solve, int repeats);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_KEYFRAME_BENCHMARK_H_
