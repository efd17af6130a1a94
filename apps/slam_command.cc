// lieslam slam: one approach of the thesis on a simulated scenario or an IMU
// log, printing the cost and RMSE of every iteration and the final
// evaluation; or, for a gyro-velocity log, the SE(3) stereo problem
// (apps/gyro_velocity_slam.h). The initial estimate comes from --init;
// --init=compare solves from every truth-free start, keeps the lowest final
// cost and, when the data has ground truth, reports the cost reached from the
// truth. With --output it writes the estimate as CSV.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "apps/keyframe_slam.h"
#include "apps/recorded_slam.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/imu/estimate_csv.h"
#include "lieslam/io/input_error.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/solver/marginals.h"
#include "lieslam/solver/timing.h"

DEFINE_string(sigma_output, "",
              "write CSV t and the marginal sigmas of every state: attitude "
              "about the body axes, position (and for IMU states velocity) "
              "along the world axes, biases");

namespace lieslam::app {
namespace {

void PrintSolution(const imu::Solution& solution, bool has_truth) {
  std::printf("%4s %16s %10s %10s %10s %10s %10s %10s\n", "iter", "cost",
              "att[deg]", "vel[m/s]", "pos[m]", "bg[rad/s]", "ba[m/s2]",
              "lmk[m]");
  for (const imu::IterationRecord& r : solution.history) {
    const Accuracy& a = r.accuracy;
    std::printf("%4d %16.10g %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e\n",
                r.iteration, r.cost, a.attitude_rmse_deg, a.velocity_rmse,
                a.position_rmse, a.gyro_bias_rmse, a.accel_bias_rmse,
                a.landmark_rmse);
  }
  const SolveReport& report = solution.report;
  std::printf("final cost %.12g after %d iterations (%s), %.3f s "
              "(evaluation %.3f s, linear solver %.3f s)\n",
              report.final_cost, report.iterations, report.termination.c_str(),
              report.wall_time, report.evaluation_time,
              report.linear_solver_time);
  if (has_truth) {
    const Accuracy& e = solution.accuracy;
    std::printf("RMSE: attitude %.4g deg, velocity %.4g m/s, position %.4g m, "
                "gyro bias %.4g rad/s, accel bias %.4g m/s^2, landmarks %.4g m\n",
                e.attitude_rmse_deg, e.velocity_rmse, e.position_rmse,
                e.gyro_bias_rmse, e.accel_bias_rmse, e.landmark_rmse);
  }
}

// One line per start of --init=compare.
void PrintStartLine(const StartRun& run) {
  const SolveReport& r = run.report;
  std::printf("init %-14s final cost %.12g, %d iterations (%s), init %.3f s",
              InitStrategyName(run.strategy), r.final_cost, r.iterations,
              r.termination.c_str(), run.init_time);
  if (run.strategy == InitStrategy::kIncremental) {
    std::printf(" (%d windows)", run.windows);
  }
  std::printf(", solve %.3f s\n", r.wall_time);
}

// With --sigma_output: the marginal sigmas of every state at the solution
// (imu::StateSigmas on the problem rebuilt at the estimate), written to the
// file; a rank-deficient problem is reported and writes nothing.
void WriteSigmas(const imu::Solution& solution, const imu::Dataset& data,
                 const imu::InitializationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<imu::SlamProblem> problem = imu::BuildProblem(
      options.approach, options.mode, data, solution.estimate);
  std::vector<imu::Vector15> sigmas;
  try {
    sigmas = imu::StateSigmas(*problem);
  } catch (const SingularInformationError& error) {
    std::printf("marginal covariance: not computable (%s)\n", error.what());
    return;
  }
  std::printf("marginal covariance of %d states: %.3f s\n",
              problem->num_states(), SecondsSince(start));
  std::vector<double> stamps = {data.start_time};
  for (const imu::ImuInput& input : data.inputs) {
    stamps.push_back(stamps.back() + input.dt);
  }
  WriteStateSigmas(FLAGS_sigma_output, stamps, sigmas);
}

// Prints the solution, writes --output and --sigma_output and gives the
// exit status.
int Finish(const imu::Solution& solution, const imu::Dataset& data,
           const imu::InitializationOptions& options) {
  PrintSolution(solution, data.has_truth());
  const SolveReport& report = solution.report;
  std::printf("converged: %s\n", report.converged ? "yes" : "no");
  if (!FLAGS_output.empty()) {
    imu::WriteEstimateCsv(solution.estimate, report.converged, FLAGS_output);
  }
  if (!FLAGS_sigma_output.empty()) WriteSigmas(solution, data, options);
  return SolveExitStatus("slam", report.converged, report.termination,
                         report.iterations,
                         FLAGS_output.empty() ? "" : "converged = 0");
}

int RunSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  if (IsRecordingFolder()) {
    RejectUnusedCommonFlags(/*writes_output=*/true);
    return RunRecordedSlam(InitializationOptionsFromFlags(), FLAGS_sigma_output);
  }
  if (IsGyroVelocityLog()) {
    return RunGyroVelocitySlam(
        gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
  }
  RejectUnusedCommonFlags(/*writes_output=*/true);
  const InitStrategy init =
      InitStrategyFromFlag(InitStrategy::kDeadReckoning, imu::kImuStarts);
  imu::InitializationOptions options = InitializationOptionsFromFlags();
  options.solve.record_iterations = true;
  std::optional<imu::KeyframeOptions> keyframes =
      AsUsageErrors([&] { return KeyframeOptionsFromFlags(options, init); });
  if (keyframes) keyframes->marginals = !FLAGS_sigma_output.empty();
  const imu::Dataset data = LoadOrSimulate();
  if (keyframes) {
    imu::RejectUnmeasuredLandmarks(
        data, FLAGS_data.empty() ? "simulated data" : FLAGS_data);
    return RunKeyframeSlam(data, *keyframes, options, FLAGS_sigma_output);
  }
  imu::RejectUnmeasuredLandmarks(data, FLAGS_data.empty() ? "simulated data" : FLAGS_data);
  if (init == InitStrategy::kTruth && !data.has_truth()) {
    throw std::invalid_argument("--init=truth: the data has no ground truth");
  }
  std::printf("approach %d, jacobians %s, solver %s, init %s: %d states, "
              "%d landmarks\n",
              FLAGS_approach, JacobianModeName(options.mode),
              FLAGS_solver.c_str(), InitStrategyName(init), data.num_states(),
              data.num_landmarks);
  if (init != InitStrategy::kCompare) {
    StartRun run;
    return Finish(imu::SolveFrom(init, data, options, &run), data, options);
  }
  const imu::Comparison comparison =
      imu::CompareInitializations(data, options);
  const MultiStart<imu::Solution>& starts = comparison.starts;
  for (const StartRun& run : starts.runs) PrintStartLine(run);
  if (comparison.truth) {
    PrintStartLine(*comparison.truth);
    const double truth_cost = comparison.truth->report.final_cost;
    for (const StartRun& run : starts.runs) {
      const double difference =
          RelativeCostDifference(run.report.final_cost, truth_cost);
      std::printf("%s vs truth start: relative cost difference %.3e (%s)\n",
                  InitStrategyName(run.strategy), difference,
                  ReachesOptimum(run.report.final_cost, truth_cost)
                      ? "same optimum"
                      : "different optimum");
    }
  }
  std::printf("kept %s (lowest final cost)\n",
              InitStrategyName(starts.runs[starts.kept].strategy));
  return Finish(starts.solution, data, options);
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSlam, "slam",
                         "batch IMU + landmark SLAM, one approach (--approach, "
                         "--jacobians, --init, --data or the simulate flags); "
                         "SE(3) stereo SLAM on a gyro_velocity --data log; "
                         "IMU smoothing of a recorded ASL folder --data with "
                         "--fixes; "
                         "--output writes the estimate",
                         lieslam::app::RunSlamCommand);
