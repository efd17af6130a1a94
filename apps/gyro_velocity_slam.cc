// Exit status of `lieslam slam` on a gyro-velocity log (README, "Exit
// status"): 0 when the solve converged; 3 when it stopped at
// --max_iterations (then "NOT CONVERGED" and Ceres's reason are printed, and
// the outputs are written, the estimate marked "# converged: no": usable,
// only not optimal); 1 when Ceres failed outright, for bad input and for bad
// flags (nothing written).
#include "apps/gyro_velocity_slam.h"

#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/gyro_velocity/initialization.h"
#include "lieslam/io/sigma_csv.h"
#include "lieslam/io/tum.h"
#include "lieslam/solver/solve.h"
#include "lieslam/solver/timing.h"

DEFINE_string(truth_output, "",
              "gyro_velocity logs: write the ground truth of the window as TUM");

namespace lieslam::app {
namespace {

using gyro_velocity::Dataset;
using gyro_velocity::InitializationOptions;
using gyro_velocity::ProblemOptions;
using gyro_velocity::Solution;

// What the starts printed while they were built: the incremental
// initialization's windows and the notes of starts moved in front of the
// cameras.
void PrintStartNotes(const std::vector<StartRun>& runs,
                     const IncrementalOptions& incremental) {
  for (const StartRun& run : runs) {
    if (run.strategy == InitStrategy::kIncremental) {
      std::printf("incremental initialization: %d windows of %s, %.3f s\n",
                  run.windows, WindowLengthText(incremental.window).c_str(),
                  run.init_time);
    }
    if (!run.note.empty()) std::printf("%s\n", run.note.c_str());
  }
}

}  // namespace

void PrintAccuracy(const char* label, const Accuracy& a) {
  std::printf("%-16s attitude RMSE %8.4f deg, max %8.4f deg; position RMSE "
              "%8.5f m, max %8.5f m",
              label, a.attitude_rmse_deg, a.attitude_max_deg, a.position_rmse,
              a.position_max);
  if (!std::isnan(a.within_3_sigma)) {
    std::printf("; %.2f%% of per-axis errors within 3 sigma",
                100.0 * a.within_3_sigma);
  }
  std::printf("\n");
}

int RunGyroVelocitySlam(const Dataset& data) {
  const InitializationOptions options = GyroVelocityOptionsFromFlags();
  const ProblemOptions& problem = options.problem;
  const InitStrategy init = InitStrategyFromFlag(
      InitStrategy::kDeadReckoning, gyro_velocity::kGyroVelocityStarts);
  if (!FLAGS_truth_output.empty() && !data.has_truth()) {
    throw std::invalid_argument("--truth_output, but the log has no true_pose");
  }
  const bool from_truth = init == InitStrategy::kTruth;
  const std::vector<InitStrategy> strategies = gyro_velocity::StartsOf(init, data);
  const gyro_velocity::Comparison comparison = gyro_velocity::SolveFromStarts(
      strategies, data, options, data.has_truth() && !from_truth);
  const MultiStart<Solution>& starts = comparison.starts;
  PrintStartNotes(starts.runs, options.incremental);
  if (starts.runs.size() > 1) {
    for (const StartRun& run : starts.runs) {
      std::printf("init %-14s final cost %.12g, %d iterations (%s), start "
                  "%.4f s, solve %.3f s\n",
                  InitStrategyName(run.strategy), run.report.final_cost,
                  run.report.iterations, run.report.termination.c_str(),
                  run.init_time, run.report.wall_time);
      if (data.has_truth()) {
        PrintAccuracy(("  " + std::string(InitStrategyName(run.strategy)) + ":")
                          .c_str(),
                      run.accuracy);
      }
    }
    std::printf("kept %s (lowest final cost)\n",
                InitStrategyName(starts.runs[starts.kept].strategy));
  }
  const Solution& kept = starts.solution;
  const SolveReport& report = kept.report;
  const gyro_velocity::Window window = kept.problem->window();
  std::printf("gyro_velocity: poses %d:%d (%d), %d stereo measurements%s, "
              "landmarks %s, measurement %s, perturbation %s, error %s, "
              "robust %s, start %s (%.4f s)\n",
              window.first, window.last, kept.problem->num_poses(),
              kept.problem->num_measurements(),
              kept.problem->num_dropped_measurements() > 0
                  ? (" (" +
                     std::to_string(kept.problem->num_dropped_measurements()) +
                     " not triangulable, dropped)")
                        .c_str()
                  : "",
              FLAGS_landmarks.c_str(), FLAGS_measurement.c_str(),
              PerturbationName(problem.perturbation),
              InvariantErrorName(problem.error),
              RobustLossName(problem.robust),
              InitStrategyName(starts.runs[starts.kept].strategy),
              starts.runs[starts.kept].init_time);
  std::printf("cost %.12g -> %.12g after %d iterations (%s), %.3f s\n",
              report.initial_cost, report.final_cost, report.iterations,
              report.termination.c_str(), report.wall_time);
  if (report.failed) {
    std::fprintf(stderr, "slam: the solve failed: %s\n", report.message.c_str());
    return kExitFailure;
  }
  if (!report.converged) {
    std::printf("NOT CONVERGED: %s\n", report.message.c_str());
  }
  std::vector<Vector6d> sigmas;
  try {
    MarginalsTiming timing;
    const auto start = std::chrono::steady_clock::now();
    sigmas = gyro_velocity::PoseSigmas(*kept.problem, problem.perturbation,
                                       &timing);
    std::printf("marginal covariance of %d poses: %.3f s (factorization "
                "%.3f s, selected inversion %.3f s)\n",
                kept.problem->num_poses(), SecondsSince(start),
                timing.factorize, timing.invert);
  } catch (const SingularInformationError& error) {
    std::printf("marginal covariance: not computable (%s)\n", error.what());
  }
  const std::vector<double> all_stamps = data.PoseTimes();
  const std::vector<double> stamps(all_stamps.begin() + window.first,
                                   all_stamps.begin() + window.last + 1);
  if (data.has_truth()) {
    PrintAccuracy("dead reckoning:",
                  gyro_velocity::EvaluateAgainstTruth(
                      data, problem,
                      gyro_velocity::DeadReckon(data, problem).states, {}));
    PrintAccuracy("estimate:", gyro_velocity::EvaluateAgainstTruth(
                                   data, problem, kept.estimate.states, sigmas));
    if (comparison.truth) {
      const Solution& truth = *comparison.truth;
      PrintAccuracy("from the truth:",
                    gyro_velocity::EvaluateAgainstTruth(
                        data, problem, truth.estimate.states, {}));
      std::printf("final cost from %s %.12g, from the truth %.12g "
                  "(%s), relative difference %.3e\n",
                  InitStrategyName(starts.runs[starts.kept].strategy),
                  report.final_cost, truth.report.final_cost,
                  truth.report.termination.c_str(),
                  std::abs(report.final_cost - truth.report.final_cost) /
                      std::abs(truth.report.final_cost));
    }
  }
  const std::string status =
      ConvergenceStatus(report.converged, report.termination);
  if (!FLAGS_output.empty()) {
    WriteTum(FLAGS_output, stamps, kept.estimate.states, status);
  }
  if (!FLAGS_truth_output.empty()) {
    WriteTum(FLAGS_truth_output, stamps,
             std::vector<SE3d>(data.true_poses.begin() + window.first,
                               data.true_poses.begin() + window.last + 1));
  }
  if (!FLAGS_sigma_output.empty() && !sigmas.empty()) {
    WritePoseSigmas(FLAGS_sigma_output, stamps, sigmas);
  }
  return SolveExitStatus("slam", report.converged, report.termination,
                         report.iterations,
                         FLAGS_output.empty() ? "" : "converged: no");
}

}  // namespace lieslam::app
