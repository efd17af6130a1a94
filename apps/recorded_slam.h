// `lieslam slam --data=DIR` on a recorded IMU folder in the ASL layout
// (lieslam/imu/asl_folder.h) with `--fixes`: the keyframe smoother of
// lieslam/imu/recording.h, its start printed, and the evaluation against the
// folder's ground truth beside dead reckoning from the same start.
#ifndef LIESLAM_APPS_RECORDED_SLAM_H_
#define LIESLAM_APPS_RECORDED_SLAM_H_

#include <string>

#include "lieslam/imu/initialization.h"

namespace lieslam::app {

// True when --data names a folder (rather than a log file).
bool IsRecordingFolder();

// Runs the solve; returns the exit status. Throws InputError and
// std::invalid_argument for bad input.
int RunRecordedSlam(const imu::InitializationOptions& options,
                    const std::string& sigma_output);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_RECORDED_SLAM_H_
