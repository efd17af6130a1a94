// An IMU batch problem as lieslam reads it from a log (docs/LOG_FORMAT.md),
// gets it from the simulator or builds it from a recording
// (lieslam/imu/recording.h): the inputs, the aiding measurements (landmark
// sightings; position, pose and relative-pose fixes), the noise, the prior on
// X_0 and, optionally, the ground truth.
#ifndef LIESLAM_IMU_DATASET_H_
#define LIESLAM_IMU_DATASET_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "lieslam/models/imu_noise_density.h"
#include "lieslam/models/imu_process_model.h"
#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se3.h"
#include "lieslam/models/prior.h"

namespace lieslam::imu {

// y = C_k^T (p_j - r_k) + nu, nu ~ N(0, sigma_y^2 I), taken at state k.
struct LandmarkMeasurement {
  int state = 0;
  int landmark = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// z = r_k + C_k l + nu, nu ~ N(0, covariance): a GNSS antenna or a
// motion-capture marker at lever arm l (body frame) from the IMU, its
// position in the world frame (lieslam/factors/position_fix_factor.h).
struct PositionFix {
  int state = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();
};

// Z = T_k Exp(n), n ~ N(0, covariance) over the SE(3) tangent [phi, rho]:
// the IMU's pose (C_k, r_k) with its noise in the body frame
// (lieslam/factors/pose_fix_factor.h).
struct PoseFix {
  int state = 0;
  SE3d pose;
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
};

// Z = T_i^-1 T_j Exp(n), n ~ N(0, covariance): an odometry's motion of the
// IMU from state i to state j (lieslam/factors/pose_fix_factor.h).
struct RelativePoseFix {
  int first_state = 0;
  int second_state = 0;
  SE3d relative;
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Matrix<double, 6, 6>::Identity();
};

struct Dataset {
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  ImuNoise noise;
  // The same IMU in datasheet units, when the data states it (the continuous
  // simulator, recorded logs); the keyframe solve uses it, and otherwise
  // derives it from `noise` at the nominal sample period
  // (NoiseDensityOf in lieslam/imu/preintegration.h).
  std::optional<ImuNoiseDensity> noise_density;
  // On X_0, tangent order [phi, nu, rho, beta_g, beta_a]
  // (docs/CONVENTIONS.md).
  Prior<ExtendedPoseBiasd> prior;
  int num_landmarks = 0;
  double start_time = 0.0;
  // inputs[k] drives X_k to X_{k+1}; there are inputs.size() + 1 states.
  std::vector<ImuInput> inputs;
  // Sorted by state (non-decreasing).
  std::vector<LandmarkMeasurement> measurements;
  // Sorted by state (relative ones by second_state); solved on keyframes
  // only (lieslam/imu/keyframes.h).
  std::vector<PositionFix> position_fixes;
  std::vector<PoseFix> pose_fixes;
  std::vector<RelativePoseFix> relative_pose_fixes;
  // Of a recording: each state's time stamp in integer nanoseconds, exact
  // (start_time and the inputs' dt are the same times in seconds, relative to
  // stamps[0]); empty otherwise.
  std::vector<std::int64_t> stamps;
  // Ground truth: empty, or one per state / landmark.
  std::vector<ExtendedPoseBiasd> true_states;
  std::vector<Eigen::Vector3d> true_landmarks;

  int num_states() const { return static_cast<int>(inputs.size()) + 1; }
  bool has_fixes() const {
    return !position_fixes.empty() || !pose_fixes.empty() ||
           !relative_pose_fixes.empty();
  }
  bool has_truth() const {
    return !true_states.empty() && !true_landmarks.empty();
  }
};

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_DATASET_H_
