// lieslam filter --data=LOG --filter=liekf|riekf|mekf-l|mekf-r [--bias]: one
// pass of an SE(3) filter (lieslam/filter/filter_log.h) over a log of model
// se3_landmarks; on a gyro_velocity log --filter=mekf-c|riekf-c|mekf-rl|riekf-rl
// runs a Section 4.2 stereo filter instead (apps/gyro_velocity_filter.cc), and
// on an IMU log the IMU EKF-SLAM (apps/imu_filter.cc) (docs/LOG_FORMAT.md, version 3; `lieslam simulate
// --model=se3_landmarks` writes them), from the log's prior. Prints the
// accuracy and NEES against the ground truth when the log has it; --output
// writes the estimate as TUM, --sigma_output the per-pose sigmas in the pose
// axes (the files `slam` writes, so scripts/plot_trajectory.py draws both),
// --nees_output the NEES of every pose with its 99% band.
#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_filter.h"
#include "lieslam/filter/filter_log.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/imu_log.h"
#include "lieslam/io/log.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/io/tum.h"

DECLARE_string(sigma_output);
DECLARE_bool(bias);
DEFINE_string(filter, "",
              "filter: liekf | riekf | mekf-l | mekf-r on se3_landmarks logs "
              "(default riekf), mekf-c | riekf-c | mekf-rl | riekf-rl on "
              "gyro_velocity logs (default riekf-c)");
DEFINE_string(nees_output, "",
              "filter: write t, NEES and the 99% chi-squared band of every pose "
              "(logs with ground truth)");

namespace lieslam::app {
namespace {

int RunFilterCommand(int argc, char** /*argv*/) {
  filter::LogFilter which;
  if (argc != 1) throw UsageError("unexpected positional argument");
  if (FLAGS_data.empty()) throw UsageError("--data=LOG is required");
  const LogModel model = ReadLogHeader(FLAGS_data).model;
  // Each model's flags first (bad ones exit 2), then the log and the pass.
  GyroVelocityFilterFlags gyro_velocity_flags;
  AsUsageErrors([&] {
    if (model == LogModel::kGyroVelocity) {
      gyro_velocity_flags = GyroVelocityFilterFlagsFromFlags();
    } else if (model == LogModel::kImu) {
      CheckImuFilterFlags();
    } else {
      RejectGivenFlags({"pseudo_noise", "window", "truth_output"},
                       "is not for se3_landmarks logs");
      which = filter::ParseLogFilter(FLAGS_filter.empty() ? "riekf" : FLAGS_filter);
    }
  });
  if (model == LogModel::kGyroVelocity) {
    return RunGyroVelocityFilter(gyro_velocity::ReadGyroVelocityLog(FLAGS_data),
                                 gyro_velocity_flags);
  }
  if (model == LogModel::kImu) return RunImuFilter(imu::ReadImuLog(FLAGS_data));
  const filter::FilterDataset data = filter::ReadFilterLog(FLAGS_data);
  const filter::LogFilterRun run = filter::RunFilterOnLog(data, which, FLAGS_bias);
  std::printf("filter %s%s: %d poses, %d corrections\n", filter::LogFilterName(which),
              FLAGS_bias ? " with gyro bias" : "", data.num_poses(), run.updates);
  if (data.has_truth()) {
    double mean_nees = 0.0;
    for (double n : run.nees) mean_nees += n / run.nees.size();
    std::printf("RMSE: attitude %.4g rad, position %.4g m; mean NEES %.3f (%d "
                "dof), %.1f%% of corrections inside the 99%% band\n",
                run.attitude_rmse, run.position_rmse, mean_nees,
                FLAGS_bias ? 9 : 6, 100 * run.nees_inside);
  }
  if (!FLAGS_output.empty()) WriteTum(FLAGS_output, run.times, run.estimates);
  if (!FLAGS_sigma_output.empty()) {
    WritePoseSigmas(FLAGS_sigma_output, run.times, run.sigmas);
  }
  if (!FLAGS_nees_output.empty()) {
    filter::WriteNeesCsv(run, FLAGS_bias ? 9 : 6, FLAGS_nees_output);
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kFilter, "filter",
                         "one filter pass over a --data log: se3_landmarks "
                         "(liekf, riekf, mekf-l, mekf-r; --bias), gyro_velocity "
                         "(mekf-c, riekf-c, mekf-rl, riekf-rl), IMU (the EKF-SLAM)",
                         lieslam::app::RunFilterCommand);
