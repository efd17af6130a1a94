#include "apps/keyframe_slam.h"

#include <cstdio>
#include <stdexcept>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/imu/estimate_csv.h"
#include "lieslam/io/sigma_csv.h"

DEFINE_string(keyframes, "",
              "IMU solves on keyframes: every:N | dt:SECONDS | measurements "
              "(the samples between keyframes preintegrated); absent: one "
              "state per sample");
DEFINE_string(preintegration, "",
              "with --keyframes: the preintegrated error, left | right | "
              "forster (default: the approach's, left for 1, 2, 4, 5 and right "
              "for 3, 6)");

namespace lieslam::app {

std::optional<imu::KeyframeOptions> KeyframeOptionsFromFlags(
    const imu::InitializationOptions& options, InitStrategy init) {
  if (FLAGS_keyframes.empty()) {
    if (!FLAGS_preintegration.empty()) {
      throw std::invalid_argument("--preintegration needs --keyframes");
    }
    return std::nullopt;
  }
  imu::KeyframeOptions keyframes;
  keyframes.approach = options.approach;
  keyframes.mode = options.mode;
  keyframes.schedule = imu::ParseKeyframeSchedule(FLAGS_keyframes);
  keyframes.start = ParseInitStrategy(InitStrategyName(init), imu::kImuSingleStarts);
  keyframes.incremental = options.incremental;
  if (!FLAGS_preintegration.empty()) {
    keyframes.error = ParsePreintegratedError(FLAGS_preintegration);
  }
  return keyframes;
}

void PrintKeyframeSolve(const imu::Dataset& data,
                        const imu::KeyframeOptions& keyframes,
                        const imu::KeyframeSolution& result) {
  const SolveReport& report = result.solution.report;
  std::printf("keyframes %s: %zu of %d states, preintegration %s, "
              "perturbation %s; %zu samples preintegrated in %.4f s\n",
              imu::KeyframeScheduleName(keyframes.schedule).c_str(),
              result.keyframes.size(), data.num_states(),
              PreintegratedErrorName(result.error),
              PerturbationName(imu::ApproachPerturbation(keyframes.approach)),
              data.inputs.size(), result.preintegration_time);
  std::printf("init %s %.4f s", InitStrategyName(keyframes.start),
              result.init_time);
  if (keyframes.start == InitStrategy::kIncremental) {
    std::printf(" (%d windows)", result.windows);
  }
  std::printf("\n");
  std::printf("final cost %.12g after %d iterations (%s), %.3f s "
              "(evaluation %.3f s, linear solver %.3f s); %d solves, %d "
              "intervals re-integrated\n",
              report.final_cost, report.iterations, report.termination.c_str(),
              report.wall_time, report.evaluation_time,
              report.linear_solver_time, result.solves,
              result.reintegrated_intervals);
}

int RunKeyframeSlam(const imu::Dataset& data,
                    const imu::KeyframeOptions& keyframes,
                    const imu::InitializationOptions& options,
                    const std::string& sigma_output) {
  const imu::KeyframeSolution result =
      imu::SolveKeyframes(data, keyframes, options.solve);
  const imu::Solution& solution = result.solution;
  const SolveReport& report = solution.report;
  PrintKeyframeSolve(data, keyframes, result);
  if (data.has_truth()) {
    const Accuracy& e = solution.accuracy;
    std::printf("RMSE at the keyframes: attitude %.4g deg, velocity %.4g m/s, "
                "position %.4g m, gyro bias %.4g rad/s, accel bias %.4g "
                "m/s^2, landmarks %.4g m\n",
                e.attitude_rmse_deg, e.velocity_rmse, e.position_rmse,
                e.gyro_bias_rmse, e.accel_bias_rmse, e.landmark_rmse);
  }
  if (keyframes.marginals) {
    if (result.sigmas.empty()) {
      std::printf("marginal covariance: not computable (%s)\n",
                  result.marginals_error.c_str());
    } else {
      std::printf("marginal covariance of %zu keyframes: %.3f s",
                  result.sigmas.size(), result.marginals_time);
      if (data.has_truth()) {
        std::printf("; errors within 3 sigma: %.2f%% of the axes",
                    100.0 * solution.accuracy.within_3_sigma);
      }
      std::printf("\n");
    }
  }
  std::printf("converged: %s\n", report.converged ? "yes" : "no");
  if (!FLAGS_output.empty()) {
    imu::WriteEstimateCsv(solution.estimate, report.converged, FLAGS_output);
  }
  if (!sigma_output.empty() && !result.sigmas.empty()) {
    WriteStateSigmas(sigma_output, result.times, result.sigmas);
  }
  return SolveExitStatus("slam", report.converged, report.termination,
                         report.iterations,
                         FLAGS_output.empty() ? "" : "converged = 0");
}

}  // namespace lieslam::app

LIESLAM_REGISTER_SHARED_FLAGS(kKeyframeFlags, "slam", "compare", "montecarlo",
                              "bench-keyframes");
