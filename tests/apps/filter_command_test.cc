// lieslam simulate --model=se3_landmarks and lieslam filter end to end: the
// four filters (and the bias filters) run over a simulated log, print their
// accuracy and write the TUM and sigma files; bad input gets FILE:LINE, exit
// 1 and no output; bad flags exit 2. On gyro_velocity logs the four stereo
// filters, on IMU logs the EKF-SLAM, each with its own flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "testing/command_line.h"
#include "testing/text_edit.h"

namespace lieslam {
namespace {

using testing::FileExists;
using testing::MakeTestDirectory;
using testing::ReadText;
using testing::RunLieslam;
using testing::WriteText;

TEST(FilterCommand, RunsEveryFilterOnASimulatedLog) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/sim.log";
  ASSERT_EQ(RunLieslam("simulate --model=se3_landmarks --duration=3 --sigma_gyro_bias=0.005 "
                       "--out=" + log, dir).exit_status, 0);
  for (const char* filter : {"liekf", "riekf", "mekf-l", "mekf-r"}) {
    const testing::CommandResult result =
        RunLieslam(std::string("filter --data=") + log + " --filter=" + filter +
                       " --output=" + dir + "/est.tum --sigma_output=" + dir + "/sig.csv",
                   dir);
    EXPECT_EQ(result.exit_status, 0) << filter << result.err;
    EXPECT_NE(result.out.find("RMSE: attitude"), std::string::npos) << result.out;
    EXPECT_NE(ReadText(dir + "/est.tum").find("\n"), std::string::npos);
    EXPECT_NE(ReadText(dir + "/sig.csv").find("attitude_x"), std::string::npos);
  }
  const testing::CommandResult bias = RunLieslam(
      "filter --data=" + log + " --filter=riekf --bias --nees_output=" + dir + "/nees.csv", dir);
  EXPECT_EQ(bias.exit_status, 0) << bias.err;
  EXPECT_NE(bias.out.find("(9 dof)"), std::string::npos) << bias.out;
  // One row per pose (3 s at 100 Hz and pose 0) after the header, with the
  // 9-dof band: chi2 quantiles 1.7349 and 23.589.
  const std::string nees = ReadText(dir + "/nees.csv");
  EXPECT_EQ(std::count(nees.begin(), nees.end(), '\n'), 302);
  EXPECT_NE(nees.find(",1.73"), std::string::npos) << nees.substr(0, 200);
}

TEST(FilterCommand, BadInputAndBadFlags) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/sim.log";
  ASSERT_EQ(RunLieslam("simulate --model=se3_landmarks --duration=1 --out=" + log, dir)
                .exit_status, 0);
  const std::string bad = dir + "/bad.log";
  WriteText(bad, testing::ReplaceFirstLine(ReadText(log), "relpos", "relpos 10 99 1 2 3"));
  testing::CommandResult result =
      RunLieslam("filter --data=" + bad + " --output=" + dir + "/out.tum", dir);
  EXPECT_EQ(result.exit_status, 1);
  EXPECT_NE(result.err.find(bad + ":"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("landmark 99 out of range (landmarks 10)"), std::string::npos)
      << result.err;
  EXPECT_FALSE(FileExists(dir + "/out.tum"));
  result = RunLieslam("filter --data=" + log + " --filter=ukf", dir);
  EXPECT_EQ(result.exit_status, 2);
  result = RunLieslam("filter --data=" + log + " --filter=liekf --bias", dir);
  EXPECT_EQ(result.exit_status, 1);
  EXPECT_NE(result.err.find("the bias filters take landmarks"), std::string::npos);
}

TEST(FilterCommand, StereoFiltersOnAGyroVelocityLog) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/gv.log";
  ASSERT_EQ(RunLieslam("simulate --model=gyro_velocity --duration=5 --out=" + log, dir)
                .exit_status, 0);
  for (const char* filter : {"mekf-c", "riekf-c", "mekf-rl", "riekf-rl"}) {
    const std::string est = dir + "/" + filter + ".tum";
    const testing::CommandResult result =
        RunLieslam(std::string("filter --data=") + log + " --filter=" + filter +
                       " --window=10:60 --output=" + est + " --sigma_output=" + dir + "/s.csv",
                   dir);
    EXPECT_EQ(result.exit_status, 0) << filter << result.err;
    EXPECT_NE(result.out.find("poses 10:60 (51)"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("0 skipped"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("estimate:        attitude RMSE"), std::string::npos) << result.out;
    const std::string tum = ReadText(est);
    EXPECT_EQ(std::count(tum.begin(), tum.end(), '\n'), 51) << tum.substr(0, 200);
  }
  const testing::CommandResult first_order = RunLieslam(
      "filter --data=" + log + " --filter=riekf-rl --pseudo_noise=first_order", dir);
  EXPECT_EQ(first_order.exit_status, 0) << first_order.err;
  EXPECT_EQ(first_order.out.find("pseudo-measurement noise from the truth"), std::string::npos);
  // Bad flags exit 2 before the log is read; a window outside the log, 1.
  for (const std::string flags :
       {" --filter=riekf", " --filter=riekf-c --pseudo_noise=first_order",
        " --filter=riekf-c --bias", " --landmarks=estimated", " --window=5:1000"}) {
    const std::string out = dir + "/bad.tum";
    const testing::CommandResult bad =
        RunLieslam("filter --data=" + log + flags + " --output=" + out, dir);
    EXPECT_EQ(bad.exit_status, flags == " --window=5:1000" ? 1 : 2) << flags;
    EXPECT_NE(bad.err.find("filter: "), std::string::npos) << bad.err;
    EXPECT_FALSE(FileExists(out)) << flags;
  }
}

TEST(FilterCommand, TheEkfSlamOnAnImuLog) {
  const std::string dir = MakeTestDirectory();
  const std::string log = dir + "/imu.log";
  ASSERT_EQ(RunLieslam("simulate --duration=3 --out=" + log, dir).exit_status, 0);
  const testing::CommandResult result =
      RunLieslam("filter --data=" + log + " --output=" + dir + "/est.csv", dir);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("filter imu-ekf: 301 states"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("RMSE: attitude"), std::string::npos) << result.out;
  EXPECT_NE(ReadText(dir + "/est.csv").find("type,index,converged"), std::string::npos);
  const testing::CommandResult bad = RunLieslam("filter --data=" + log + " --filter=riekf", dir);
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("--filter is not for IMU logs"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace lieslam
