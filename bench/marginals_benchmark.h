// The marginal-covariance benchmark behind `lieslam bench-marginals`: on a
// solved problem, the selected inversion of lieslam/solver/marginals.h end
// to end and by stage (medians of `runs`), beside the problem's own solve
// and, with reference runs, ceres::Covariance (SPARSE_QR, the algorithm the
// library used before) on the same blocks, with the largest differences
// between the two.
#ifndef LIESLAM_BENCH_MARGINALS_BENCHMARK_H_
#define LIESLAM_BENCH_MARGINALS_BENCHMARK_H_

#include <ceres/problem.h>

#include <string>
#include <vector>

namespace lieslam {

struct MarginalsBenchmarkOptions {
  int runs = 5;
  // 0: no ceres::Covariance reference.
  int reference_runs = 0;
  int threads = 1;
};

struct MarginalsBenchmarkRow {
  std::string problem;
  int blocks = 0;     // covariance blocks asked for
  int variables = 0;  // tangent dimension of all variable blocks
  double nonzeros_in_factor = 0;
  // Seconds; medians over the runs.
  double solve = 0;  // the problem's solve, once (0: not solved)
  double total = 0;  // CovarianceBlocks end to end
  double jacobian = 0;  // of which: Problem::Evaluate and J^T J
  double analyze = 0;
  double factorize = 0;
  double invert = 0;
  double extract = 0;
  double reference = 0;  // ceres::Covariance (0: not run)
  // Against the reference: the largest |a - b| / |b| over diagonal entries,
  // and the largest |a - b| / max|block| over the other entries.
  double diagonal_difference = 0;
  double off_diagonal_difference = 0;
};

// The benchmark of `blocks` (variable blocks of `problem`, at its solution).
MarginalsBenchmarkRow BenchmarkMarginals(
    const std::string& name, ceres::Problem& problem,
    const std::vector<const double*>& blocks, double solve_seconds,
    const MarginalsBenchmarkOptions& options);

// The problems: a gyro-velocity log (every pose, landmarks known or
// estimated), a g2o pose graph (every variable vertex, default pgo options),
// and the simulated IMU scenario of `states` states (every state; solved
// from dead reckoning, or at the truth when `solve` is false, which has the
// same sparsity and costs the same).
MarginalsBenchmarkRow BenchmarkGyroVelocityLog(
    const std::string& path, bool estimated_landmarks,
    const MarginalsBenchmarkOptions& options);
MarginalsBenchmarkRow BenchmarkPoseGraphFile(
    const std::string& path, const MarginalsBenchmarkOptions& options);
MarginalsBenchmarkRow BenchmarkImuScenario(
    int states, bool solve, const MarginalsBenchmarkOptions& options);

// Fixed-width table header and line.
std::string MarginalsTableHeader();
std::string MarginalsTableLine(const MarginalsBenchmarkRow& row);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_MARGINALS_BENCHMARK_H_
