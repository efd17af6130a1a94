// lieslam bench-marginals: the marginal covariances of solved problems by
// selected inversion (bench/marginals_benchmark.h), medians of --repeats,
// beside each problem's solve, the stage times (J^T J, factorization,
// selected inversion) and, with --reference_runs, ceres::Covariance
// (SPARSE_QR) on the same blocks and the largest differences from it.
// Problems: --data (a gyro-velocity log, known and estimated landmarks),
// --g2o (comma-separated pose graphs), --imu_states (comma-separated
// lengths of the simulated IMU scenario, at the truth; --imu_solve solves
// them first).
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/marginals_benchmark.h"
#include "lieslam/solver/blas.h"

DEFINE_string(g2o, "",
              "bench-marginals, bench-robust: comma-separated g2o files");
DEFINE_string(imu_states, "",
              "bench-marginals: comma-separated lengths of the IMU scenario");
DEFINE_bool(imu_solve, false,
            "bench-marginals: solve the IMU scenarios from dead reckoning "
            "(else the marginals are taken at the truth)");
DEFINE_int32(reference_runs, 0,
             "bench-marginals: timed ceres::Covariance runs (0: none)");

namespace lieslam::app {
namespace {

int RunBenchMarginalsCommand(int argc, char** /*argv*/) {
  if (argc != 1) {
    std::fprintf(stderr, "usage: lieslam bench-marginals [--data=LOG] "
                         "[--g2o=A,B] [--imu_states=N,M] [--flags]\n");
    return kExitUsage;
  }
  MarginalsBenchmarkOptions options;
  options.runs = FLAGS_repeats;
  options.reference_runs = FLAGS_reference_runs;
  options.threads = FLAGS_threads;
  std::vector<int> lengths;
  try {
    if (options.runs < 1 || options.reference_runs < 0 || options.threads < 1) {
      throw std::invalid_argument(
          "--repeats and --threads must be at least 1, --reference_runs at "
          "least 0");
    }
    for (const std::string& item : CommaSeparated(FLAGS_imu_states)) {
      size_t used = 0;
      const int states = std::stoi(item, &used);
      if (used != item.size() || states < 2) throw std::invalid_argument(item);
      lengths.push_back(states);
    }
  } catch (const std::exception&) {
    throw UsageError(
        "--imu_states must be integers >= 2 separated by commas, --repeats "
        "and --threads >= 1, --reference_runs >= 0");
  }
  if (FLAGS_data.empty() && FLAGS_g2o.empty() && lengths.empty()) {
    throw UsageError("nothing to do: give --data, --g2o or --imu_states");
  }
  SetBlasThreads(options.threads);
  std::printf("bench-marginals: median of %d (reference: %d), %d thread(s), "
              "BLAS %s; times in s\n",
              options.runs, options.reference_runs, options.threads,
              BlasLibrary().c_str());
  std::printf("%s\n", MarginalsTableHeader().c_str());
  const auto print = [](const MarginalsBenchmarkRow& row) {
    std::printf("%s\n", MarginalsTableLine(row).c_str());
    std::fflush(stdout);
  };
  if (!FLAGS_data.empty()) {
    print(BenchmarkGyroVelocityLog(FLAGS_data, false, options));
    print(BenchmarkGyroVelocityLog(FLAGS_data, true, options));
  }
  for (const std::string& path : CommaSeparated(FLAGS_g2o)) {
    print(BenchmarkPoseGraphFile(path, options));
  }
  for (int states : lengths) {
    const MarginalsBenchmarkRow row =
        BenchmarkImuScenario(states, FLAGS_imu_solve, options);
    print(row);
    std::printf("  per state: total %.3e s, selected inversion %.3e s\n",
                row.total / row.blocks, row.invert / row.blocks);
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchMarginals, "bench-marginals",
    "time marginal covariances by selected inversion "
    "(and ceres::Covariance with --reference_runs) on "
    "logs, pose graphs and the IMU scenario",
    lieslam::app::RunBenchMarginalsCommand,
    lieslam::app::ErrorPrefix::kProgram);
