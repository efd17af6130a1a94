// The flags of the gyro-velocity problems (slam and bench-slam on
// gyro_velocity logs) as library options (apps/gyro_velocity_slam.h).
#include <gflags/gflags.h>

#include <stdexcept>
#include <string>

#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "lieslam/io/log.h"

namespace lieslam::app {

gyro_velocity::Window WindowFromFlag() {
  const std::string& text = FLAGS_window;
  gyro_velocity::Window window;
  if (text.empty()) return window;
  const size_t colon = text.find(':');
  try {
    size_t first_end = 0, last_end = 0;
    window.first = std::stoi(text.substr(0, colon), &first_end);
    window.last = std::stoi(text.substr(colon + 1), &last_end);
    if (colon == std::string::npos || first_end != colon ||
        last_end != text.size() - colon - 1 || window.first < 0 ||
        window.last < window.first) {
      BadFlag("window", text, "K1:K2 with 0 <= K1 <= K2");
    }
  } catch (const std::logic_error&) {
    BadFlag("window", text, "K1:K2 with 0 <= K1 <= K2");
  }
  return window;
}

bool IsGyroVelocityLog() {
  if (FLAGS_data.empty() ||
      ReadLogHeader(FLAGS_data).model != LogModel::kGyroVelocity) {
    return false;
  }
  RejectGivenFlags({"approach", "jacobians"},
                   "is for IMU logs, not gyro_velocity logs");
  return true;
}

gyro_velocity::InitializationOptions GyroVelocityOptionsFromFlags() {
  gyro_velocity::InitializationOptions options;
  gyro_velocity::ProblemOptions& problem = options.problem;
  if (FLAGS_landmarks == "estimated") {
    problem.landmarks = gyro_velocity::LandmarkMode::kEstimated;
  } else if (FLAGS_landmarks != "known") {
    BadFlag("landmarks", FLAGS_landmarks, "known | estimated");
  }
  if (FLAGS_measurement == "relative") {
    problem.measurement = gyro_velocity::MeasurementModel::kRelative;
  } else if (FLAGS_measurement != "stereo") {
    BadFlag("measurement", FLAGS_measurement, "stereo | relative");
  }
  problem.perturbation = PerturbationFromFlag();
  problem.error = InvariantErrorFromFlag(problem.error);
  problem.robust = RobustLossFromFlags();
  problem.robust_width = FLAGS_robust_width;
  problem.window = WindowFromFlag();
  options.solve = SolveOptionsFromFlags();
  options.incremental = IncrementalOptionsFromFlags();
  return options;
}

}  // namespace lieslam::app
