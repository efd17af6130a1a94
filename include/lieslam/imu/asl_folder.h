// Recorded IMU data in the ASL folder layout of EuRoC MAV, TUM-VI and
// Kalibr's CSV export (docs/LOG_FORMAT.md, "Recorded data"):
//
//   DIR[/mav0]/imu0/data.csv     timestamp [ns], gyro x y z [rad/s],
//                                accelerometer x y z [m/s^2] (sensor frame S)
//   DIR[/mav0]/imu0/sensor.yaml  the noise densities and random walks as
//                                Kalibr states them, rate_hz, T_BS
//   ground truth, the first present of
//     state_groundtruth_estimate0/data.csv  timestamp, p_RS_R (3), q_RS
//         (w x y z), v_RS_R (3), b_w (3), b_a (3): the full state
//     mocap0/data.csv                       timestamp, p (3), q (w x y z)
//     leica0/data.csv                       timestamp, p (3) (a prism's
//         position, which is not the IMU's: EuRoC's Leica tracker)
//
// The biases of the ground truth are the dataset's (sample = true + b);
// lieslam's state carries -b (true = sample + bias, docs/THEORY.md 11), and
// lieslam/imu/recording.h converts when it compares. Timestamps stay integer
// nanoseconds. Every error is an InputError
// "FILE:LINE: what": a missing or non-numeric field, NaN or infinity,
// timestamps not strictly increasing, an IMU gap of more than
// AslReadOptions::max_gap_periods median sample periods (a longer gap is not
// a sample the zero-order hold of the preintegration can bridge honestly:
// cut the log there), a sensor.yaml without one of the four noise keys or
// with a non-positive value.
#ifndef LIESLAM_IMU_ASL_FOLDER_H_
#define LIESLAM_IMU_ASL_FOLDER_H_

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lieslam/lie/se3.h"
#include "lieslam/models/imu_noise_density.h"

namespace lieslam::imu {

struct RecordedSample {
  std::int64_t stamp = 0;  // ns
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2
};

// What the ground truth gives: every field, the pose, or a position only.
enum class GroundTruthKind { kNone, kState, kPose, kPosition };
const char* GroundTruthKindName(GroundTruthKind kind);

// One ground-truth row; the fields its kind does not give stay zero
// (attitude identity).
struct GroundTruthSample {
  std::int64_t stamp = 0;  // ns
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body to world
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

struct GroundTruth {
  GroundTruthKind kind = GroundTruthKind::kNone;
  std::string file;
  std::vector<GroundTruthSample> samples;  // stamps strictly increasing
};

struct SensorYaml {
  ImuNoiseDensity noise;
  double rate_hz = 0.0;  // 0: not stated
  SE3d body_from_sensor;  // T_BS; identity when not stated
};

struct Recording {
  std::string folder;  // the mav0 folder read
  std::vector<RecordedSample> samples;
  SensorYaml sensor;
  GroundTruth truth;
  double median_period = 0.0;  // s
};

struct AslReadOptions {
  // An IMU gap of more than this many median sample periods is refused.
  double max_gap_periods = 5.0;
};

// DIR is a sequence folder holding mav0/, or mav0/ itself.
Recording ReadAslFolder(const std::string& dir, const AslReadOptions& options = {});

// The parts, for tests and fuzzing; `name` is the file name of the messages.
SensorYaml ReadSensorYaml(std::istream& in, const std::string& name);
std::vector<RecordedSample> ReadImuCsv(std::istream& in, const std::string& name,
                                       const AslReadOptions& options = {});
GroundTruth ReadGroundTruthCsv(std::istream& in, const std::string& name,
                               GroundTruthKind kind);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_ASL_FOLDER_H_
