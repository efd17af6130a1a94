// The outlier benchmark behind `lieslam bench-robust`: pose graphs with
// wrong loop closures injected by lieslam/pgo/corrupt.h, solved by plain
// least squares, the Huber and Cauchy losses and graduated non-convexity
// (lieslam/pgo/gnc.h), each scored against the outlier-free solution.
//
// Per trial (file, fraction, seed, method): the inlier precision and recall
// over the loop closures (an edge is reported an inlier when GNC kept it, or
// for the losses when its chi2 at the solution is within its threshold), the
// RMS of the pose positions' differences from the outlier-free plain
// solution (the same gauge, so no alignment) as a fraction of the graph's
// diameter (the largest distance between two poses of that solution), and
// the time (initialization and solve).
#ifndef LIESLAM_BENCH_ROBUST_BENCHMARK_H_
#define LIESLAM_BENCH_ROBUST_BENCHMARK_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lieslam/pgo/corrupt.h"

namespace lieslam {

struct RobustBenchmarkOptions {
  std::vector<double> fractions = {0.1, 0.3, 0.5};
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  // none | huber | cauchy | gnc_tls | gnc_gm.
  std::vector<std::string> methods = {"none", "huber", "cauchy", "gnc_tls",
                                      "gnc_gm"};
  CorruptionMode mode = CorruptionMode::kAdd;
  // GNC keeps the odometry at weight 1 (and starts from its chain).
  bool known_odometry = true;
  // The edges' inlier thresholds (GNC and the losses' reports).
  double inlier_probability = 0.99;
  // Levenberg-Marquardt iterations of the plain and robust-loss solves.
  int max_iterations = 100;
  // Timed runs of the outlier-free solve (median).
  int reference_runs = 5;
};

struct RobustTrial {
  std::string file;
  double fraction = 0;
  std::uint64_t seed = 0;
  std::string method;
  int loop_closures = 0;  // in the corrupted graph
  int outliers = 0;
  double precision = 0;
  double recall = 0;
  double rms = 0;       // m
  double diameter = 0;  // m, of the outlier-free solution
  double time = 0;      // s
  double reference_time = 0;  // s, median outlier-free solve
  bool converged = false;
  std::string error;  // the solve threw (nothing else is valid)
};

// Runs every trial of `path`, calling `done` after each.
std::vector<RobustTrial> RunRobustBenchmark(
    const std::string& path, const RobustBenchmarkOptions& options,
    const std::function<void(const RobustTrial&)>& done);

// "file,fraction,seed,method,..." and one line per trial.
std::string RobustTrialHeader();
std::string RobustTrialLine(const RobustTrial& trial);

// A Markdown table with a row per (file, fraction, method): mean precision
// and recall, mean and largest RMS / diameter, the trials under 1% of the
// diameter, and the median time over the median outlier-free solve.
std::string RobustSummaryTable(const std::vector<RobustTrial>& trials);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_ROBUST_BENCHMARK_H_
