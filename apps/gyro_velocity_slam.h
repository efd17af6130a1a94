// `lieslam slam` and `lieslam bench-slam` on gyro-velocity + stereo logs
// (docs/LOG_FORMAT.md, model gyro_velocity): the flags of these problems and
// the slam run. The commands call these when --data names such a log.
#ifndef LIESLAM_APPS_GYRO_VELOCITY_SLAM_H_
#define LIESLAM_APPS_GYRO_VELOCITY_SLAM_H_

#include <gflags/gflags.h>

#include "lieslam/filter/stereo_filter.h"
#include "lieslam/gyro_velocity/initialization.h"
#include "lieslam/gyro_velocity/dataset.h"

// slam_command.cc: the marginal sigmas' CSV of both models.
DECLARE_string(sigma_output);

namespace lieslam::app {

// True if --data names a gyro_velocity log (reads its header; throws
// InputError). The IMU-only flags (--approach, --jacobians) are then
// rejected with std::invalid_argument.
bool IsGyroVelocityLog();

// --landmarks, --measurement, --window, --perturbation, --error, --robust,
// --robust_width, the solve flags, --window_length and --window_lag; throws
// std::invalid_argument for a bad value.
gyro_velocity::InitializationOptions GyroVelocityOptionsFromFlags();
// --window K1:K2 (unset: the whole log, last = -1); throws
// std::invalid_argument for a malformed one.
gyro_velocity::Window WindowFromFlag();

// One accuracy line of `slam` (and `filter`) against the ground truth.
void PrintAccuracy(const char* label, const Accuracy& accuracy);

// Solve, report and write the outputs (exit status: docs in the .cc and
// README). Throws InputError / std::invalid_argument on bad input.
int RunGyroVelocitySlam(const gyro_velocity::Dataset& data);
// `lieslam filter` on such a log (apps/gyro_velocity_filter.cc): its flags,
// checked before the log is read (std::invalid_argument), and the pass.
struct GyroVelocityFilterFlags {
  filter::StereoFilter filter = filter::StereoFilter::kRiekfC;
  filter::PseudoNoise pseudo_noise = filter::PseudoNoise::kEstimated;
  gyro_velocity::Window window;
};
GyroVelocityFilterFlags GyroVelocityFilterFlagsFromFlags();
int RunGyroVelocityFilter(const gyro_velocity::Dataset& data,
                          const GyroVelocityFilterFlags& flags);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_GYRO_VELOCITY_SLAM_H_
