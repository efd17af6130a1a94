// lieslam filter-study: the Monte Carlo studies of thesis Section 4.1.5 on
// the SE(3) filters (studies/filter_study.h): --sweep unset gives Table 4.1
// (sigma 0.05); --sweep=gyro|velocity|measurement|all with --levels the noise
// sweeps of Table 4.2; --sweep=attitude the initial attitude errors of
// Figure 4.12 (0 deg and --levels in degrees, default 7.5:7.5:172.5); the
// stereo studies of Section 4.2.4: --sweep=stereo (Figure 4.14, simulated),
// --sweep=stereo-attitude (Figure 4.13, P0's attitude sigma at --levels in
// degrees, default 10:10:120), --sweep=stereo-real --data=LOG (Figure 4.15,
// the real Starry Night log); 500 trials by default for the last two;
// --own_errors starts each stereo filter from the draw in its own error. Prints
// the summary table. With --out=DIR the run goes into the folder (run.txt,
// trials.csv grown by whole jobs, summary.md), with --shard=I/N, --resume, a
// progress line on stderr and SIGINT stopping it between jobs (rows on disk
// stay whole; --resume finishes); filter-study-merge joins the shards.
#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/solver/timing.h"
#include "studies/filter_study.h"
#include "studies/monte_carlo.h"

DECLARE_string(sweep);
DECLARE_string(shard);
DECLARE_bool(resume);
DECLARE_string(levels);
DECLARE_int32(trials);
DEFINE_bool(own_errors, false,
            "filter-study, stereo sweeps: each filter starts from the drawn "
            "error in its own error definition (default: one start for all, "
            "drawn in the pose axes)");
DEFINE_bool(bias, false,
            "filter-study: the gyro-bias filters of Section 4.3 (RIEKF on G1, "
            "MEKF with bias) instead of Table 4.1's");

namespace lieslam::app {
namespace {

// Set by the first SIGINT (then the default action returns: a second one
// stops at once); the run starts no further job.
std::atomic<bool> stop_requested{false};

extern "C" void RequestStudyStop(int signal_number) {
  stop_requested.store(true);
  std::signal(signal_number, SIG_DFL);
}

int RunFilterStudyCommand(int argc, char** /*argv*/) {
  filter::StudyOptions options;
  AsUsageErrors([&] {
    if (argc != 1) throw std::invalid_argument("unexpected positional argument");
    options.sweep = FlagGiven("sweep") ? FLAGS_sweep : "none";
    if (options.sweep == "stereo-attitude") {
      options.levels.clear();
      for (double degrees : imu::LevelValues(imu::ParseLevelRange(
               FLAGS_levels.empty() ? "10:10:120" : FLAGS_levels))) {
        options.levels.push_back(degrees * M_PI / 180.0);
      }
    } else if (options.sweep == "stereo" || options.sweep == "stereo-real") {
      if (!FLAGS_levels.empty()) {
        throw std::invalid_argument("--levels goes with the swept studies, not " +
                                    options.sweep);
      }
      options.levels = {0.0};
    } else if (options.sweep == "attitude") {
      // Degrees on the command line, as Figure 4.12's axis; ParseLevelRange
      // refuses a zero start, so 0 deg is always the first level.
      options.levels = {0.0};
      for (double degrees : imu::LevelValues(imu::ParseLevelRange(
               FLAGS_levels.empty() ? "7.5:7.5:172.5" : FLAGS_levels))) {
        options.levels.push_back(degrees * M_PI / 180.0);
      }
    } else if (options.sweep != "none") {
      options.levels = imu::LevelValues(imu::ParseLevelRange(
          FLAGS_levels.empty() ? "0.05:0.05:1" : FLAGS_levels));
    } else if (!FLAGS_levels.empty()) {
      throw std::invalid_argument("--levels needs --sweep");
    }
    // The thesis runs 50 trials per level; the shared flag's default is the
    // IMU sweeps' 25.
    // Figures 4.14 and 4.15 run 500.
    const bool five_hundred = options.sweep == "stereo" || options.sweep == "stereo-real";
    options.trials = FlagGiven("trials") ? FLAGS_trials : five_hundred ? 500 : 50;
    options.data = FLAGS_data;
    options.own_errors = FLAGS_own_errors;
    options.threads = FLAGS_threads;
    options.seed = FLAGS_seed;
    options.bias = FLAGS_bias;
  });
  // A folder run's study checks its options (and --shard) as it starts:
  // what it refuses there is a bad command line.
  if (!FLAGS_out.empty()) {
    return AsUsageErrors([&] {
      filter::StudyRunOptions run;
      run.out_dir = FLAGS_out;
      ParseShardFlag(FLAGS_shard, &run.shard_index, &run.shard_count);
      run.resume = FLAGS_resume;
      run.progress = stderr;
      run.stop = &stop_requested;
      std::signal(SIGINT, RequestStudyStop);
      const filter::StudyRunStatus status = filter::RunFilterStudyInFolder(options, run);
      std::signal(SIGINT, SIG_DFL);
      if (!status.finished) {
        std::fprintf(stderr, "filter-study: interrupted: %zu of %zu jobs in %s; rerun "
                             "with --resume to finish\n",
                     status.jobs_done, status.jobs_planned, FLAGS_out.c_str());
        return kExitInterrupted;
      }
      if (run.shard_count == 1) {
        std::ifstream summary(FLAGS_out + "/summary.md");
        std::printf("%s", std::string(std::istreambuf_iterator<char>(summary),
                                      std::istreambuf_iterator<char>())
                              .c_str());
      }
      return kExitSuccess;
    });
  }
  if (FlagGiven("shard") || FLAGS_resume) {
    throw UsageError("--shard and --resume need --out=DIR");
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<filter::TrialResult> results = filter::RunFilterStudy(options);
  const double seconds = SecondsSince(start);
  const std::string table = filter::StudySummaryTable(options, results);
  std::printf("%s", table.c_str());
  const size_t runs = results.size();
  std::printf("filter-study: %zu filter runs (%d levels x %d trials) in "
              "%.2f s, %.0f runs/s\n",
              runs, static_cast<int>(options.levels.size()), options.trials,
              seconds, runs / seconds);
  return kExitSuccess;
}

int RunFilterStudyMergeCommand(int argc, char** argv) {
  if (FLAGS_out.empty()) throw std::invalid_argument("--out DIR is required");
  filter::MergeFilterStudy(std::vector<std::string>(argv + 1, argv + argc), FLAGS_out);
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kFilterStudy, "filter-study",
                         "Monte Carlo studies of the SE(3) filters (thesis "
                         "Section 4.1.5): Table 4.1, or --sweep=gyro|velocity|"
                         "measurement|all over --levels (Table 4.2)",
                         lieslam::app::RunFilterStudyCommand);
LIESLAM_REGISTER_COMMAND(kFilterStudyMerge, "filter-study-merge",
                         "merge the --out folders of filter-study --shard runs: "
                         "lieslam filter-study-merge --out=DIR SHARD_DIR...",
                         lieslam::app::RunFilterStudyMergeCommand);
