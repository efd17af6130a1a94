// Version 3 of the log format, model se3_landmarks: bit-exact round trip, a
// filter pass over a written log equals the in-memory one, and one test per
// class of bad input (message "FILE:LINE: ...").
#include "lieslam/filter/filter_log.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "lieslam/io/input_error.h"
#include "testing/text_edit.h"

namespace lieslam::filter {
namespace {

FilterDataset Small(double bias_sigma) {
  ScenarioOptions options;
  options.duration = 2.0;
  options.num_landmarks = 4;
  options.sigma_gyro_bias = bias_sigma;
  const Vector6 sigma = (Vector6() << 0.1, 0.1, 0.1, 0.2, 0.2, 0.2).finished();
  return DatasetFromScenario(Simulate(options), sigma);
}

std::string ToText(const FilterDataset& data) {
  std::ostringstream out;
  WriteFilterLog(data, out);
  return out.str();
}

FilterDataset FromText(const std::string& text) {
  std::istringstream in(text);
  return ReadFilterLog(in, "bad");
}

std::string ErrorOf(const std::string& text) {
  try {
    FromText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

int LineOf(const std::string& text, const std::string& record) {
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.rfind(record, 0) == 0) return number;
  }
  return -1;
}

TEST(FilterLog, RoundTripIsBitExactAndTheFilterPassIsTheSame) {
  for (double bias : {0.0, 0.005}) {
    const FilterDataset data = Small(bias);
    const FilterDataset read = FromText(ToText(data));
    EXPECT_TRUE(ToText(read) == ToText(data));
    EXPECT_EQ(read.true_gyro_biases.size(), bias > 0 ? 201u : 0u);
    for (LogFilter filter : {LogFilter::kLiekf, LogFilter::kRiekf,
                             LogFilter::kMekfL, LogFilter::kMekfR}) {
      const LogFilterRun a = RunFilterOnLog(data, filter, false);
      const LogFilterRun b = RunFilterOnLog(read, filter, false);
      EXPECT_EQ(a.attitude_rmse, b.attitude_rmse);
      EXPECT_EQ(a.estimates.back().vectors(), b.estimates.back().vectors());
      EXPECT_EQ(a.updates, 20);
    }
  }
}

TEST(FilterLog, EveryClassOfBadInputNamesTheLine) {
  const std::string good = ToText(Small(0.0));
  const auto at = [&](const std::string& record) {
    return "bad:" + std::to_string(LineOf(good, record)) + ": ";
  };
  const auto edited = [&](const std::string& record, const std::string& line) {
    return ErrorOf(testing::ReplaceFirstLine(good, record, line));
  };
  EXPECT_EQ(edited("gyrovel", "gyrovel 0 0.01 nan 0 0 1 0 0"),
            at("gyrovel") + "value 3 of 'gyrovel' is not a finite number: 'nan'");
  EXPECT_EQ(edited("gyrovel", "gyrovel 0.5 0.01 0 0 0 1 0 0"),
            at("gyrovel") + "gyrovel time 0.5 out of order: expected 0.000000");
  EXPECT_EQ(edited("relpos", "relpos 10 7 1 2 3"),
            at("relpos") + "landmark 7 out of range (landmarks 4)");
  EXPECT_EQ(edited("noise", "noise 0 1 1 1 1 1 0 0 0 1 1 1"),
            at("noise") + "noise variances must be positive");
  EXPECT_EQ(edited("noise", "noise 1 1 1 1 1 1 -1 0 0 1 1 1"),
            at("noise") + "bias walk variances must be >= 0");
  EXPECT_EQ(edited("model", "model gyro_velocity"),
            "bad:2: a gyro_velocity log, not an se3_landmarks log");
  EXPECT_EQ(edited("lieslam-log", "lieslam-log 2"),
            "bad:2: model se3_landmarks needs 'lieslam-log 3'");
}

TEST(FilterLog, AFilterRefusesALogWithoutItsMeasurements) {
  FilterDataset data = Small(0.0);
  data.landmarks.clear();
  EXPECT_THROW(RunFilterOnLog(data, LogFilter::kRiekf, false), std::invalid_argument);
  data = Small(0.0);
  data.positions.clear();
  EXPECT_THROW(RunFilterOnLog(data, LogFilter::kLiekf, false), std::invalid_argument);
  EXPECT_THROW(RunFilterOnLog(Small(0.0), LogFilter::kLiekf, true), std::invalid_argument);
  EXPECT_THROW(ParseLogFilter("ukf"), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam::filter
