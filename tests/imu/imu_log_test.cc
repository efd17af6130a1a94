// The version-1 log format (and version 4's noise_density record): bit-exact
// round trip, and one test per class of bad input (message "FILE:LINE: ...",
// non-zero exit, no output file).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/text_edit.h"

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/imu_log.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/io/input_error.h"

namespace lieslam::imu {
namespace {

SimulationOptions SmallScenario() {
  SimulationOptions options;
  options.duration = 0.5;
  options.num_landmarks = 3;
  return options;
}

std::string ToText(const Dataset& data) {
  std::ostringstream out;
  WriteImuLog(data, out);
  return out.str();
}

TEST(ImuLog, RoundTripIsBitExact) {
  const Dataset data = Simulate(SmallScenario());
  std::istringstream in(ToText(data));
  const Dataset read = ReadImuLog(in, "mem");
  // (EXPECT_TRUE: a failure would print two 20 kB strings.)
  EXPECT_TRUE(ToText(read) == ToText(data));
  ASSERT_EQ(read.num_states(), data.num_states());
  EXPECT_EQ(read.inputs.back().accel, data.inputs.back().accel);
  EXPECT_EQ(read.measurements.back().position,
            data.measurements.back().position);
  EXPECT_EQ(read.true_states.back().vectors(),
            data.true_states.back().vectors());
  EXPECT_EQ(read.prior.sigma, data.prior.sigma);
}

TEST(ImuLog, VersionTwoWithModelImuReadsLikeVersionOne) {
  const Dataset data = Simulate(SmallScenario());
  std::string text = ToText(data);
  text.replace(0, text.find('\n'), "lieslam-log 2\nmodel imu");
  std::istringstream in(text);
  EXPECT_TRUE(ToText(ReadImuLog(in, "mem")) == ToText(data));
}

TEST(ImuLog, SolveFromTheLogEqualsTheInMemorySolve) {
  const Dataset data = Simulate(SmallScenario());
  std::istringstream in(ToText(data));
  const Dataset read = ReadImuLog(in, "mem");
  SolveOptions options;
  options.solver = SolverKind::kGaussNewton;
  const Solution a = RunApproach(3, JacobianMode::kExact, data, options);
  const Solution b = RunApproach(3, JacobianMode::kExact, read, options);
  EXPECT_EQ(a.report.final_cost, b.report.final_cost);
  EXPECT_EQ(a.estimate.states.back().vectors(),
            b.estimate.states.back().vectors());
}

// Replaces the first line starting with `record` by `replacement` (or
// deletes it when empty) and returns the error message of reading it.
std::string ErrorOf(const std::string& text) {
  std::istringstream in(text);
  try {
    ReadImuLog(in, "bad.log");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string Edit(const std::string& text, const std::string& record,
                 const std::string& replacement) {
  return testing::ReplaceFirstLine(text, record, replacement);
}

class ImuLogBadInput : public ::testing::Test {
 protected:
  const std::string good_ = ToText(Simulate(SmallScenario()));
};

TEST_F(ImuLogBadInput, MissingOrWrongVersion) {
  EXPECT_EQ(ErrorOf(""), "bad.log: empty file (no 'lieslam-log' version)");
  EXPECT_EQ(ErrorOf(Edit(good_, "lieslam-log", "lieslam-log 5")),
            "bad.log:1: unsupported log version 5 (this reader: 1 to 4)");
  EXPECT_EQ(ErrorOf(Edit(good_, "lieslam-log", "")),
            "bad.log:1: first record must be 'lieslam-log VERSION'");
  EXPECT_EQ(ErrorOf(Edit(good_, "lieslam-log", "lieslam-log 2")),
            "bad.log:2: the record after 'lieslam-log 2' must be 'model imu' "
            "or 'model gyro_velocity'");
}

TEST_F(ImuLogBadInput, MalformedValues) {
  EXPECT_EQ(ErrorOf(Edit(good_, "gravity", "gravity 0 0")),
            "bad.log:2: 'gravity' needs 3 values, got 2");
  EXPECT_EQ(ErrorOf(Edit(good_, "gravity", "gravity 0 x -9.81")),
            "bad.log:2: value 2 of 'gravity' is not a finite number: 'x'");
  EXPECT_EQ(ErrorOf(Edit(good_, "noise", "noise 0.05 0.05 0.005 0.005 0.05 0")),
            "bad.log:3: noise standard deviations must be positive");
  EXPECT_EQ(ErrorOf(Edit(good_, "landmarks", "landmarks -1")),
            "bad.log:5: value 1 of 'landmarks' is not a non-negative integer: "
            "'-1'");
  EXPECT_EQ(ErrorOf(Edit(good_, "true_state 0",
                         "true_state 0 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0")),
            "bad.log:7: quaternion is not unit");
  EXPECT_EQ(ErrorOf(Edit(good_, "start_time", "start_time 0\nbogus 1")),
            "bad.log:7: unknown record 'bogus'");
}

// The noise_density record (version 4): optional, once, before the data,
// four positive finite values, and only in a version-4 log.
TEST_F(ImuLogBadInput, NoiseDensityRecord) {
  const std::string density = "noise_density 0.005 0.005 0.0005 0.0005";
  // Version 1 with the record (line 4), and as version N (line 5).
  const std::string v1_with_density =
      Edit(good_, "noise ", "noise 0.05 0.05 0.005 0.005 0.05 0.001\n" + density);
  const auto as_version = [](const std::string& text, int version) {
    return Edit(text, "lieslam-log",
                "lieslam-log " + std::to_string(version) + "\nmodel imu");
  };
  const std::string with_density = as_version(v1_with_density, 4);
  std::istringstream in(with_density);
  const Dataset read = ReadImuLog(in, "mem");
  ASSERT_TRUE(read.noise_density.has_value());
  EXPECT_EQ(read.noise_density->gyro_random_walk, 0.0005);
  std::istringstream plain(as_version(good_, 4));
  EXPECT_FALSE(ReadImuLog(plain, "mem").noise_density.has_value());

  EXPECT_EQ(ErrorOf(v1_with_density),
            "bad.log:4: noise_density needs 'lieslam-log 4'");
  for (int version : {2, 3}) {
    EXPECT_EQ(ErrorOf(as_version(v1_with_density, version)),
              "bad.log:5: noise_density needs 'lieslam-log 4'");
  }
  EXPECT_EQ(ErrorOf(Edit(with_density, "noise_density",
                         "noise_density 0.005 0 0.0005 0.0005")),
            "bad.log:5: noise_density values must be positive");
  EXPECT_EQ(ErrorOf(Edit(with_density, "noise_density",
                         "noise_density 0.005 0.005 nan 0.0005")),
            "bad.log:5: value 3 of 'noise_density' is not a finite number: "
            "'nan'");
  EXPECT_EQ(ErrorOf(Edit(with_density, "noise_density",
                         "noise_density 0.005 0.005 0.0005")),
            "bad.log:5: 'noise_density' needs 4 values, got 3");
  EXPECT_EQ(ErrorOf(Edit(with_density, "noise_density",
                         density + "\n" + density)),
            "bad.log:6: duplicate 'noise_density' record");
  EXPECT_EQ(ErrorOf(Edit(with_density, "relpos 0 0",
                         density + "\nrelpos 0 0 1 2 3")),
            "bad.log:10: header record 'noise_density' after data");
}

TEST_F(ImuLogBadInput, MissingDuplicatedOrMisplacedHeader) {
  EXPECT_EQ(ErrorOf(Edit(good_, "prior", "")),
            "bad.log:6: data record before the header (gravity, noise, prior, "
            "landmarks, start_time) is complete");
  EXPECT_EQ(ErrorOf(Edit(good_, "gravity", "gravity 0 0 -9.81\ngravity 0 0 -9.81")),
            "bad.log:3: duplicate 'gravity' record");
  EXPECT_EQ(ErrorOf(good_ + "landmarks 3\n"),
            "bad.log:" +
                std::to_string(std::count(good_.begin(), good_.end(), '\n') + 1) +
                ": header record 'landmarks' after data");
}

TEST_F(ImuLogBadInput, OutOfOrderRecords) {
  // The first imu record starts at 0; claim 0.5.
  const std::string first_imu = good_.substr(good_.find("\nimu ") + 1);
  const std::string line = first_imu.substr(0, first_imu.find('\n'));
  const std::string shifted = "imu 0.5" + line.substr(line.find(' ', 4));
  EXPECT_NE(ErrorOf(Edit(good_, "imu ", shifted)).find("imu time 0.5 out of order"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(good_, "relpos 0 0", "relpos 7 0 1 2 3"))
                .find("relpos at state 7 before the imu record that reaches it"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(good_, "relpos 0 0", "relpos 0 9 1 2 3"))
                .find("landmark 9 out of range (landmarks 3)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(good_, "true_state 1 ", "")).find("true_state 2 out of order"),
            std::string::npos);
}

TEST_F(ImuLogBadInput, ErrorsCarryTheLineNumber) {
  const std::string message = ErrorOf(Edit(good_, "relpos 0 1", "relpos 0 1 1 2"));
  // Header (6 lines), true_state 0, relpos 0 0, then the edited line 9.
  EXPECT_EQ(message, "bad.log:9: 'relpos' needs 5 values, got 4");
}

TEST(ImuLogCommand, BadInputExitsNonZeroAndWritesNothing) {
  const char* binary = std::getenv("LIESLAM_BINARY");
  ASSERT_NE(binary, nullptr);
  const std::string dir = ::testing::TempDir();
  const std::string log = dir + "/lieslam_bad.log";
  const std::string out = dir + "/lieslam_never_written.log";
  std::remove(out.c_str());
  {
    std::ofstream file(log);
    file << "lieslam-log 1\ngravity 0 0\n";
  }
  const std::string command = std::string(binary) + " slam --data=" + log +
                              " > " + dir + "/lieslam_stdout.txt 2> " + dir +
                              "/lieslam_stderr.txt";
  EXPECT_NE(std::system(command.c_str()), 0);
  std::ifstream err(dir + "/lieslam_stderr.txt");
  std::string message;
  std::getline(err, message);
  EXPECT_EQ(message, "slam: " + log + ":2: 'gravity' needs 3 values, got 2");
  // simulate with an unwritable destination: non-zero, nothing left behind.
  const std::string bad_out = dir + "/no_such_dir/x.log";
  EXPECT_NE(std::system((std::string(binary) + " simulate --out=" + bad_out +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_FALSE(std::ifstream(bad_out).good());
}

TEST(ImuLogCommand, SimulateThenSlamFromTheLog) {
  const char* binary = std::getenv("LIESLAM_BINARY");
  ASSERT_NE(binary, nullptr);
  const std::string log = ::testing::TempDir() + "/lieslam_sim.log";
  ASSERT_EQ(std::system((std::string(binary) + " simulate --duration=0.5 "
                         "--num_landmarks=3 --out=" + log + " > /dev/null")
                            .c_str()),
            0);
  const Dataset read = ReadImuLog(log);
  EXPECT_TRUE(ToText(read) == ToText(Simulate(SmallScenario())));
  EXPECT_EQ(std::system((std::string(binary) + " slam --data=" + log +
                         " > /dev/null")
                            .c_str()),
            0);
}

}  // namespace
}  // namespace lieslam::imu
