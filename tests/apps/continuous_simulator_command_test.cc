// --simulator=continuous on the command line: simulate writes the
// continuous scenario as a version-4 log that reads back as the library's
// simulation, slam solves it in process, and bad values of the flags are
// one-line errors with exit status 1.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/imu_log.h"
#include "testing/command_line.h"

namespace lieslam {
namespace {

using testing::MakeTestDirectory;
using testing::ReadText;
using testing::RunLieslam;

std::string ToText(const imu::Dataset& data) {
  std::ostringstream out;
  imu::WriteImuLog(data, out);
  return out.str();
}

TEST(ContinuousSimulatorCommand, SimulateWritesTheLibrarysScenario) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/continuous.log";
  const testing::CommandResult result = RunLieslam(
      "simulate --simulator=continuous --duration=1 --num_landmarks=4 "
      "--gyro_density=0.002 --accel_random_walk=0.001 --substeps=20 "
      "--time_jitter=0.25 --drop_probability=0.1 --seed=3 --out=" +
          log,
      dir);
  ASSERT_EQ(result.exit_status, 0) << result.err;
  imu::ContinuousSimulationOptions options;
  options.duration = 1.0;
  options.num_landmarks = 4;
  options.noise_density.gyro_density = 0.002;
  options.noise_density.accel_random_walk = 0.001;
  options.substeps = 20;
  options.time_jitter = 0.25;
  options.drop_probability = 0.1;
  options.seed = 3;
  const std::string text = ReadText(log);
  EXPECT_EQ(text.substr(0, text.find('\n')), "lieslam-log 4");
  EXPECT_TRUE(text == ToText(imu::SimulateContinuous(options)));
}

TEST(ContinuousSimulatorCommand, SlamSolvesAContinuousSimulation) {
  const std::string dir = MakeTestDirectory();
  const testing::CommandResult result = RunLieslam(
      "slam --simulator=continuous --duration=1 --solver=gauss_newton", dir);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("converged: yes"), std::string::npos) << result.out;
}

TEST(ContinuousSimulatorCommand, BadValuesAreOneLineErrors) {
  const std::string dir = MakeTestDirectory();
  const auto error_of = [&](const std::string& args) {
    const testing::CommandResult result = RunLieslam(args, dir);
    EXPECT_EQ(result.exit_status, 1) << args;
    return result.err;
  };
  EXPECT_EQ(error_of("slam --simulator=discrete"),
            "slam: --simulator=discrete: expected thesis | continuous\n");
  EXPECT_EQ(error_of("simulate --simulator=continuous --time_jitter=0.5 "
                     "--out=" +
                     dir + "/x.log"),
            "simulate: SimulateContinuous: time_jitter must be in [0, 0.5)\n");
  EXPECT_EQ(error_of("compare --simulator=continuous --sigma_gyro=0.1"),
            "compare: --sigma_gyro is for --simulator=thesis (the continuous "
            "simulator takes --gyro_density, --accel_density, "
            "--gyro_random_walk and --accel_random_walk)\n");
  EXPECT_EQ(error_of("slam --drop_probability=0.1"),
            "slam: --drop_probability is for --simulator=continuous\n");
  EXPECT_FALSE(testing::FileExists(dir + "/x.log"));
}

}  // namespace
}  // namespace lieslam
