// lieslam slam: one approach of the thesis on a simulated scenario or an IMU
// log, printing the cost and RMSE of every iteration and the final
// evaluation; or, for a gyro-velocity log, the SE(3) stereo problem
// (apps/gyro_velocity_slam.h). The initial estimate comes from --init;
// --init=compare solves from every truth-free start, keeps the lowest final
// cost and, when the data has ground truth, reports the cost reached from the
// truth. With --output it writes the estimate as CSV.
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/initialization.h"
#include "lieslam/io/atomic_file.h"
#include "lieslam/io/input_error.h"

DEFINE_int32(approach, 1, "approach of thesis Chapter 5, 1..6");
DEFINE_string(jacobians, "exact",
              "exact (THEORY 3.2/6.2) | thesis (Tables 5.1/5.2 as printed, "
              "corrected D^R and Approach 6)");
DEFINE_string(window_length, lieslam::imu::kDefaultWindowLength,
              "incremental initialization window: SECONDS with an s suffix "
              "(e.g. 1s) or a number of states (e.g. 100)");
DEFINE_int32(window_lag, lieslam::kAllWindows,
             "incremental initialization: earlier windows each window solve "
             "frees besides the new one (older states keep their solved "
             "values; linear in the run); -1 frees the whole prefix");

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

// --output: one row per state and per landmark, every double with %.17g;
// `converged` is 1 or 0 on every row (0: the last estimate of a solve that
// hit its iteration limit). Landmark rows fill the position columns only.
void WriteEstimateCsv(const imu::Estimate& estimate, bool converged,
                      const std::string& path) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "type,index,converged,qx,qy,qz,qw,vx,vy,vz,px,py,pz,bgx,bgy,bgz,bax,"
         "bay,baz\n";
  char buffer[32];
  const auto number = [&buffer](double x) {
    std::snprintf(buffer, sizeof(buffer), "%.17g", x);
    return std::string(buffer);
  };
  for (size_t k = 0; k < estimate.states.size(); ++k) {
    const ExtendedPoseBiasd& x = estimate.states[k];
    out << "state," << k << ',' << converged;
    const Eigen::Vector4d q = x.quaternion().coeffs();
    for (int i = 0; i < 4; ++i) out << ',' << number(q(i));
    for (int i = 0; i < 12; ++i) out << ',' << number(x.vectors()(i));
    out << '\n';
  }
  for (size_t j = 0; j < estimate.landmarks.size(); ++j) {
    const Eigen::Vector3d& p = estimate.landmarks[j];
    out << "landmark," << j << ',' << converged << ",,,,,,,,"
        << number(p.x()) << ',' << number(p.y()) << ',' << number(p.z())
        << ",,,,,,\n";
  }
  file.Commit();
}

// Throws InputError ("DATA: landmark ...") for landmarks that nothing
// measures: a singular problem, refused before solving.
void RejectUnconstrainedLandmarks(const imu::ImuDataset& data,
                                  const imu::InitializationOptions& options) {
  const std::unique_ptr<imu::SlamProblem> problem = imu::BuildProblem(
      options.approach, options.mode, data, imu::Initialize(data));
  const std::vector<int> free = imu::UnconstrainedLandmarks(*problem);
  if (free.empty()) return;
  std::string list;
  for (size_t k = 0; k < free.size() && k < 5; ++k) {
    list += (k ? ", " : "") + std::to_string(free[k]);
  }
  if (free.size() > 5) list += ", ...";
  throw InputError(FLAGS_data.empty() ? "simulated data" : FLAGS_data, 0,
                   std::to_string(free.size()) + " of " +
                       std::to_string(data.num_landmarks) +
                       " landmarks have no measurement (" + list +
                       "): their positions are unconstrained and the problem "
                       "is singular");
}

// Prints the report, writes --output and gives the exit status.
int Finish(const imu::SolveReport& report, bool has_truth) {
  PrintReport(report, has_truth);
  std::printf("converged: %s\n", report.converged ? "yes" : "no");
  if (!FLAGS_output.empty()) {
    WriteEstimateCsv(report.estimate, report.converged, FLAGS_output);
  }
  return SolveExitStatus("slam", report.converged, report.termination,
                         report.iterations,
                         FLAGS_output.empty() ? "" : "converged = 0");
}

int RunSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  try {
    if (IsGyroVelocityLog()) {
      return RunGyroVelocitySlam(
          gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
    }
    RejectUnusedCommonFlags(/*writes_output=*/true);
    const std::string init = FLAGS_init.empty() ? "dead_reckoning" : FLAGS_init;
    const bool compare = init == "compare";
    const imu::InitStrategy strategy =
        compare ? imu::InitStrategy::kDeadReckoning
                : imu::ParseInitStrategy(init);
    const imu::InitializationOptions options =
        InitializationOptionsFromFlags(true);
    const imu::ImuDataset data = LoadOrSimulate();
    RejectUnconstrainedLandmarks(data, options);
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
      return Finish(run.report, data.has_truth());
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
    return Finish(kept.report, data.has_truth());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kSlam, "slam",
                         "batch IMU + landmark SLAM, one approach (--approach, "
                         "--jacobians, --init, --data or the simulate flags); "
                         "SE(3) stereo SLAM on a gyro_velocity --data log; "
                         "--output writes the estimate",
                         lieslam::app::RunSlamCommand);
