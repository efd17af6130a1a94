// lieslam compare: the six approaches x both Jacobian modes on one seeded
// scenario (or --data), as a table; with --keyframes on keyframes
// (lieslam/imu/keyframes.h), plus Forster's error on each perturbation; on a
// recorded folder with --fixes, on its keyframes (apps/recorded_slam.h).
#include <gflags/gflags.h>

#include <cstdio>
#include <optional>
#include <stdexcept>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "apps/keyframe_slam.h"
#include "apps/recorded_slam.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/keyframes.h"

namespace lieslam::app {
namespace {

int RunCompareCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  RejectUnusedCommonFlags();
  if (IsRecordingFolder()) return RunRecordedCompare(SolveOptionsFromFlags());
  imu::InitializationOptions init_options = InitializationOptionsFromFlags();
  if (FlagGiven("preintegration")) {
    throw UsageError(
        "compare runs each approach's own preintegrated error and Forster's; "
        "--preintegration is for slam");
  }
  const InitStrategy init = AsUsageErrors([] {
    return InitStrategyFromFlag(InitStrategy::kDeadReckoning,
                                imu::kImuSingleStarts);
  });
  const std::optional<imu::KeyframeOptions> keyframes =
      AsUsageErrors([&] { return KeyframeOptionsFromFlags(init_options, init); });
  const imu::Dataset data = LoadOrSimulate();
  const SolveOptions options = SolveOptionsFromFlags();
  std::printf("compare: %d states, %d landmarks, %zu measurements, solver %s, "
              "seed %llu, init %s",
              data.num_states(), data.num_landmarks, data.measurements.size(),
              FLAGS_solver.c_str(),
              static_cast<unsigned long long>(FLAGS_seed), InitStrategyName(init));
  if (keyframes) {
    std::printf(", keyframes %s (%zu states)",
                imu::KeyframeScheduleName(keyframes->schedule).c_str(),
                imu::SelectKeyframes(data, keyframes->schedule).size());
  }
  std::printf("\n%2s %-6s %-7s %18s %5s %4s %7s %9s %9s %9s %9s %9s %9s %9s\n",
              "A", "jac", "error", "final cost", "iters", "conv", "time[s]",
              "att[deg]", "vel", "pos", "bg", "ba", "lmk", "d(A1ex)");
  imu::Estimate reference;
  double reference_cost = 0.0;
  // One row: the approach per sample, or on keyframes with its own error
  // or `error` (Forster's).
  const auto row = [&](int approach, JacobianMode mode,
                       std::optional<PreintegratedError> error) {
    imu::Solution solution;
    const char* error_name = "sample";
    if (keyframes) {
      imu::KeyframeOptions k = *keyframes;
      k.approach = approach;
      k.mode = mode;
      k.error = error;
      const imu::KeyframeSolution s = imu::SolveKeyframes(data, k, options);
      solution = s.solution;
      error_name = PreintegratedErrorName(s.error);
    } else {
      imu::InitializationOptions o = init_options;
      o.approach = approach;
      o.mode = mode;
      StartRun run;
      solution = imu::SolveFrom(init, data, o, &run);
    }
    const SolveReport& r = solution.report;
    const Accuracy& e = solution.accuracy;
    if (approach == 1 && mode == JacobianMode::kExact && !error) {
      reference = solution.estimate;
      reference_cost = r.final_cost;
    }
    std::printf("%2d %-6s %-7s %18.12g %5d %4s %7.3f %9.3e %9.3e %9.3e "
                "%9.3e %9.3e %9.3e %9.2e\n",
                approach, JacobianModeName(mode), error_name, r.final_cost,
                r.iterations, r.converged ? "yes" : "no", r.wall_time,
                e.attitude_rmse_deg, e.velocity_rmse, e.position_rmse,
                e.gyro_bias_rmse, e.accel_bias_rmse, e.landmark_rmse,
                imu::EstimateDistance(reference, solution.estimate));
  };
  for (JacobianMode mode : {JacobianMode::kExact, JacobianMode::kThesis}) {
    for (int approach = 1; approach <= imu::kNumApproaches; ++approach) {
      row(approach, mode, std::nullopt);
    }
  }
  if (keyframes) {
    // Forster's error on the right (Approach 1's) and left (3's) perturbation.
    row(1, JacobianMode::kExact, PreintegratedError::kForster);
    row(3, JacobianMode::kExact, PreintegratedError::kForster);
  }
  std::printf("(cost = 0.5 sum r^2; RMSE units deg, m/s, m, rad/s, m/s^2, m; "
              "d(A1ex) = max |Log(X_A1^-1 X)|, |dp| vs exact Approach 1; "
              "exact A1 cost %.12g)\n",
              reference_cost);
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kCompare, "compare",
                         "all six approaches x exact/thesis Jacobians on one "
                         "seeded scenario (or --data): cost, iterations, time, "
                         "RMSE",
                         lieslam::app::RunCompareCommand);
