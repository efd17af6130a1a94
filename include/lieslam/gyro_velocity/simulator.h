// Simulated gyro + body-velocity + stereo data (docs/LOG_FORMAT.md, model
// gyro_velocity), for tests and `lieslam simulate --model=gyro_velocity`: a
// vehicle circling a cluster of landmarks with a sideways stereo camera
// looking at them, like Starry Night's (same intrinsics and similar noise).
//
// The truth follows the estimator's own model (lieslam/models/gyro_velocity_process_model.h):
// T_{k+1} = T_k Exp(dt (u_k + w_k)), w_k ~ N(0, diag(input_variances)), from
// the logged inputs u_k = nominal rates - w_k; the pixels are the projection
// of the true landmark through the true pose plus N(0, pixel_variances),
// kept when the landmark is in front of the camera and both pixels fall in
// the 640 x 480 image. The steps vary in length (dt alternates 0.8 and 1.2
// times 1 / rate), as logged data does.
//
// Determinism: std::mt19937_64 streams (src/models/random_streams.h): stream 0 the
// landmark placement, 1 the input noise (6 per step, in order), 2 the pixel
// noise (4 per landmark at every pose, drawn whether visible or not).
#ifndef LIESLAM_GYRO_VELOCITY_SIMULATOR_H_
#define LIESLAM_GYRO_VELOCITY_SIMULATOR_H_

#include <cstdint>

#include "lieslam/gyro_velocity/dataset.h"

namespace lieslam::gyro_velocity {

struct SimulationOptions {
  double duration = 10.0;  // s
  double rate = 16.0;      // Hz, mean input rate
  int num_landmarks = 10;
  // Scales the drawn noise; the logged variances stay nominal. 0 gives
  // noise-free data.
  double noise_scale = 1.0;
  // Per-sample variances of [omega; v] ((rad/s)^2, (m/s)^2) and of the four
  // pixel coordinates (px^2), logged as the log's noise record.
  Vector6d input_variances =
      (Vector6d() << 0.01, 0.01, 0.01, 0.0025, 0.0025, 0.0025).finished();
  Vector4d pixel_variances = Vector4d::Constant(16.0);
  std::uint64_t seed = 1;
};

// Throws std::invalid_argument for inconsistent options and for runs of more
// than kMaxSimulatedSteps steps (lieslam/models/simulation_length.h).
Dataset Simulate(const SimulationOptions& options);

}  // namespace lieslam::gyro_velocity

#endif  // LIESLAM_GYRO_VELOCITY_SIMULATOR_H_
