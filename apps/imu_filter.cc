// `lieslam filter --data=LOG` on an IMU log: one forward pass of the IMU
// EKF-SLAM (lieslam/filter/imu_slam_filter.h) from the log's prior, with the
// RMSE line `slam` prints on IMU data (and the maxima), and the filtered
// states and final landmarks as `slam --output`'s CSV.
#include "apps/imu_filter.h"

#include <chrono>
#include <cstdio>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/filter/imu_slam_filter.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/estimate_csv.h"
#include "lieslam/solver/timing.h"

namespace lieslam::app {

void CheckImuFilterFlags() {
  RejectGivenFlags({"bias", "nees_output", "filter", "window", "sigma_output",
                    "pseudo_noise", "truth_output"},
                   "is not for IMU logs (one filter: the IMU EKF-SLAM)");
}

int RunImuFilter(const imu::Dataset& data) {
  const auto start = std::chrono::steady_clock::now();
  const imu::Estimate estimate = filter::RunImuSlamFilter(data);
  const double seconds = SecondsSince(start);
  std::printf("filter imu-ekf: %d states, %zu landmark measurements, %d landmarks, "
              "%.3f ms\n",
              data.num_states(), data.measurements.size(), data.num_landmarks,
              1e3 * seconds);
  if (data.has_truth()) {
    const Accuracy e = imu::EvaluateEstimate(estimate, data);
    std::printf("RMSE: attitude %.4g deg, velocity %.4g m/s, position %.4g m, "
                "gyro bias %.4g rad/s, accel bias %.4g m/s^2, landmarks %.4g m\n",
                e.attitude_rmse_deg, e.velocity_rmse, e.position_rmse,
                e.gyro_bias_rmse, e.accel_bias_rmse, e.landmark_rmse);
    std::printf("max: attitude %.4g deg, position %.4g m\n", e.attitude_max_deg,
                e.position_max);
  }
  if (!FLAGS_output.empty()) imu::WriteEstimateCsv(estimate, true, FLAGS_output);
  return kExitSuccess;
}

}  // namespace lieslam::app
