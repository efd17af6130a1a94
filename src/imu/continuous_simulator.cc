#include "lieslam/imu/continuous_simulator.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "lieslam/lie/rotation_math.h"
#include "lieslam/models/simulation_length.h"
#include "src/imu/nominal_path.h"
#include "src/models/random_streams.h"

namespace lieslam::imu {
namespace {

using nominal_path::Acceleration;
using nominal_path::Position;
using nominal_path::Velocity;

// Body rate about all three axes, each axis the sum of a slow and a faster
// component so that the rate's axis keeps turning (the rotations of
// consecutive instants do not commute, unlike a fixed-axis spin, which
// Exp(dt u) would integrate exactly).
Eigen::Vector3d BodyRate(double t) {
  return {0.3 * std::sin(0.9 * t) + 0.15 * std::sin(2.1 * t + 0.5),
          0.25 * std::cos(0.6 * t) + 0.1 * std::cos(1.7 * t + 1.0),
          0.4 + 0.1 * std::sin(0.3 * t) + 0.08 * std::sin(1.3 * t + 2.0)};
}

// A sub-step count that takes a few seconds to integrate; far more than any
// test or study needs, and it keeps a mistyped --substeps from running for
// hours.
constexpr double kMaxTotalSubsteps = 1e8;

void Require(bool condition, const std::string& message) {
  if (!condition) {
    throw std::invalid_argument("SimulateContinuous: " + message);
  }
}

void Validate(const ContinuousSimulationOptions& o) {
  Require(o.duration > 0.0 && o.imu_rate > 0.0 && o.measurement_rate > 0.0,
          "duration, imu_rate and measurement_rate must be positive");
  Require(o.num_landmarks >= 0, "num_landmarks must be >= 0");
  Require(o.max_range >= 0.0 && std::isfinite(o.max_range),
          "max_range must be >= 0 and finite");
  const double ratio = o.imu_rate / o.measurement_rate;
  Require(std::isfinite(ratio) && std::round(ratio) >= 1.0 &&
              std::abs(ratio - std::round(ratio)) <= 1e-9,
          "measurement_rate must divide imu_rate");
  Require(o.substeps >= 1, "substeps must be >= 1");
  Require(o.time_jitter >= 0.0 && o.time_jitter < 0.5,
          "time_jitter must be in [0, 0.5)");
  Require(o.drop_probability >= 0.0 && o.drop_probability < 1.0,
          "drop_probability must be in [0, 1)");
  try {
    ValidateNoiseDensity(o.noise_density);
  } catch (const std::invalid_argument& e) {
    Require(false, e.what());
  }
  Require(o.sigma_landmark > 0.0 && std::isfinite(o.sigma_landmark),
          "sigma_landmark must be positive and finite");
  Require(o.noise_scale >= 0.0 && std::isfinite(o.noise_scale),
          "noise_scale must be >= 0 and finite");
  Require(o.pose_prior_sigma > 0.0 && std::isfinite(o.pose_prior_sigma) &&
              o.bias_prior_sigma > 0.0 && std::isfinite(o.bias_prior_sigma),
          "prior sigmas must be positive and finite");
  Require(o.gravity.allFinite(), "gravity must be finite");
}

// The kept sample boundaries, in periods T from the start: boundary i at
// (index + offset) T, with the grid index and the jitter offset apart so
// that regular intervals are exactly n T (timing stream).
struct Boundary {
  int index = 0;
  double offset = 0.0;
  double Time(double period) const { return (index + offset) * period; }
};

std::vector<Boundary> SampleBoundaries(const ContinuousSimulationOptions& o,
                                       int num_periods) {
  std::mt19937_64 timing = Stream(o.seed, 4);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  std::vector<Boundary> grid(num_periods + 1);
  for (int i = 0; i <= num_periods; ++i) grid[i].index = i;
  if (o.time_jitter > 0.0) {
    for (int i = 1; i < num_periods; ++i) {
      grid[i].offset = o.time_jitter * uniform(timing);
    }
  }
  // Boundary i starts sample i; dropping sample i removes it, so that sample
  // i - 1 spans [t_{i-1}, t_{i+1}). Samples 0 and num_periods - 1 stay.
  std::vector<Boundary> kept = {grid[0]};
  std::bernoulli_distribution drop(o.drop_probability);
  for (int i = 1; i < num_periods; ++i) {
    const bool dropped =
        o.drop_probability > 0.0 && i + 1 < num_periods && drop(timing);
    if (!dropped) kept.push_back(grid[i]);
  }
  if (num_periods > 0) kept.push_back(grid[num_periods]);
  return kept;
}

}  // namespace

Dataset SimulateContinuous(const ContinuousSimulationOptions& options) {
  Validate(options);
  const int num_periods =
      SimulatedSteps(options.duration, options.imu_rate, "SimulateContinuous");
  Require(
      static_cast<double>(num_periods) * options.substeps <= kMaxTotalSubsteps,
      "round(duration x imu_rate) x substeps must be at most 1e8");
  const int steps_per_measurement = static_cast<int>(
      std::lround(options.imu_rate / options.measurement_rate));
  const double period = 1.0 / options.imu_rate;
  const ImuNoiseDensity& density = options.noise_density;
  const double scale = options.noise_scale;

  std::mt19937_64 geometry = Stream(options.seed, 0);
  std::mt19937_64 noise = Stream(options.seed, 1);
  std::mt19937_64 prior_noise = Stream(options.seed, 2);
  std::mt19937_64 walk = Stream(options.seed, 3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  const std::vector<Boundary> boundaries =
      SampleBoundaries(options, num_periods);
  const int num_samples = static_cast<int>(boundaries.size()) - 1;
  std::vector<double> times;
  for (const Boundary& b : boundaries) times.push_back(b.Time(period));

  Dataset data;
  data.gravity = options.gravity;
  const double root_period = std::sqrt(period);
  data.noise = {density.gyro_density / root_period,
                density.accel_density / root_period,
                density.gyro_random_walk / root_period,
                density.accel_random_walk / root_period,
                options.sigma_landmark,
                ImuNoise().position};
  data.noise_density = density;
  data.num_landmarks = options.num_landmarks;

  // True initial state as the thesis simulator draws it (geometry stream).
  Eigen::Vector3d bias_gyro = 0.02 * Normal3(geometry, normal);
  Eigen::Vector3d bias_accel = 0.05 * Normal3(geometry, normal);
  Eigen::Quaterniond q =
      rotation::ExpQuaternion<double>(Eigen::Vector3d(0.1, -0.2, 0.3));
  const auto state_at = [&](double t) {
    return ExtendedPoseBiasd::FromUnitQuaternionAndVectors(
        q, (ExtendedPoseBiasd::Vectors() << Velocity(t), Position(t), bias_gyro,
            bias_accel)
               .finished());
  };
  data.true_states.reserve(num_samples + 1);
  data.true_states.push_back(state_at(times[0]));

  data.inputs.reserve(num_samples);
  for (int k = 0; k < num_samples; ++k) {
    const Boundary& start = boundaries[k];
    const Boundary& end = boundaries[k + 1];
    const double dt =
        ((end.index - start.index) + (end.offset - start.offset)) * period;
    const double h = dt / options.substeps;
    const double root_h = std::sqrt(h);
    Eigen::Vector3d sum_gyro = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum_accel = Eigen::Vector3d::Zero();
    for (int s = 0; s < options.substeps; ++s) {
      const double t_mid = times[k] + (s + 0.5) * h;
      const Eigen::Vector3d omega = BodyRate(t_mid);
      const Eigen::Quaterniond q_mid =
          q * rotation::ExpQuaternion<double>(0.5 * h * omega);
      // The walks are linear within the sub-step, so their mean over it is
      // the mean of its ends.
      const Eigen::Vector3d next_gyro =
          bias_gyro +
          scale * density.gyro_random_walk * root_h * Normal3(walk, normal);
      const Eigen::Vector3d next_accel =
          bias_accel +
          scale * density.accel_random_walk * root_h * Normal3(walk, normal);
      sum_gyro += omega - 0.5 * (bias_gyro + next_gyro);
      sum_accel += q_mid.conjugate() * (Acceleration(t_mid) - options.gravity) -
                   0.5 * (bias_accel + next_accel);
      q = q * rotation::ExpQuaternion<double>(h * omega);
      // Unit to rounding after each of the many products, so that the log
      // format stores the truth exactly.
      q.normalize();
      bias_gyro = next_gyro;
      bias_accel = next_accel;
    }
    ImuInput input;
    input.dt = dt;
    const double gyro_sigma = std::sqrt(density.GyroSampleVariance(dt));
    const double accel_sigma = std::sqrt(density.AccelSampleVariance(dt));
    input.gyro = sum_gyro / options.substeps +
                 scale * gyro_sigma * Normal3(noise, normal);
    input.accel = sum_accel / options.substeps +
                  scale * accel_sigma * Normal3(noise, normal);
    data.inputs.push_back(input);
    data.true_states.push_back(state_at(times[k + 1]));
  }

  // Landmarks 2 to 4 m from states spread evenly along the path.
  for (int j = 0; j < options.num_landmarks; ++j) {
    const int anchor = static_cast<int>(
        (static_cast<long long>(j) * num_samples) / options.num_landmarks);
    Eigen::Vector3d direction = Normal3(geometry, normal);
    direction.normalize();
    const double distance = 2.0 + 2.0 * uniform(geometry);
    data.true_landmarks.push_back(
        data.true_states[anchor].vector(epb::kPosition) + distance * direction);
  }

  // Measurement times m * steps_per_measurement * T; the states' times are
  // increasing, so the nearest state of each time is found by walking on.
  int state = 0;
  int last_measured = -1;
  for (int m = 0; m * steps_per_measurement <= num_periods; ++m) {
    const double t = m * steps_per_measurement * period;
    while (state < num_samples &&
           std::abs(times[state + 1] - t) < std::abs(times[state] - t)) {
      ++state;
    }
    if (state == last_measured) continue;
    last_measured = state;
    const ExtendedPoseBiasd& truth = data.true_states[state];
    for (int j = 0; j < options.num_landmarks; ++j) {
      const Eigen::Vector3d nu =
          scale * options.sigma_landmark * Normal3(noise, normal);
      const Eigen::Vector3d relative =
          data.true_landmarks[j] - truth.vector(epb::kPosition);
      if (options.max_range > 0.0 && relative.norm() > options.max_range) {
        continue;
      }
      data.measurements.push_back(
          {state, j, truth.rotation().transpose() * relative + nu});
    }
  }

  data.prior.mean = data.true_states.front();
  data.prior.mean.bias(epb::kGyro) +=
      scale * options.bias_prior_sigma * Normal3(prior_noise, normal);
  data.prior.mean.bias(epb::kAccel) +=
      scale * options.bias_prior_sigma * Normal3(prior_noise, normal);
  data.prior.sigma.head<9>().setConstant(options.pose_prior_sigma);
  data.prior.sigma.tail<6>().setConstant(options.bias_prior_sigma);
  return data;
}

}  // namespace lieslam::imu
