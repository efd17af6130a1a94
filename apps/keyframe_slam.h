// `--keyframes` and `--preintegration` of the IMU solve commands, and
// `lieslam slam --keyframes`: the keyframe solve of lieslam/imu/keyframes.h,
// printed as the per-sample solve prints.
#ifndef LIESLAM_APPS_KEYFRAME_SLAM_H_
#define LIESLAM_APPS_KEYFRAME_SLAM_H_

#include <optional>
#include <string>

#include <gflags/gflags.h>

#include "lieslam/imu/dataset.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/keyframes.h"

DECLARE_string(keyframes);
DECLARE_string(preintegration);

namespace lieslam::app {

// The keyframe options when --keyframes is given (approach, mode and the
// incremental windows from `options`, the start `init`), else empty. Throws
// std::invalid_argument for a malformed --keyframes or --preintegration,
// --preintegration without --keyframes, or a start of several solves
// (compare).
std::optional<imu::KeyframeOptions> KeyframeOptionsFromFlags(
    const imu::InitializationOptions& options,
    InitStrategy init = InitStrategy::kDeadReckoning);

// Prints the schedule, preintegration, start and solver lines of a keyframe
// solve.
void PrintKeyframeSolve(const imu::Dataset& data,
                        const imu::KeyframeOptions& keyframes,
                        const imu::KeyframeSolution& result);

// Solves `data` on keyframes, prints the result, writes --output and, when
// `sigma_output` is not empty (keyframes.marginals), the keyframes' marginal
// sigmas; returns the exit status.
int RunKeyframeSlam(const imu::Dataset& data,
                    const imu::KeyframeOptions& keyframes,
                    const imu::InitializationOptions& options,
                    const std::string& sigma_output);

}  // namespace lieslam::app

#endif  // LIESLAM_APPS_KEYFRAME_SLAM_H_
