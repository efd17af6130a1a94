// An IMU + landmark batch problem as lieslam reads it from a log
// (docs/LOG_FORMAT.md) or gets it from the simulator: the inputs, the
// relative-position measurements, the noise, the prior on X_0 and, optionally,
// the ground truth.
#ifndef LIESLAM_IMU_DATASET_H_
#define LIESLAM_IMU_DATASET_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "lieslam/models/imu_noise_density.h"
#include "lieslam/models/imu_process_model.h"
#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/models/prior.h"

namespace lieslam::imu {

// y = C_k^T (p_j - r_k) + nu, nu ~ N(0, sigma_y^2 I), taken at state k.
struct LandmarkMeasurement {
  int state = 0;
  int landmark = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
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
  // Ground truth: empty, or one per state / landmark.
  std::vector<ExtendedPoseBiasd> true_states;
  std::vector<Eigen::Vector3d> true_landmarks;

  int num_states() const { return static_cast<int>(inputs.size()) + 1; }
  bool has_truth() const {
    return !true_states.empty() && !true_landmarks.empty();
  }
};

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_DATASET_H_
