// The marginal-sigma CSV of `lieslam slam --sigma_output`: its comment and
// header lines, one row per pose at full precision, and an atomic write.
#include "lieslam/io/sigma_csv.h"

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "testing/command_line.h"

namespace lieslam {
namespace {

TEST(WritePoseSigmas, WritesTheHeaderAndOneRowPerPose) {
  const std::string path = testing::MakeTestDirectory() + "/sigmas.csv";
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 0.1, 0.2, 0.3, 1.0, 2.0, 1.0 / 3.0;
  WritePoseSigmas(path, {0.5, 1.25}, {sigma, 2.0 * sigma});
  const std::string text = testing::ReadText(path);
  EXPECT_EQ(text,
            "# marginal sigmas of the attitude error about the body axes (rad) "
            "and the position error along the world axes (m)\n"
            "t,attitude_x,attitude_y,attitude_z,position_x,position_y,"
            "position_z\n"
            "0.5,0.10000000000000001,0.20000000000000001,0.29999999999999999,"
            "1,2,0.33333333333333331\n"
            "1.25,0.20000000000000001,0.40000000000000002,0.59999999999999998,"
            "2,4,0.66666666666666663\n");
}

TEST(WritePoseSigmas, LeavesNoFileWhenTheFolderIsMissing) {
  const std::string path =
      testing::MakeTestDirectory() + "/no/such/folder/sigmas.csv";
  EXPECT_ANY_THROW(
      WritePoseSigmas(path, {0.0}, {Eigen::Matrix<double, 6, 1>::Zero()}));
}

TEST(WriteStateSigmas, WritesFifteenColumnsAndRefusesMismatchedLengths) {
  const std::string dir = testing::MakeTestDirectory();
  Eigen::Matrix<double, 15, 1> sigma;
  for (int a = 0; a < 15; ++a) sigma(a) = 0.5 * (a + 1);
  WriteStateSigmas(dir + "/states.csv", {0.0, 0.01}, {sigma, sigma});
  const std::string text = testing::ReadText(dir + "/states.csv");
  EXPECT_NE(text.find("\nt,attitude_x,attitude_y,attitude_z,velocity_x,"
                      "velocity_y,velocity_z,position_x,position_y,position_z,"
                      "gyro_bias_x,gyro_bias_y,gyro_bias_z,accel_bias_x,"
                      "accel_bias_y,accel_bias_z\n0,0.5,1,1.5,"),
            std::string::npos)
      << text;
  try {
    WriteStateSigmas(dir + "/short.csv", {0.0, 0.01}, {sigma});
    FAIL() << "wrote 2 stamps with 1 row of sigmas";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 stamps for 1 rows of sigmas"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::ifstream(dir + "/short.csv").good());
}

}  // namespace
}  // namespace lieslam
