// `lieslam slam --data=DIR` on a recorded IMU folder in the ASL layout
// (lieslam/imu/asl_folder.h) with `--fixes`: the keyframe smoother of
// lieslam/imu/recording.h, its start printed, and the evaluation against the
// folder's ground truth beside dead reckoning from the same start.
#ifndef LIESLAM_APPS_RECORDED_SLAM_H_
#define LIESLAM_APPS_RECORDED_SLAM_H_

#include <string>

#include "lieslam/imu/initialization.h"
#include "lieslam/solver/solve.h"

namespace lieslam::app {

// True when --data names a folder (rather than a log file).
bool IsRecordingFolder();

// Runs the solve; returns the exit status. Throws InputError and
// std::invalid_argument for bad input.
int RunRecordedSlam(const imu::InitializationOptions& options,
                    const std::string& sigma_output);

// `lieslam compare --data=DIR --fixes=...`: the six approaches x both
// Jacobian modes and Forster's error on each perturbation, on the recorded
// folder's keyframes, as a table of final costs and RMSE.
int RunRecordedCompare(const SolveOptions& options);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_RECORDED_SLAM_H_
