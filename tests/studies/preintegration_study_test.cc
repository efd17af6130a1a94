// The preintegration consistency study (studies/preintegration_study.h): at
// the nominal noise every formulation's mean NEES lies in its 99% band, the
// results do not depend on the thread count, and bad options are refused.
#include "studies/preintegration_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "lieslam/solver/chi_squared.h"
#include "testing/command_line.h"

namespace lieslam::imu {
namespace {

PreintegrationStudyOptions Small() {
  PreintegrationStudyOptions options;
  options.sweep = "noise";
  options.levels = {1.0};
  options.interval = 0.1;
  options.trials = 200;
  return options;
}

TEST(PreintegrationStudy, NominalNoiseIsConsistentUpToForstersDiscretization) {
  const std::vector<PreintegrationRow> rows = RunPreintegrationStudy(Small());
  ASSERT_EQ(rows.size(), 3u);
  for (int f = 0; f < 2; ++f) {  // left, right
    const PreintegrationRow& r = rows[f];
    SCOPED_TRACE(r.form);
    EXPECT_GE(r.mean_nees9, r.band9_low);
    EXPECT_LE(r.mean_nees9, r.band9_high);
    EXPECT_GE(r.mean_nees15, r.band15_low);
    EXPECT_LE(r.mean_nees15, r.band15_high);
    EXPECT_LT(r.above9, 0.05);
    EXPECT_LT(r.above15, 0.05);
  }
  // The left- and right-invariant NEES are one number at the true bias
  // (e_R = Ad(Upsilon) e_L, Sigma_R = Ad Sigma_L Ad^T).
  EXPECT_NEAR(rows[0].mean_nees9, rows[1].mean_nees9, 1e-6 * rows[0].mean_nees9);
  EXPECT_NEAR(rows[0].mean_nees15, rows[1].mean_nees15, 1e-6 * rows[0].mean_nees15);
  EXPECT_GT(rows[0].rotation_error_rms, 0.0);
  EXPECT_NEAR(rows[0].rotation_error_rms / rows[0].rotation_sigma, 1.0, 0.2);
  // Forster's sums hold each sample's rotation at its start, which misses
  // about a sigma at 100 Hz: his mean NEES is above the band, by what the
  // same trials give without noise (his discretization error, squared).
  PreintegrationStudyOptions noise_free = Small();
  noise_free.noise_free = true;
  const PreintegrationRow forster_noise_free = RunPreintegrationStudy(noise_free)[2];
  const PreintegrationRow& forster = rows[2];
  EXPECT_GT(forster.mean_nees9, forster.band9_high);
  EXPECT_GT(forster_noise_free.mean_nees9, 1.0);
  EXPECT_GE(forster.mean_nees9 - forster_noise_free.mean_nees9, forster.band9_low);
  EXPECT_LE(forster.mean_nees9 - forster_noise_free.mean_nees9, forster.band9_high);
}

TEST(PreintegrationStudy, DiscreteTruthIsConsistentAtHighNoise) {
  // On the preintegration's own model the invariant propagation is exact to
  // first order in the noise; at 10x the noise over 0.2 s it stays in band.
  PreintegrationStudyOptions options = Small();
  options.truth = "discrete";
  options.levels = {10.0};
  options.interval = 0.2;
  const std::vector<PreintegrationRow> rows = RunPreintegrationStudy(options);
  EXPECT_GE(rows[0].mean_nees15, rows[0].band15_low);
  EXPECT_LE(rows[0].mean_nees15, rows[0].band15_high);
}

TEST(PreintegrationStudy, DiscretizationErrorShrinksWithTheSampleRate) {
  // Without noise only the discretization is left: the invariant form's
  // per-sample error is second order (NEES ~ tau^4), Forster's first order
  // (NEES ~ tau^2).
  PreintegrationStudyOptions options = Small();
  options.noise_free = true;
  options.trials = 20;
  const std::vector<PreintegrationRow> at100 = RunPreintegrationStudy(options);
  options.imu_rate = 200.0;
  const std::vector<PreintegrationRow> at200 = RunPreintegrationStudy(options);
  EXPECT_LT(at100[0].mean_nees9, 0.05);
  EXPECT_NEAR(at100[0].mean_nees9 / at200[0].mean_nees9, 16.0, 3.0);
  EXPECT_NEAR(at100[2].mean_nees9 / at200[2].mean_nees9, 4.0, 1.0);
  // On the discrete truth the invariant form integrates the constant inputs
  // exactly: its noise-free error is rounding.
  options.truth = "discrete";
  EXPECT_LT(RunPreintegrationStudy(options)[0].mean_nees9, 1e-12);
}

TEST(PreintegrationStudy, ResultsAreIdenticalWhateverTheThreadCount) {
  PreintegrationStudyOptions options = Small();
  options.sweep = "interval";
  options.levels = {0.05, 0.2};
  options.bias_offset = 0.01;
  options.trials = 7;
  const std::string one = PreintegrationCsv(RunPreintegrationStudy(options));
  options.threads = 3;
  EXPECT_EQ(PreintegrationCsv(RunPreintegrationStudy(options)), one);
}

TEST(PreintegrationStudy, BandIsTheChiSquaredBandOfTheMean) {
  double low = 0.0, high = 0.0;
  MeanNeesBand(500, 9, &low, &high);
  EXPECT_NEAR(low, ChiSquaredQuantile(4500, 0.005) / 500, 1e-12);
  EXPECT_LT(low, 9.0);
  EXPECT_GT(high, 9.0);
  EXPECT_NEAR(high - 9.0, 9.0 - low, 0.05);
}

TEST(PreintegrationStudy, RefusesBadOptions) {
  const auto refused = [](auto change) {
    PreintegrationStudyOptions options = Small();
    options.trials = 2;
    change(options);
    EXPECT_THROW(RunPreintegrationStudy(options), std::invalid_argument);
  };
  refused([](PreintegrationStudyOptions& o) { o.sweep = "wind"; });
  refused([](PreintegrationStudyOptions& o) { o.truth = "exact"; });
  refused([](PreintegrationStudyOptions& o) { o.trials = 0; });
  refused([](PreintegrationStudyOptions& o) { o.threads = 0; });
  refused([](PreintegrationStudyOptions& o) { o.levels = {-1.0}; });
  refused([](PreintegrationStudyOptions& o) { o.interval = 0.01; });   // one sample
  refused([](PreintegrationStudyOptions& o) { o.interval = 0.105; });  // not whole
  refused([](PreintegrationStudyOptions& o) { o.bias_offset = -1.0; });
  refused([](PreintegrationStudyOptions& o) {
    o.sweep = "interval";
    o.levels = {0.0};
  });
}

TEST(PreintegrationStudyCommand, WritesTheCsvAndRefusesBadFlags) {
  const std::string dir = testing::MakeTestDirectory();
  const testing::CommandResult ok = testing::RunLieslam(
      "preintegration-study --sweep=interval --levels=0.05,0.1 --trials=5 --out=" + dir +
          "/out",
      dir);
  ASSERT_EQ(ok.exit_status, 0) << ok.err;
  EXPECT_NE(ok.out.find("| 0.05 s | forster |"), std::string::npos) << ok.out;
  const std::string csv = testing::ReadText(dir + "/out/interval.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3);
  EXPECT_TRUE(testing::FileExists(dir + "/out/summary.md"));
  for (const char* bad : {"--sweep=wind", "--levels=1,x --sweep=noise", "--trials=0",
                          "--interval=0.013", "--truth_model=exact",
                          "--levels=1 --sweep=all"}) {
    const testing::CommandResult r =
        testing::RunLieslam(std::string("preintegration-study ") + bad, dir);
    EXPECT_EQ(r.exit_status, 2) << bad;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
  }
}

}  // namespace
}  // namespace lieslam::imu
