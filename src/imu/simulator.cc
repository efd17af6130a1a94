#include "lieslam/imu/simulator.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "lieslam/models/simulation_length.h"
#include "src/imu/nominal_path.h"
#include "src/models/random_streams.h"

namespace lieslam::imu {
namespace {

// Body rate about all three axes (roll, pitch and yaw all vary).
Eigen::Vector3d NominalBodyRate(double t) {
  return {0.3 * std::sin(0.9 * t), 0.25 * std::cos(0.6 * t),
          0.4 + 0.1 * std::sin(0.3 * t)};
}

}  // namespace

Dataset Simulate(const SimulationOptions& options) {
  if (!(options.duration > 0.0) || !(options.imu_rate > 0.0) ||
      !(options.measurement_rate > 0.0) || options.num_landmarks < 0) {
    throw std::invalid_argument("Simulate: duration, rates must be positive");
  }
  const double ratio = options.imu_rate / options.measurement_rate;
  const int steps_per_measurement = static_cast<int>(std::lround(ratio));
  if (steps_per_measurement < 1 || std::abs(ratio - steps_per_measurement) > 1e-9) {
    throw std::invalid_argument(
        "Simulate: measurement_rate must divide imu_rate");
  }
  const int num_steps =
      SimulatedSteps(options.duration, options.imu_rate, "Simulate");
  const double dt = 1.0 / options.imu_rate;

  std::mt19937_64 geometry = Stream(options.seed, 0);
  std::mt19937_64 noise = Stream(options.seed, 1);
  std::mt19937_64 prior_noise = Stream(options.seed, 2);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  Dataset data;
  data.gravity = options.gravity;
  data.noise = options.noise;
  data.num_landmarks = options.num_landmarks;

  // True initial state: tilted attitude, nominal velocity, biases of a few
  // hundredths (geometry stream).
  const Eigen::Vector3d initial_bias_gyro = 0.02 * Normal3(geometry, normal);
  const Eigen::Vector3d initial_bias_accel = 0.05 * Normal3(geometry, normal);
  ExtendedPoseBiasd x = ExtendedPoseBiasd::FromUnitQuaternionAndVectors(
      rotation::ExpQuaternion<double>(Eigen::Vector3d(0.1, -0.2, 0.3)),
      (ExtendedPoseBiasd::Vectors() << nominal_path::Velocity(0.0),
       Eigen::Vector3d::Zero(), initial_bias_gyro, initial_bias_accel)
          .finished());
  data.true_states.reserve(num_steps + 1);
  data.true_states.push_back(x);

  const Matrix15 process_sqrt =
      ProcessCovariance(options.noise, dt).llt().matrixL();
  data.inputs.reserve(num_steps);
  for (int k = 0; k < num_steps; ++k) {
    const double t = k * dt;
    ImuInput input;
    input.dt = dt;
    input.gyro = NominalBodyRate(t) - x.bias(epb::kGyro);
    input.accel = x.rotation().transpose() *
                      (nominal_path::Acceleration(t) - options.gravity) -
                  x.bias(epb::kAccel);
    Vector15 standard;
    for (int i = 0; i < epb::kDof; ++i) standard(i) = normal(noise);
    const Vector15 w = options.noise_scale * (process_sqrt * standard);
    x = Propagate(x, input, options.gravity) * ExtendedPoseBiasd::Exp(w);
    // Keep the quaternion unit to 1e-16 rather than letting 1000 products
    // drift, so that the log format stores it exactly.
    x.Normalize();
    data.inputs.push_back(input);
    data.true_states.push_back(x);
  }

  // Landmarks 2 to 4 m from points spread evenly along the path.
  for (int j = 0; j < options.num_landmarks; ++j) {
    const int anchor = (j * num_steps) / std::max(1, options.num_landmarks);
    Eigen::Vector3d direction = Normal3(geometry, normal);
    direction.normalize();
    const double distance = 2.0 + 2.0 * uniform(geometry);
    data.true_landmarks.push_back(
        data.true_states[anchor].vector(epb::kPosition) + distance * direction);
  }

  // Measurements at k = 0, steps_per_measurement, ... in landmark order; the
  // noise stream continues after the process noise of all steps.
  for (int k = 0; k <= num_steps; k += steps_per_measurement) {
    const ExtendedPoseBiasd& truth = data.true_states[k];
    for (int j = 0; j < options.num_landmarks; ++j) {
      const Eigen::Vector3d nu =
          options.noise_scale * options.noise.landmark * Normal3(noise, normal);
      const Eigen::Vector3d relative =
          data.true_landmarks[j] - truth.vector(epb::kPosition);
      if (options.max_range > 0.0 && relative.norm() > options.max_range) {
        continue;
      }
      data.measurements.push_back(
          {k, j, truth.rotation().transpose() * relative + nu});
    }
  }

  data.prior.mean = data.true_states.front();
  data.prior.mean.bias(epb::kGyro) += options.noise_scale *
                                      options.bias_prior_sigma *
                                      Normal3(prior_noise, normal);
  data.prior.mean.bias(epb::kAccel) += options.noise_scale *
                                       options.bias_prior_sigma *
                                       Normal3(prior_noise, normal);
  data.prior.sigma.head<9>().setConstant(options.pose_prior_sigma);
  data.prior.sigma.tail<6>().setConstant(options.bias_prior_sigma);
  return data;
}

}  // namespace lieslam::imu
