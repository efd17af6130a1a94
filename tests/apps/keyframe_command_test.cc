// lieslam slam / compare / bench-keyframes with --keyframes: a solve on a
// written log (version 4, datasheet noise) and in process, and the bad
// input of the keyframe path: a malformed or too fine schedule, a sample
// with dt <= 0 or NaN, a non-positive noise density, each one line on
// stderr, a non-zero exit and no output file.
#include <algorithm>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/command_line.h"
#include "testing/text_edit.h"

namespace lieslam {
namespace {

using testing::FileExists;
using testing::MakeTestDirectory;
using testing::RunLieslam;

// Exactly one line on stderr, containing `what`.
void ExpectOneLineError(const testing::CommandResult& r, const std::string& what) {
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(KeyframeCommand, SolvesALogOnKeyframesAndWritesTheEstimate) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/c.log";
  ASSERT_EQ(RunLieslam("simulate --simulator=continuous --duration=3 "
                       "--substeps=10 --out=" + log, dir).exit_status, 0);
  for (const char* error : {"left", "right", "forster"}) {
    const std::string out = dir + "/est_" + error + ".csv";
    const testing::CommandResult r =
        RunLieslam("slam --data=" + log + " --keyframes=dt:0.1 --solver=gauss_newton "
                   "--preintegration=" + error + " --output=" + out, dir);
    EXPECT_EQ(r.exit_status, 0) << r.err;
    EXPECT_NE(r.out.find("keyframes dt:0.1: 31 of 301 states, preintegration " +
                         std::string(error)),
              std::string::npos) << r.out;
    EXPECT_NE(r.out.find("converged: yes"), std::string::npos);
    EXPECT_TRUE(FileExists(out));
  }
}

TEST(KeyframeCommand, WritesTheKeyframesMarginalSigmas) {
  const std::string dir = MakeTestDirectory();
  const std::string sigmas = dir + "/sigmas.csv";
  const testing::CommandResult r = RunLieslam(
      "slam --simulator=continuous --duration=3 --substeps=10 "
      "--keyframes=every:10 --sigma_output=" + sigmas, dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("marginal covariance of 31 keyframes"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("errors within 3 sigma"), std::string::npos);
  const std::string text = testing::ReadText(sigmas);
  // The comment and column lines, then one row per keyframe.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + 31) << text.substr(0, 200);
}

// The incremental and filter starts on keyframes, and compare from a start
// of its own, per sample and on keyframes; compare refuses a start it does
// not take as slam does (usage error, one line).
TEST(KeyframeCommand, IncrementalAndFilterStartsAndCompare) {
  const std::string dir = MakeTestDirectory();
  const std::string scenario = "--simulator=continuous --duration=3 --substeps=10 ";
  for (const std::string init : {"incremental", "filter"}) {
    const testing::CommandResult slam = RunLieslam(
        "slam " + scenario + "--keyframes=every:10 --init=" + init +
            " --window_lag=1",
        dir);
    EXPECT_EQ(slam.exit_status, 0) << slam.err;
    EXPECT_NE(slam.out.find("init " + init), std::string::npos) << slam.out;
  }
  for (const std::string keyframes : {"--keyframes=every:10 ", ""}) {
    const testing::CommandResult compare = RunLieslam(
        "compare " + scenario + keyframes + "--solver=gauss_newton --init=filter",
        dir);
    EXPECT_EQ(compare.exit_status, 0) << compare.err;
    EXPECT_NE(compare.out.find("init filter"), std::string::npos) << compare.out;
    EXPECT_NE(compare.out.find(keyframes.empty() ? "sample" : "forster"),
              std::string::npos);
  }
  const testing::CommandResult bad =
      RunLieslam("compare " + scenario + "--init=compare", dir);
  EXPECT_EQ(bad.exit_status, 2);
  ExpectOneLineError(bad,
                     "--init must be dead_reckoning, incremental, filter or "
                     "truth, got 'compare'");
}

TEST(KeyframeCommand, BadScheduleIsAUsageErrorAndWritesNothing) {
  const std::string dir = MakeTestDirectory();
  const std::string out = dir + "/est.csv";
  for (const char* bad : {"every:0", "every:1", "every:x", "dt:-1", "dt:nan",
                          "sometimes"}) {
    const testing::CommandResult r =
        RunLieslam(std::string("slam --keyframes=") + bad + " --output=" + out, dir);
    EXPECT_EQ(r.exit_status, 2) << bad;
    ExpectOneLineError(r, "--keyframes");
    EXPECT_FALSE(FileExists(out)) << bad;
  }
  const testing::CommandResult fine =
      RunLieslam("slam --keyframes=dt:0.001 --output=" + out, dir);
  EXPECT_EQ(fine.exit_status, 1);
  ExpectOneLineError(fine, "finer than the IMU's sample period");
  EXPECT_FALSE(FileExists(out));
  const testing::CommandResult stray =
      RunLieslam("slam --preintegration=forster --output=" + out, dir);
  EXPECT_EQ(stray.exit_status, 2);
  ExpectOneLineError(stray, "--preintegration needs --keyframes");
  const testing::CommandResult compare =
      RunLieslam("slam --keyframes=every:10 --init=compare", dir);
  EXPECT_EQ(compare.exit_status, 2);
  ExpectOneLineError(compare,
                     "--init must be dead_reckoning, incremental, filter or "
                     "truth, got 'compare'");
}

TEST(KeyframeCommand, BadSamplesAndNoiseNameTheFileAndLine) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/c.log";
  ASSERT_EQ(RunLieslam("simulate --simulator=continuous --duration=1 "
                       "--substeps=5 --out=" + log, dir).exit_status, 0);
  const std::string text = testing::ReadText(log);
  const std::string out = dir + "/est.csv";
  // The first imu record "imu t dt wx wy wz ax ay az" with dt = 0, then
  // with a NaN gyro value.
  std::istringstream lines(text);
  int line_number = 0;
  std::string imu_line;
  while (std::getline(lines, imu_line)) {
    ++line_number;
    if (imu_line.rfind("imu ", 0) == 0) break;
  }
  std::istringstream fields(imu_line);
  std::string value[9];
  for (std::string& v : value) fields >> v;
  const auto record = [&](int index, const std::string& replacement) {
    std::string line = "imu";
    for (int i = 1; i < 9; ++i) line += " " + (i == index ? replacement : value[i]);
    return line;
  };
  for (const std::string& bad : {record(2, "0"), record(3, "nan")}) {
    const std::string bad_log = dir + "/bad.log";
    testing::WriteText(bad_log, testing::ReplaceFirstLine(text, "imu ", bad));
    const testing::CommandResult r = RunLieslam(
        "slam --data=" + bad_log + " --keyframes=every:10 --output=" + out, dir);
    EXPECT_EQ(r.exit_status, 1) << bad;
    ExpectOneLineError(r, bad_log + ":" + std::to_string(line_number) + ":");
    EXPECT_FALSE(FileExists(out));
  }
  const testing::CommandResult density = RunLieslam(
      "slam --simulator=continuous --duration=1 --gyro_density=0 "
      "--keyframes=every:10 --output=" + out, dir);
  EXPECT_NE(density.exit_status, 0);
  ExpectOneLineError(density, "gyroscope noise density must be positive");
  EXPECT_FALSE(FileExists(out));
}

}  // namespace
}  // namespace lieslam
