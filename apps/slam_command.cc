// lieslam slam: one approach of the thesis on a simulated scenario or an IMU
// log, printing the cost and RMSE of every iteration and the final
// evaluation; or, for a gyro-velocity log, the SE(3) stereo problem
// (apps/gyro_velocity_slam.h). The initial estimate comes from --init;
// --init=compare solves from every truth-free start, keeps the lowest final
// cost and, when the data has ground truth, reports the cost reached from the
// truth.
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/initialization.h"

DEFINE_int32(approach, 1, "approach of thesis Chapter 5, 1..6");
DEFINE_string(jacobians, "exact",
              "exact (THEORY 3.2/6.2) | thesis (Tables 5.1/5.2 as printed, "
              "corrected D^R and Approach 6)");
DEFINE_string(window_length, lieslam::imu::kDefaultWindowLength,
              "incremental initialization window: SECONDS with an s suffix "
              "(e.g. 1s) or a number of states (e.g. 100)");

namespace lieslam::app {
namespace {

void PrintReport(const imu::SolveReport& report, bool has_truth) {
  std::printf("%4s %16s %10s %10s %10s %10s %10s %10s\n", "iter", "cost",
              "att[deg]", "vel[m/s]", "pos[m]", "bg[rad/s]", "ba[m/s2]",
              "lmk[m]");
  for (const imu::IterationRecord& r : report.history) {
    std::printf("%4d %16.10g %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e\n",
                r.iteration, r.cost, r.rmse.attitude_deg, r.rmse.velocity,
                r.rmse.position, r.rmse.gyro_bias, r.rmse.accel_bias,
                r.rmse.landmark);
  }
  std::printf("final cost %.12g after %d iterations (%s), %.3f s "
              "(evaluation %.3f s, linear solver %.3f s)\n",
              report.final_cost, report.iterations, report.termination.c_str(),
              report.wall_time, report.evaluation_time,
              report.linear_solver_time);
  if (has_truth) {
    const imu::Rmse& e = report.rmse;
    std::printf("RMSE: attitude %.4g deg, velocity %.4g m/s, position %.4g m, "
                "gyro bias %.4g rad/s, accel bias %.4g m/s^2, landmarks %.4g m\n",
                e.attitude_deg, e.velocity, e.position, e.gyro_bias,
                e.accel_bias, e.landmark);
  }
}

// One line per start of --init=compare.
void PrintStrategyLine(const imu::StrategyRun& run) {
  const imu::SolveReport& r = run.report;
  std::printf("init %-14s final cost %.12g, %d iterations (%s), init %.3f s",
              imu::InitStrategyName(run.strategy), r.final_cost, r.iterations,
              r.termination.c_str(), run.init_time);
  if (run.strategy == imu::InitStrategy::kIncremental) {
    std::printf(" (%d windows)", run.windows);
  }
  std::printf(", solve %.3f s\n", r.wall_time);
}

int RunSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  try {
    if (IsGyroVelocityLog()) {
      return RunGyroVelocitySlam(
          gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
    }
    RejectUnusedCommonFlags();
    const std::string init = FLAGS_init.empty() ? "dead_reckoning" : FLAGS_init;
    const bool compare = init == "compare";
    const imu::InitStrategy strategy =
        compare ? imu::InitStrategy::kDeadReckoning
                : imu::ParseInitStrategy(init);
    imu::InitializationOptions options;
    options.approach = FLAGS_approach;
    options.mode = imu::ParseJacobianMode(FLAGS_jacobians);
    options.solve = SolveOptionsFromFlags(true);
    options.window = ParseWindowLength(FLAGS_window_length);
    const imu::ImuDataset data = LoadOrSimulate();
    if (strategy == imu::InitStrategy::kTruth && !data.has_truth()) {
      throw std::invalid_argument("--init=truth: the data has no ground truth");
    }
    std::printf("approach %d, jacobians %s, solver %s, init %s: %d states, "
                "%d landmarks\n",
                FLAGS_approach, imu::JacobianModeName(options.mode),
                FLAGS_solver.c_str(), init.c_str(), data.num_states(),
                data.num_landmarks);
    if (!compare) {
      const imu::StrategyRun run = imu::RunStrategy(strategy, data, options);
      PrintReport(run.report, data.has_truth());
      return run.report.converged ? 0 : 1;
    }
    const imu::Comparison comparison =
        imu::CompareInitializations(data, options);
    for (const imu::StrategyRun& run : comparison.runs) PrintStrategyLine(run);
    const imu::StrategyRun& kept = comparison.runs[comparison.kept];
    if (comparison.truth) {
      PrintStrategyLine(*comparison.truth);
      const double truth_cost = comparison.truth->report.final_cost;
      for (const imu::StrategyRun& run : comparison.runs) {
        const double difference =
            imu::RelativeCostDifference(run.report.final_cost, truth_cost);
        std::printf("%s vs truth start: relative cost difference %.3e (%s)\n",
                    imu::InitStrategyName(run.strategy), difference,
                    imu::ReachesOptimum(run.report.final_cost, truth_cost)
                        ? "same optimum"
                        : "different optimum");
      }
    }
    std::printf("kept %s (lowest final cost)\n",
                imu::InitStrategyName(kept.strategy));
    PrintReport(kept.report, data.has_truth());
    return kept.report.converged ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam: %s\n", e.what());
    return 1;
  }
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSlam, "slam",
                         "batch IMU + landmark SLAM, one approach (--approach, "
                         "--jacobians, --init, --data or the simulate flags); "
                         "SE(3) stereo SLAM on a gyro_velocity --data log",
                         lieslam::app::RunSlamCommand);
