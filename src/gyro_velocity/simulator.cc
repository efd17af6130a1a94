#include "lieslam/gyro_velocity/simulator.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "lieslam/lie/rotation_math.h"
#include "lieslam/models/simulation_length.h"
#include "src/models/random_streams.h"

namespace lieslam::gyro_velocity {
namespace {

// The vehicle circles the origin counter-clockwise at kRadius, x forward,
// y towards the centre, z up, with a gentle roll and pitch.
constexpr double kRadius = 2.0;  // m
constexpr double kSpeed = 0.5;   // m/s
// Landmarks uniform in a box of these half-widths (m) around the origin.
constexpr double kClusterHalfWidth = 0.8;
constexpr double kClusterHalfHeight = 0.4;
constexpr double kImageWidth = 640.0;   // px
constexpr double kImageHeight = 480.0;  // px

Eigen::Vector3d NominalBodyRate(double t) {
  return {0.05 * std::sin(1.3 * t), 0.05 * std::cos(0.9 * t), kSpeed / kRadius};
}

Eigen::Vector3d NominalBodyVelocity(double t) {
  return {kSpeed, 0.0, 0.02 * std::sin(0.7 * t)};
}

StereoCamera StarryNightLikeCamera() {
  StereoCamera camera;
  camera.fu = 484.5;
  camera.fv = 484.5;
  camera.cu = 321.7;
  camera.cv = 247.5;
  camera.baseline = 0.24;
  // Optical axis (camera z) along the vehicle's y, towards the centre;
  // camera x along the vehicle's x, camera y down.
  Eigen::Matrix3d C_v_c;
  C_v_c << 1, 0, 0,  //
      0, 0, 1,       //
      0, -1, 0;
  camera.camera_in_vehicle = SE3d(Eigen::Quaterniond(C_v_c),
                                  Eigen::Vector3d(0.0, 0.1, 0.05));
  return camera;
}

bool InImage(const Vector4d& pixels) {
  return pixels(0) >= 0 && pixels(0) < kImageWidth && pixels(2) >= 0 &&
         pixels(2) < kImageWidth && pixels(1) >= 0 && pixels(1) < kImageHeight;
}

}  // namespace

Dataset Simulate(const SimulationOptions& options) {
  if (!(options.duration > 0.0) || !(options.rate > 0.0) ||
      options.num_landmarks < 0 || !(options.noise_scale >= 0.0) ||
      !(options.input_variances.array() > 0.0).all() ||
      !(options.pixel_variances.array() > 0.0).all()) {
    throw std::invalid_argument(
        "Simulate: duration, rate and the variances must be positive, "
        "num_landmarks and noise_scale not negative");
  }
  std::mt19937_64 geometry = Stream(options.seed, 0);
  std::mt19937_64 input_noise = Stream(options.seed, 1);
  std::mt19937_64 pixel_noise = Stream(options.seed, 2);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);

  Dataset data;
  data.camera = StarryNightLikeCamera();
  data.input_variances = options.input_variances;
  data.pixel_variances = options.pixel_variances;
  data.num_landmarks = options.num_landmarks;
  for (int j = 0; j < options.num_landmarks; ++j) {
    const double x = kClusterHalfWidth * uniform(geometry);
    const double y = kClusterHalfWidth * uniform(geometry);
    const double z = kClusterHalfHeight * uniform(geometry);
    data.known_landmarks.emplace_back(x, y, z);
  }

  const int num_steps =
      SimulatedSteps(options.duration, options.rate, "Simulate");
  const Eigen::Vector3d input_sigma_gyro =
      data.input_variances.head<3>().cwiseSqrt();
  const Eigen::Vector3d input_sigma_velocity =
      data.input_variances.tail<3>().cwiseSqrt();
  SE3d truth(rotation::ExpQuaternion<double>(Eigen::Vector3d(0, 0, M_PI / 2)),
             Eigen::Vector3d(kRadius, 0.0, 0.0));
  data.true_poses.push_back(truth);
  double t = 0.0;
  for (int k = 0; k < num_steps; ++k) {
    Input input;
    input.dt = (k % 2 == 0 ? 0.8 : 1.2) / options.rate;
    const Eigen::Vector3d w_gyro = options.noise_scale *
                                   input_sigma_gyro.cwiseProduct(
                                       Normal3(input_noise, normal));
    const Eigen::Vector3d w_velocity = options.noise_scale *
                                       input_sigma_velocity.cwiseProduct(
                                           Normal3(input_noise, normal));
    input.gyro = NominalBodyRate(t) - w_gyro;
    input.velocity = NominalBodyVelocity(t) - w_velocity;
    truth = PropagateGyroVelocity(truth, input.gyro + w_gyro,
                                  input.velocity + w_velocity, input.dt);
    // Keep the quaternion unit to 1e-16 so that the log stores it exactly.
    truth.Normalize();
    data.inputs.push_back(input);
    data.true_poses.push_back(truth);
    t += input.dt;
  }

  const Vector4d pixel_sigma = data.pixel_variances.cwiseSqrt();
  for (int k = 0; k < data.num_poses(); ++k) {
    const SE3d camera_in_world =
        data.true_poses[k] * data.camera.camera_in_vehicle;
    for (int j = 0; j < options.num_landmarks; ++j) {
      Vector4d standard;
      for (int i = 0; i < 4; ++i) standard(i) = normal(pixel_noise);
      const Eigen::Vector3d point =
          camera_in_world.Inverse().Act(data.known_landmarks[j]);
      if (point.z() < 0.1) continue;
      const Vector4d pixels =
          data.camera.Project<double>(point) +
          options.noise_scale * pixel_sigma.cwiseProduct(standard);
      if (InImage(pixels)) data.measurements.push_back({k, j, pixels});
    }
  }
  data.prior.mean = data.true_poses.front();
  data.prior.sigma.setConstant(1e-3);
  return data;
}

}  // namespace lieslam::gyro_velocity
