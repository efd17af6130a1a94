// Selected inversion against ceres::Covariance (SPARSE_QR) on the solved
// problems of bench-marginals: the Starry Night log (known and estimated
// landmarks), a simulated IMU run, sphere2500 and intel. Every diagonal
// entry within 1e-8 relative, every other entry within 1e-8 of its block's
// largest entry. Both methods lose about cond(J^T J) * 1e-16 to rounding;
// measured differences are 1e-12 to 7e-10, the largest on Starry Night with
// estimated landmarks (docs/PERFORMANCE.md, "Marginal covariances"). The
// tests that need the benchmark data skip without it.
#include "bench/marginals_benchmark.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

using testing::DataFile;

constexpr double kTolerance = 1e-8;

MarginalsBenchmarkOptions WithReference() {
  MarginalsBenchmarkOptions options;
  options.runs = 1;
  options.reference_runs = 1;
  return options;
}

void ExpectEqualToReference(const MarginalsBenchmarkRow& row) {
  SCOPED_TRACE(row.problem);
  EXPECT_GT(row.blocks, 0);
  EXPECT_GT(row.reference, 0);
  EXPECT_LT(row.diagonal_difference, kTolerance);
  EXPECT_LT(row.off_diagonal_difference, kTolerance);
}

TEST(MarginalsAgainstCeresCovariance, SimulatedImuRun) {
  ExpectEqualToReference(BenchmarkImuScenario(1001, true, WithReference()));
}

TEST(MarginalsAgainstCeresCovariance, Intel) {
  LIESLAM_SKIP_WITHOUT_DATA("g2o/intel.g2o");
  ExpectEqualToReference(
      BenchmarkPoseGraphFile(DataFile("g2o/intel.g2o"), WithReference()));
}

TEST(MarginalsAgainstCeresCovariance, Sphere2500) {
  LIESLAM_SKIP_WITHOUT_DATA("g2o/sphere2500.g2o");
  ExpectEqualToReference(
      BenchmarkPoseGraphFile(DataFile("g2o/sphere2500.g2o"), WithReference()));
}

TEST(MarginalsAgainstCeresCovariance, StarryNightKnownAndEstimatedLandmarks) {
  LIESLAM_SKIP_WITHOUT_DATA("starry_night/dataset3.mat");
  const std::string dir = testing::MakeTestDirectory();
  const std::string log = dir + "/starry_night.log";
  ASSERT_EQ(std::system(("/usr/bin/python3 scripts/convert_starry_night.py " +
                         DataFile("starry_night/dataset3.mat") + " " + log +
                         " > " + dir + "/convert.txt")
                            .c_str()),
            0);
  ExpectEqualToReference(BenchmarkGyroVelocityLog(log, false, WithReference()));
  ExpectEqualToReference(BenchmarkGyroVelocityLog(log, true, WithReference()));
}

}  // namespace
}  // namespace lieslam
