// The outlier benchmark of bench-robust on intel (skipped without the data):
// with 30% added loop closures, GNC-TLS with a threshold matched to intel's
// information reports every outlier and reproduces the outlier-free map,
// plain least squares folds it; the trial lines and the summary table; the
// command end to end with its refusals.
#include "bench/robust_benchmark.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

using ::testing::HasSubstr;

TEST(RobustBenchmark, GncRecoversIntelWherePlainLeastSquaresFolds) {
  if (!testing::HasDataFile("g2o/intel.g2o")) {
    GTEST_SKIP() << testing::DataFile("g2o/intel.g2o") << " is absent";
  }
  RobustBenchmarkOptions options;
  options.fractions = {0.3};
  options.seeds = {1};
  options.methods = {"none", "gnc_tls"};
  options.reference_runs = 1;
  // intel's variance factor is 0.012 (docs/THEORY.md section 9): at the
  // default 0.99 TLS keeps an outlier the soft map bends to fit.
  options.inlier_probability = 0.3;
  int calls = 0;
  const std::vector<RobustTrial> trials = RunRobustBenchmark(
      testing::DataFile("g2o/intel.g2o"), options,
      [&calls](const RobustTrial&) { ++calls; });
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(calls, 2);
  const RobustTrial& plain = trials[0];
  const RobustTrial& gnc = trials[1];
  EXPECT_EQ(gnc.outliers, 236);
  EXPECT_EQ(gnc.loop_closures, 785 + 236);
  // Measured: precision 1, recall 0.9975 (two loop closures of the
  // outlier-free graph are above the threshold), RMS 2.3e-4 of the 33 m
  // diameter; plain least squares from chordal 0.65.
  EXPECT_EQ(gnc.precision, 1.0);
  EXPECT_GT(gnc.recall, 0.99);
  EXPECT_LT(gnc.rms / gnc.diameter, 0.01);
  EXPECT_GT(plain.rms / plain.diameter, 0.1);
  EXPECT_TRUE(gnc.error.empty());
  EXPECT_THAT(RobustTrialLine(gnc), HasSubstr(",0.3,1,gnc_tls,1021,236,1.000000,"));
  const std::string table = RobustSummaryTable(trials);
  EXPECT_THAT(table, HasSubstr("| intel.g2o | 30% | gnc_tls | 1 | 100.00% |"));
}

TEST(RobustBenchmark, CommandRefusesBadListsInWords) {
  const std::string directory = testing::MakeTestDirectory();
  const testing::CommandResult bad_method = testing::RunLieslam(
      "bench-robust --g2o=x.g2o --methods=gnc_xyz", directory);
  EXPECT_EQ(bad_method.exit_status, 2);
  EXPECT_THAT(bad_method.err, HasSubstr("bad --fractions, --seeds, --methods"));
  const testing::CommandResult bad_fraction = testing::RunLieslam(
      "bench-robust --g2o=x.g2o --fractions=1.5", directory);
  EXPECT_EQ(bad_fraction.exit_status, 2);
  const testing::CommandResult missing = testing::RunLieslam(
      "bench-robust --g2o=" + directory + "/missing.g2o --methods=none "
          "--fractions=0.1 --seeds=1",
      directory);
  EXPECT_EQ(missing.exit_status, 1);
  EXPECT_THAT(missing.err, HasSubstr("missing.g2o: cannot open file"));
}

}  // namespace
}  // namespace lieslam
