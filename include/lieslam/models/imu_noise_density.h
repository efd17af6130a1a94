// IMU noise in datasheet units, as Kalibr, EuRoC and TUM-VI state it
// (docs/THEORY.md section 11.3):
//
//   gyro_density        sigma_g   rad/s/sqrt(Hz)   white rate noise
//   accel_density       sigma_a   m/s^2/sqrt(Hz)   white specific-force noise
//   gyro_random_walk    sigma_bg  rad/s^2/sqrt(Hz) gyro bias random walk
//   accel_random_walk   sigma_ba  m/s^3/sqrt(Hz)   accelerometer bias random walk
//
// Discretized for a sample of dt seconds whose input is held constant over
// the sample: the sample's white noise has variance sigma^2 / dt (the mean of
// white noise of density sigma over dt), the bias walks by a step of variance
// sigma_b^2 dt. Both depend on the sample's own dt, so irregular sampling and
// dropped samples (a longer dt) need no special case.
//
// The thesis's per-sample model (ImuNoise: standard deviations per sample at
// one rate) is the same model at a fixed dt: sigma_g = s_g sqrt(dt) and
// sigma_bg = s_bg sqrt(dt) (FromPerSample).
#ifndef LIESLAM_MODELS_IMU_NOISE_DENSITY_H_
#define LIESLAM_MODELS_IMU_NOISE_DENSITY_H_

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "lieslam/models/imu_process_model.h"

namespace lieslam::imu {

struct ImuNoiseDensity {
  double gyro_density = 0.0;       // rad/s/sqrt(Hz)
  double accel_density = 0.0;      // m/s^2/sqrt(Hz)
  double gyro_random_walk = 0.0;   // rad/s^2/sqrt(Hz)
  double accel_random_walk = 0.0;  // m/s^3/sqrt(Hz)

  // Variance of one sample's white gyro / accelerometer noise over dt.
  double GyroSampleVariance(double dt) const {
    return gyro_density * gyro_density / dt;
  }
  double AccelSampleVariance(double dt) const {
    return accel_density * accel_density / dt;
  }
  // Variance of the bias step over dt.
  double GyroBiasStepVariance(double dt) const {
    return gyro_random_walk * gyro_random_walk * dt;
  }
  double AccelBiasStepVariance(double dt) const {
    return accel_random_walk * accel_random_walk * dt;
  }

  // The thesis's per-sample standard deviations at sample period dt as
  // densities (the position noise, which has no datasheet meaning, is not
  // carried over).
  static ImuNoiseDensity FromPerSample(const ImuNoise& noise, double dt) {
    const double root = std::sqrt(dt);
    return {noise.gyro * root, noise.accel * root, noise.gyro_bias * root,
            noise.accel_bias * root};
  }
};

// Throws std::invalid_argument "NAME must be positive and finite, got V" for
// the first non-positive or non-finite density.
inline void ValidateNoiseDensity(const ImuNoiseDensity& noise) {
  const std::pair<const char*, double> values[] = {
      {"gyroscope noise density", noise.gyro_density},
      {"accelerometer noise density", noise.accel_density},
      {"gyroscope random walk", noise.gyro_random_walk},
      {"accelerometer random walk", noise.accel_random_walk}};
  for (const auto& [name, value] : values) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string(name) +
                                  " must be positive and finite, got " +
                                  std::to_string(value));
    }
  }
}

}  // namespace lieslam::imu

#endif  // LIESLAM_MODELS_IMU_NOISE_DENSITY_H_
