// lieslam init-basin: the IMU basin study. On the Monte Carlo
// trials at the top of the Table 5.3 sweeps, solve from dead reckoning, from
// incremental initialization, from the IMU EKF-SLAM filter and from the truth; print a Markdown table of
// how often each truth-free start reached the truth-started optimum, and
// write one CSV row per solve to --out when given.
#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "studies/basin_study.h"
#include "lieslam/io/atomic_file.h"

DEFINE_double(top, 0.8,
              "init-basin: without --levels, the levels of each sweep's "
              "Table 5.3 range >= TOP times its largest (0.8: sensors 0.8..1, "
              "biases 0.08..0.1; 1: the largest only)");

namespace lieslam::app {
namespace {

bool IsDefault(const char* flag) {
  return gflags::GetCommandLineFlagInfoOrDie(flag).is_default;
}

int RunInitBasinCommand(int argc, char** /*argv*/) {
  KeepSolverBuffersMapped();
  RejectUnusedCommonFlags();
  RejectGivenFlags({"keyframes", "preintegration"},
                   "is for slam, compare, montecarlo and bench-keyframes");
  if (argc > 1) throw std::invalid_argument("unexpected positional argument");
  if (!FLAGS_data.empty()) {
    throw std::invalid_argument("--data: the basin study simulates its data");
  }
  if (FLAGS_trials < 1) throw std::invalid_argument("--trials must be >= 1");
  imu::BasinStudyConfig config;
  config.trials.scenario = ScenarioFromFlags();
  config.trials.sweeps = imu::ParseNoiseSweeps(FLAGS_sweep);
  if (!FLAGS_levels.empty()) {
    config.trials.levels = imu::ParseLevelRange(FLAGS_levels);
  }
  config.trials.trials = FLAGS_trials;
  // Approaches 1 and 3 (right and left perturbation) unless given.
  config.trials.approaches = imu::ParseApproachList(
      IsDefault("approaches") ? "1,3" : FLAGS_approaches);
  config.trials.modes = imu::ParseJacobianModeList(FLAGS_jacobians);
  config.trials.solver = ParseSolverKind(FLAGS_solver);
  config.trials.solver_name = FLAGS_solver;
  config.trials.max_iterations = FLAGS_max_iterations;
  config.trials.seed = FLAGS_seed;
  config.top_fraction = FLAGS_top;
  config.window = ParseWindowLength(FLAGS_window_length);
  const std::vector<imu::BasinSolve> solves =
      imu::RunBasinStudy(config, FLAGS_threads);
  if (!FLAGS_out.empty()) {
    AtomicFile file(FLAGS_out);
    file.stream() << imu::BasinCsv(solves);
    file.Commit();
  }
  std::printf("window %s, solver %s, max %d iterations, seed %llu; reached "
              "= relative final-cost difference to the truth start <= 1e-6\n",
              WindowLengthText(config.window).c_str(), FLAGS_solver.c_str(),
              FLAGS_max_iterations,
              static_cast<unsigned long long>(FLAGS_seed));
  std::printf("%s", imu::BasinTable(solves).c_str());
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kInitBasin, "init-basin",
                         "how often dead-reckoning, incremental and filter starts "
                         "reach the truth-started optimum on the top of the "
                         "Table 5.3 sweeps (--sweep, --top, --levels, --trials, "
                         "--approaches, --window_length, --out CSV)",
                         lieslam::app::RunInitBasinCommand);
