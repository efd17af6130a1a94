// lieslam montecarlo: noise sweeps of the six approaches x Jacobian modes on
// the simulated scenario (Table 5.3), into CSV files; and montecarlo-merge,
// which joins the output directories of --shard runs (docs/MONTE_CARLO.md).
#include <gflags/gflags.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "apps/keyframe_slam.h"
#include "studies/monte_carlo.h"


DEFINE_string(shard, "0/1",
              "montecarlo: I/N runs planned trials i with i % N == I");
DEFINE_bool(resume, false,
            "montecarlo: keep the complete trials already in --out");
DEFINE_bool(nees, false,
            "montecarlo: NEES of the final state from ceres::Covariance");
DEFINE_string(only, "", "montecarlo: run one trial, SWEEP:LEVEL_INDEX:TRIAL");
DEFINE_bool(solve_every_approach, false,
            "montecarlo: solve every approach, also those whose problem is "
            "equivalent to one already solved in the trial (by default their "
            "rows are copied)");

namespace lieslam::app {
namespace {

// Set by the first SIGINT: RunMonteCarlo starts no further trial and returns
// once the running ones are written. The handler then restores the default
// action, so a second SIGINT stops the process at once (the rows on disk
// stay complete: each is one write).
std::atomic<bool> interrupt_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free,
              "set from a signal handler");

extern "C" void RequestStop(int signal_number) {
  interrupt_requested.store(true);
  std::signal(signal_number, SIG_DFL);
}

int RunMonteCarloCommand(int argc, char** /*argv*/) {
  KeepSolverBuffersMapped();
  RejectUnusedCommonFlags();
  if (argc > 1) throw std::invalid_argument("unexpected positional argument");
  if (FLAGS_out.empty()) throw std::invalid_argument("--out DIR is required");
  if (!FLAGS_data.empty()) {
    throw std::invalid_argument("--data: Monte Carlo runs simulate their data");
  }
  if (FLAGS_trials < 1) throw std::invalid_argument("--trials must be >= 1");
  imu::MonteCarloConfig config;
  config.scenario = ScenarioFromFlags();
  config.sweeps = imu::ParseNoiseSweeps(FLAGS_sweep);
  if (!FLAGS_levels.empty()) {
    config.levels = imu::ParseLevelRange(FLAGS_levels);
  }
  config.trials = FLAGS_trials;
  config.approaches = imu::ParseApproachList(FLAGS_approaches);
  // slam's --jacobians defaults to exact; a sweep compares both modes.
  const bool jacobians_given =
      !gflags::GetCommandLineFlagInfoOrDie("jacobians").is_default;
  config.modes = imu::ParseJacobianModeList(
      jacobians_given ? FLAGS_jacobians : "exact,thesis");
  // The shared --solver defaults to lm; a sweep keeps the thesis's
  // Gauss-Newton (MonteCarloConfig::solver) unless the flag is given.
  if (!gflags::GetCommandLineFlagInfoOrDie("solver").is_default) {
    config.solver = ParseSolverKind(FLAGS_solver);
    config.solver_name = FLAGS_solver;
  }
  // The shared --max_iterations defaults to 100; a sweep keeps its own
  // budget (MonteCarloConfig::max_iterations) unless the flag is given.
  if (!gflags::GetCommandLineFlagInfoOrDie("max_iterations").is_default) {
    config.max_iterations = FLAGS_max_iterations;
  }
  config.seed = FLAGS_seed;
  config.nees = FLAGS_nees;
  config.solve_every_approach = FLAGS_solve_every_approach;
  if (FlagGiven("preintegration")) {
    throw std::invalid_argument(
        "montecarlo solves each approach with its own preintegrated error; "
        "--preintegration is for slam");
  }
  if (!FLAGS_keyframes.empty()) {
    config.keyframes = imu::ParseKeyframeSchedule(FLAGS_keyframes);
    if (config.nees) {
      throw std::invalid_argument("--nees is not available with --keyframes");
    }
  }
  imu::MonteCarloRunOptions options;
  options.out_dir = FLAGS_out;
  options.threads = FLAGS_threads;
  ParseShardFlag(FLAGS_shard, &options.shard_index, &options.shard_count);
  options.resume = FLAGS_resume;
  if (!FLAGS_only.empty()) options.only = imu::ParseTrialKey(FLAGS_only);
  options.progress = stderr;
  options.progress_is_terminal = ::isatty(::fileno(stderr)) == 1;
  options.stop = &interrupt_requested;
  std::signal(SIGINT, RequestStop);
  const imu::MonteCarloRunStatus status = imu::RunMonteCarlo(config, options);
  std::signal(SIGINT, SIG_DFL);
  if (!status.finished) {
    std::fprintf(stderr,
                 "montecarlo: interrupted: %zu of %zu trials written to %s; "
                 "rerun with --resume to finish\n",
                 status.trials_written, status.trials_planned,
                 FLAGS_out.c_str());
    return kExitInterrupted;
  }
  return kExitSuccess;
}

int RunMergeCommand(int argc, char** argv) {
  if (FLAGS_out.empty()) throw std::invalid_argument("--out DIR is required");
  imu::MergeMonteCarlo(std::vector<std::string>(argv + 1, argv + argc),
                       FLAGS_out);
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kMonteCarlo, "montecarlo",
                         "noise sweeps (Table 5.3) of the approaches x "
                         "Jacobian modes: trials.csv, iterations.csv, "
                         "summary.csv, run.json in --out",
                         lieslam::app::RunMonteCarloCommand);
LIESLAM_REGISTER_COMMAND(kMonteCarloMerge, "montecarlo-merge",
                         "merge the --out directories of montecarlo --shard "
                         "runs: lieslam montecarlo-merge --out=DIR SHARD_DIR...",
                         lieslam::app::RunMergeCommand);
