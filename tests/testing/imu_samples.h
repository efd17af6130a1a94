// Seeded IMU sample streams for the preintegration and keyframe-factor tests:
// a keyframe interval of `count` samples of period dt (each stretched by up
// to `jitter` of dt), gyro rates N(rate_scale^2) about every axis plus a
// constant `spin`, accelerometer N(9) about gravity's reaction.
#ifndef LIESLAM_TESTS_TESTING_IMU_SAMPLES_H_
#define LIESLAM_TESTS_TESTING_IMU_SAMPLES_H_

#include <random>
#include <vector>

#include <Eigen/Core>

#include "lieslam/models/imu_process_model.h"

namespace lieslam::testing {

struct SampleStreamOptions {
  int count = 20;
  double dt = 0.005;
  double jitter = 0.0;
  double rate_scale = 1.0;
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();
};

inline std::vector<imu::ImuInput> RandomSamples(std::mt19937& rng,
                                                const SampleStreamOptions& o) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<imu::ImuInput> samples(o.count);
  for (imu::ImuInput& u : samples) {
    u.dt = o.dt * (1.0 + o.jitter * uniform(rng));
    for (int i = 0; i < 3; ++i) u.gyro(i) = o.rate_scale * normal(rng);
    u.gyro += o.spin;
    for (int i = 0; i < 3; ++i) u.accel(i) = 3.0 * normal(rng);
    u.accel.z() += 9.81;
  }
  return samples;
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_IMU_SAMPLES_H_
