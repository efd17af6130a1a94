// `lieslam slam --data=DIR --fixes=...` on a recorded ASL folder and
// `lieslam fixes`: a small folder written here (a still IMU, a ground truth,
// fixes drawn by the command) solves and writes its outputs; each bad input
// of the recorded-data readers gives its one-line FILE:LINE message, exit 1
// and no output file; every start reaches one minimum; and, with the shared
// EuRoC data, a whole sequence solves to within the fixes' sigma.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/command_line.h"
#include "testing/data_folder.h"

namespace lieslam {
namespace {

using testing::RunLieslam;

const char kYaml[] =
    "gyroscope_noise_density: 1.7e-04\n"
    "gyroscope_random_walk: 2.0e-05\n"
    "accelerometer_noise_density: 2.0e-3\n"
    "accelerometer_random_walk: 3.0e-3\n"
    "rate_hz: 200\n";

// DIR/mav0 with 4 s of a still IMU at 200 Hz and its ground truth.
std::string WriteStillFolder(const std::string& dir) {
  const std::string mav0 = dir + "/seq/mav0";
  std::system(("mkdir -p " + mav0 + "/imu0 " + mav0 +
               "/state_groundtruth_estimate0").c_str());
  testing::WriteText(mav0 + "/imu0/sensor.yaml", kYaml);
  std::string imu = "#timestamp [ns],wx,wy,wz,ax,ay,az\n";
  std::string truth = "#timestamp,px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz\n";
  for (int k = 0; k <= 800; ++k) {
    const std::string t = std::to_string(1000000000000LL + 5000000LL * k);
    imu += t + ",0.001,-0.002,0.003,0.0,0.0,9.81\n";
    truth += t + ",1,2,3,1,0,0,0,0,0,0,0.001,-0.002,0.003,0,0,0\n";
  }
  testing::WriteText(mav0 + "/imu0/data.csv", imu);
  testing::WriteText(mav0 + "/state_groundtruth_estimate0/data.csv", truth);
  return dir + "/seq";
}

TEST(RecordedCommand, DrawsFixesAndSolves) {
  const std::string dir = testing::MakeTestDirectory();
  const std::string seq = WriteStillFolder(dir);
  const auto fixes = RunLieslam(
      "fixes " + seq + " --output=" + dir + "/fixes.csv --rate=10 --sigma=0.02 --seed=3",
      dir);
  ASSERT_EQ(fixes.exit_status, 0) << fixes.err;
  EXPECT_NE(fixes.out.find("synthetic aiding"), std::string::npos);
  const auto solve = RunLieslam("slam --data=" + seq + " --fixes=" + dir +
                                    "/fixes.csv --output=" + dir + "/out.tum" +
                                    " --sigma_output=" + dir + "/sigmas.csv" +
                                    " --evaluation_output=" + dir + "/eval.csv",
                                dir);
  ASSERT_EQ(solve.exit_status, 0) << solve.err << solve.out;
  EXPECT_NE(solve.out.find("start: rest"), std::string::npos) << solve.out;
  EXPECT_NE(solve.out.find("smoother"), std::string::npos);
  EXPECT_EQ(solve.out.find("nan"), std::string::npos) << solve.out;
  EXPECT_TRUE(testing::FileExists(dir + "/out.tum"));
  EXPECT_TRUE(testing::FileExists(dir + "/sigmas.csv"));
  EXPECT_NE(testing::ReadText(dir + "/eval.csv").find("smoother,"), std::string::npos);
  const auto compare = RunLieslam(
      "compare --data=" + seq + " --fixes=" + dir + "/fixes.csv", dir);
  ASSERT_EQ(compare.exit_status, 0) << compare.err << compare.out;
  EXPECT_NE(compare.out.find(" 6 thesis right"), std::string::npos) << compare.out;
  EXPECT_NE(compare.out.find(" 3 exact  forster"), std::string::npos) << compare.out;
}

// Edits one file of the folder, then expects the message, exit 1 and no
// output.
void ExpectRefused(const std::string& file, const std::string& from,
                   const std::string& to, const std::string& message) {
  const std::string dir = testing::MakeTestDirectory();
  const std::string seq = WriteStillFolder(dir);
  ASSERT_EQ(RunLieslam("fixes " + seq + " --output=" + dir + "/fixes.csv", dir)
                .exit_status,
            0);
  const std::string path = file == "fixes" ? dir + "/fixes.csv" : seq + "/mav0/" + file;
  std::string text = testing::ReadText(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  testing::WriteText(path, text);
  const auto result = RunLieslam("slam --data=" + seq + " --fixes=" + dir +
                                     "/fixes.csv --output=" + dir + "/out.tum",
                                 dir);
  EXPECT_EQ(result.exit_status, 1) << result.out;
  EXPECT_NE(result.err.find(message), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  EXPECT_FALSE(testing::FileExists(dir + "/out.tum"));
}

TEST(RecordedCommand, RefusesBadInput) {
  ExpectRefused("imu0/data.csv", "1000010000000,", "1000005000000,",
                "imu0/data.csv:4: timestamp 1000005000000 repeats the previous one");
  ExpectRefused("imu0/data.csv", "1000015000000,0.001", "1000015000000,nan",
                "imu0/data.csv:5: column 'wx': 'nan' is not finite");
  ExpectRefused("imu0/data.csv", "1000015000000,0.001,-0.002,", "1000015000000,0.001,",
                "imu0/data.csv:5: expected 7 fields, got 6");
  ExpectRefused("imu0/data.csv", "\n1004000000000,", "\n1004500000000,",
                "imu0/data.csv:802: IMU gap of 0.505");
  ExpectRefused("imu0/sensor.yaml", "gyroscope_random_walk: 2.0e-05\n", "",
                "imu0/sensor.yaml: missing key 'gyroscope_random_walk'");
  ExpectRefused("imu0/sensor.yaml", "3.0e-3", "0",
                "imu0/sensor.yaml:4: accelerometer_random_walk must be positive, got 0");
  ExpectRefused("fixes", "\n1000000000000,", "\n999000000000,",
                "fixes.csv:2: fix at 999000000000 ns is outside the IMU's span");
}

// A bad noise scale is a usage error (exit 2), found before any file is read.
TEST(RecordedCommand, RefusesABadNoiseScale) {
  const std::string dir = testing::MakeTestDirectory();
  const std::string seq = WriteStillFolder(dir);
  ASSERT_EQ(RunLieslam("fixes " + seq + " --output=" + dir + "/fixes.csv", dir)
                .exit_status,
            0);
  for (const std::string scale : {"0", "1,2", "1,2,3,-4", "x"}) {
    const auto result =
        RunLieslam("slam --data=" + seq + " --fixes=" + dir +
                       "/fixes.csv --imu_noise_scale=" + scale +
                       " --output=" + dir + "/out.tum",
                   dir);
    EXPECT_EQ(result.exit_status, 2) << scale << result.out;
    EXPECT_NE(result.err.find("--imu_noise_scale must be S or G,A,GW,AW"),
              std::string::npos)
        << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_FALSE(testing::FileExists(dir + "/out.tum"));
  }
}

// The number after "final cost " in a solve's output (NaN without one).
double FinalCost(const std::string& out) {
  const size_t at = out.find("final cost ");
  return at == std::string::npos ? std::nan("")
                                 : std::atof(out.c_str() + at + 11);
}

// Every start the smoother takes reaches the one minimum; a start it does
// not take is a usage error before any file is written.
TEST(RecordedCommand, StartsFromDeadReckoningTheFilterOrWindows) {
  const std::string dir = testing::MakeTestDirectory();
  const std::string seq = WriteStillFolder(dir);
  ASSERT_EQ(RunLieslam("fixes " + seq + " --output=" + dir + "/fixes.csv", dir)
                .exit_status,
            0);
  const std::string solve = "slam --data=" + seq + " --fixes=" + dir + "/fixes.csv";
  const auto dead_reckoning = RunLieslam(solve, dir);
  ASSERT_EQ(dead_reckoning.exit_status, 0) << dead_reckoning.err;
  EXPECT_NE(dead_reckoning.out.find("init dead_reckoning"), std::string::npos);
  const double cost = FinalCost(dead_reckoning.out);
  ASSERT_GT(cost, 0.0) << dead_reckoning.out;
  for (const std::string init : {"filter", "incremental"}) {
    const auto result = RunLieslam(solve + " --init=" + init, dir);
    ASSERT_EQ(result.exit_status, 0) << init << result.err;
    EXPECT_NE(result.out.find("init " + init), std::string::npos) << result.out;
    // Both converge (function tolerance 1e-12) on one well-posed problem.
    EXPECT_NEAR(FinalCost(result.out), cost, 1e-9 * cost) << init;
  }
  const auto compare = RunLieslam(
      "compare --data=" + seq + " --fixes=" + dir + "/fixes.csv --init=filter", dir);
  ASSERT_EQ(compare.exit_status, 0) << compare.err;
  EXPECT_NE(compare.out.find("init filter"), std::string::npos) << compare.out;
  for (const std::string init : {"truth", "compare", "x"}) {
    const auto result =
        RunLieslam(solve + " --init=" + init + " --output=" + dir + "/out.tum", dir);
    EXPECT_EQ(result.exit_status, 2) << init << result.out;
    EXPECT_NE(result.err.find("--init must be dead_reckoning, incremental or "
                              "filter, got '" + init + "'"),
              std::string::npos)
        << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_FALSE(testing::FileExists(dir + "/out.tum"));
  }
}

TEST(RecordedCommand, SolvesAnEurocSequenceWithinTheFixSigma) {
  LIESLAM_SKIP_WITHOUT_DATA("euroc/V2_01_easy/fixes/position_10hz_sigma0.02.csv");
  const std::string dir = testing::MakeTestDirectory();
  const std::string seq = testing::DataFile("euroc/V2_01_easy");
  const auto result = RunLieslam(
      "slam --data=" + seq + " --fixes=" + seq + "/fixes/position_10hz_sigma0.02.csv",
      dir);
  ASSERT_EQ(result.exit_status, 0) << result.err << result.out;
  // "smoother   ATT/MAX   VEL/MAX   POS/MAX ...": the position RMSE.
  const size_t row = result.out.find("\nsmoother");
  ASSERT_NE(row, std::string::npos) << result.out;
  std::istringstream fields(result.out.substr(row + 1));
  std::string name, attitude, velocity, position;
  fields >> name >> attitude >> velocity >> position;
  EXPECT_LT(std::atof(position.c_str()), 0.02) << result.out;
}

}  // namespace
}  // namespace lieslam
