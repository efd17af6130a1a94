// Version 2 of the log format, model gyro_velocity: bit-exact round trip, the
// solve from a written log equals the in-memory solve, and one test per
// class of bad input (message "FILE:LINE: ...").
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/text_edit.h"

#include "lieslam/gyro_velocity/batch_slam.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/gyro_velocity/simulator.h"
#include "lieslam/imu/imu_log.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/io/input_error.h"

namespace lieslam::gyro_velocity {
namespace {

SimulationOptions SmallScenario() {
  SimulationOptions options;
  options.duration = 2.0;
  options.num_landmarks = 6;
  return options;
}

std::string ToText(const Dataset& data) {
  std::ostringstream out;
  WriteGyroVelocityLog(data, out);
  return out.str();
}

Dataset FromText(const std::string& text) {
  std::istringstream in(text);
  return ReadGyroVelocityLog(in, "mem");
}

TEST(GyroVelocityLog, RoundTripIsBitExact) {
  const Dataset data = Simulate(SmallScenario());
  ASSERT_GT(data.measurements.size(), 20u);
  const Dataset read = FromText(ToText(data));
  // (EXPECT_TRUE: a failure would print two long strings.)
  EXPECT_TRUE(ToText(read) == ToText(data));
  ASSERT_EQ(read.num_poses(), data.num_poses());
  EXPECT_EQ(read.inputs.back().velocity, data.inputs.back().velocity);
  EXPECT_EQ(read.inputs.back().dt, data.inputs.back().dt);
  EXPECT_EQ(read.measurements.back().pixels, data.measurements.back().pixels);
  EXPECT_EQ(read.true_poses.back().vectors(), data.true_poses.back().vectors());
  EXPECT_EQ(read.true_poses.back().quaternion().coeffs(),
            data.true_poses.back().quaternion().coeffs());
  EXPECT_EQ(read.camera.camera_in_vehicle.quaternion().coeffs(),
            data.camera.camera_in_vehicle.quaternion().coeffs());
  EXPECT_EQ(read.camera.baseline, data.camera.baseline);
  EXPECT_EQ(read.pixel_variances, data.pixel_variances);
  EXPECT_EQ(read.input_variances, data.input_variances);
  EXPECT_EQ(read.prior.sigma, data.prior.sigma);
  EXPECT_EQ(read.known_landmarks.back(), data.known_landmarks.back());
  EXPECT_EQ(read.PoseTimes(), data.PoseTimes());
}

TEST(GyroVelocityLog, SolveFromTheLogEqualsTheInMemorySolve) {
  const Dataset data = Simulate(SmallScenario());
  const Dataset read = FromText(ToText(data));
  for (const LandmarkMode landmarks :
       {LandmarkMode::kKnown, LandmarkMode::kEstimated}) {
    ProblemOptions options;
    options.landmarks = landmarks;
    options.perturbation = Perturbation::kLeft;
    SlamProblem a(data, options, DeadReckon(data, options));
    SlamProblem b(read, options, DeadReckon(read, options));
    const SolveReport solved_a = Solve(a, SolveOptions());
    const SolveReport solved_b = Solve(b, SolveOptions());
    EXPECT_TRUE(solved_a.converged);
    EXPECT_EQ(solved_a.final_cost, solved_b.final_cost);
    EXPECT_EQ(a.estimate().states.back().vectors(),
              b.estimate().states.back().vectors());
    EXPECT_EQ(a.estimate().landmarks.back(), b.estimate().landmarks.back());
  }
}

std::string ErrorOf(const std::string& text) {
  try {
    FromText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string Edit(const std::string& text, const std::string& record,
                 const std::string& replacement) {
  return testing::ReplaceFirstLine(text, record, replacement);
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

class GyroVelocityLogBadInput : public ::testing::Test {
 protected:
  std::string ErrorAt(const std::string& record, const std::string& replacement) {
    std::istringstream in(Edit(good_, record, replacement));
    try {
      ReadGyroVelocityLog(in, "bad");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string At(const std::string& record) {
    return "bad:" + std::to_string(LineOf(good_, record)) + ": ";
  }
  const std::string good_ = ToText(Simulate(SmallScenario()));
};

TEST_F(GyroVelocityLogBadInput, VersionAndModel) {
  EXPECT_EQ(ErrorAt("model", "model lidar"),
            "bad:2: unknown model 'lidar' (imu, gyro_velocity or se3_landmarks)");
  EXPECT_EQ(ErrorAt("model", ""),
            "bad:2: the record after 'lieslam-log 2' must be 'model imu' or "
            "'model gyro_velocity'");
  EXPECT_EQ(ErrorAt("model", "model imu"),
            "bad:2: an IMU log, not a gyro_velocity log");
  // And the IMU reader refuses a gyro_velocity log.
  std::istringstream in(good_);
  try {
    imu::ReadImuLog(in, "bad");
    ADD_FAILURE() << "read a gyro_velocity log as an IMU log";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "bad:2: a gyro_velocity log, not an IMU log");
  }
}

TEST_F(GyroVelocityLogBadInput, CameraRecords) {
  EXPECT_EQ(ErrorAt("camera ", "camera 484 484 320 240"),
            At("camera ") + "'camera' needs 5 values, got 4");
  EXPECT_EQ(ErrorAt("camera ", "camera 484 484 320 240 0"),
            At("camera ") + "baseline must be positive");
  EXPECT_EQ(ErrorAt("camera ", "camera 484 nan 320 240 0.2"),
            At("camera ") + "value 2 of 'camera' is not a finite number: 'nan'");
  EXPECT_EQ(ErrorAt("camera_in_vehicle", "camera_in_vehicle 0 0 0 2 0 0 0"),
            At("camera_in_vehicle") + "quaternion is not unit");
}

TEST_F(GyroVelocityLogBadInput, NoisePriorAndHeaderOrder) {
  EXPECT_EQ(ErrorAt("noise", "noise 1 1 1 1 1 1 1 1 1 -1"),
            At("noise") + "noise variances must be positive");
  EXPECT_EQ(ErrorAt("prior", "prior 0 0 0 1 0 0 0 1 1 1 1 1 0"),
            At("prior") + "prior sigma must be positive");
  EXPECT_EQ(ErrorAt("landmarks", "landmarks 6\nlandmarks 6"),
            "bad:" + std::to_string(LineOf(good_, "landmarks") + 1) +
                ": duplicate 'landmarks' record");
  EXPECT_EQ(ErrorAt("start_time", ""),
            At("start_time") +
                "data record before the header (camera, camera_in_vehicle, "
                "noise, prior, landmarks, start_time) is complete");
  const std::string late = good_ + "camera 1 1 1 1 1\n";
  EXPECT_NE(ErrorOf(late).find(": header record 'camera' after data"),
            std::string::npos);
}

TEST_F(GyroVelocityLogBadInput, DataRecords) {
  EXPECT_EQ(ErrorAt("gyrovel", "gyrovel 0.5 0.05 0 0 0 0 0 0"),
            At("gyrovel") + "gyrovel time 0.5 out of order: expected 0.000000");
  EXPECT_EQ(ErrorAt("gyrovel", "gyrovel 0 0 0 0 0 0 0 0"),
            At("gyrovel") + "gyrovel dt must be positive");
  EXPECT_EQ(ErrorAt("gyrovel", "gyrovel 0 0.05 0 0 0 0 0"),
            At("gyrovel") + "'gyrovel' needs 8 values, got 7");
  EXPECT_EQ(ErrorAt("stereo", "stereo 0 1 300 200 280"),
            At("stereo") + "'stereo' needs 6 values, got 5");
  EXPECT_EQ(ErrorAt("stereo", "stereo 5 1 300 200 280 200"),
            At("stereo") + "stereo at pose 5 before the gyrovel record that "
                           "reaches it");
  EXPECT_EQ(ErrorAt("stereo", "stereo 0 6 300 200 280 200"),
            At("stereo") + "landmark 6 out of range (landmarks 6)");
  EXPECT_EQ(ErrorAt("landmark 0", "landmark 1 0 0 0"),
            At("landmark 0") + "landmark 1 out of order: expected 0");
  EXPECT_EQ(ErrorAt("landmark 0", "landmark 0 0 0"),
            At("landmark 0") + "'landmark' needs 4 values, got 3");
  // Deleting true_pose 1 shifts true_pose 2 up one line.
  EXPECT_EQ(ErrorAt("true_pose 1 ", ""),
            "bad:" + std::to_string(LineOf(good_, "true_pose 2 ") - 1) +
                ": true_pose 2 out of order: expected 1");
  EXPECT_EQ(ErrorAt("true_pose 0", "true_pose 0 0 0 0 1.1 0 0 0"),
            At("true_pose 0") + "quaternion is not unit");
  EXPECT_EQ(ErrorAt("landmark 5", "landmark 5 0 0 0\nbogus 1"),
            "bad:" + std::to_string(LineOf(good_, "landmark 5") + 1) +
                ": unknown record 'bogus'");
}

TEST_F(GyroVelocityLogBadInput, StereoOutOfOrder) {
  // Move the first stereo record of pose 1 or later to after the last pose.
  const int line = LineOf(good_, "stereo 1 ");
  ASSERT_GT(line, 0);
  std::istringstream in(good_);
  std::string moved, text;
  for (std::string l; std::getline(in, l);) {
    if (moved.empty() && l.rfind("stereo 1 ", 0) == 0) {
      moved = l;
      continue;
    }
    text += l + "\n";
  }
  EXPECT_NE(ErrorOf(text + moved + "\n").find("stereo pose 1 out of order"),
            std::string::npos);
}

TEST_F(GyroVelocityLogBadInput, CountsAtTheEnd) {
  // The last true_pose removed: one fewer than the poses.
  std::string text = good_;
  const size_t last = text.rfind("\ntrue_pose ");
  text.erase(last + 1, text.find('\n', last + 1) - last);
  EXPECT_NE(ErrorOf(text).find("true_pose records for"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(good_, "landmark 5", "")).find(
                "landmark records for 5 landmarks, but 'landmarks' says 6"),
            std::string::npos);
}

}  // namespace
}  // namespace lieslam::gyro_velocity
