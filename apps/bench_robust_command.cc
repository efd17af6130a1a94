// lieslam bench-robust --g2o=A,B: pose graphs with injected wrong loop
// closures solved by each method (bench/robust_benchmark.h), a line per
// trial (also to --output as CSV) and a Markdown summary table.
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/robust_benchmark.h"
#include "lieslam/io/atomic_file.h"

DECLARE_string(g2o);
DECLARE_double(inlier_probability);
DEFINE_string(fractions, "0.1,0.3,0.5",
              "bench-robust: outlier fractions of the loop closures");
DEFINE_string(seeds, "1,2,3,4,5", "bench-robust: corruption seeds");
DEFINE_string(methods, "none,huber,cauchy,gnc_tls,gnc_gm",
              "bench-robust: none | huber | cauchy | gnc_tls | gnc_gm");
DEFINE_string(corruption, "add", "bench-robust: add | replace loop closures");
DEFINE_bool(gnc_known_odometry, true,
            "bench-robust: GNC keeps the odometry at weight 1");

namespace lieslam::app {
namespace {

int RunBenchRobustCommand(int argc, char** /*argv*/) {
  if (argc != 1 || FLAGS_g2o.empty()) {
    std::fprintf(stderr, "usage: lieslam bench-robust --g2o=A,B [--flags]\n");
    return kExitUsage;
  }
  RobustBenchmarkOptions options;
  try {
    options.fractions.clear();
    for (const std::string& item : CommaSeparated(FLAGS_fractions)) {
      size_t used = 0;
      options.fractions.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
      CheckOutlierFraction(options.fractions.back());
    }
    options.seeds.clear();
    for (const std::string& item : CommaSeparated(FLAGS_seeds)) {
      size_t used = 0;
      options.seeds.push_back(std::stoull(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    }
    options.methods = CommaSeparated(FLAGS_methods);
    for (const std::string& method : options.methods) {
      if (method != "gnc_tls" && method != "gnc_gm") ParseRobustLoss(method);
    }
    options.mode = ParseCorruptionMode(FLAGS_corruption);
    if (!(FLAGS_inlier_probability > 0 && FLAGS_inlier_probability < 1)) {
      throw std::invalid_argument("--inlier_probability must be in (0, 1)");
    }
    if (FLAGS_repeats < 1 || FLAGS_max_iterations < 1) {
      throw std::invalid_argument("--repeats and --max_iterations must be >= 1");
    }
  } catch (const std::exception& error) {
    throw UsageError(
        std::string("bad --fractions, --seeds, --methods, --corruption, "
                    "--inlier_probability, --repeats or --max_iterations: ") +
        error.what());
  }
  options.known_odometry = FLAGS_gnc_known_odometry;
  options.inlier_probability = FLAGS_inlier_probability;
  options.max_iterations = FLAGS_max_iterations;
  options.reference_runs = FLAGS_repeats;
  std::vector<RobustTrial> trials;
  std::printf("%s\n", RobustTrialHeader().c_str());
  for (const std::string& path : CommaSeparated(FLAGS_g2o)) {
    const std::vector<RobustTrial> file_trials =
        RunRobustBenchmark(path, options, [](const RobustTrial& trial) {
          std::printf("%s\n", RobustTrialLine(trial).c_str());
          std::fflush(stdout);
        });
    trials.insert(trials.end(), file_trials.begin(), file_trials.end());
  }
  std::printf("\n%s", RobustSummaryTable(trials).c_str());
  if (!FLAGS_output.empty()) {
    AtomicFile file(FLAGS_output);
    file.stream() << RobustTrialHeader() << '\n';
    for (const RobustTrial& trial : trials) {
      file.stream() << RobustTrialLine(trial) << '\n';
    }
    file.Commit();
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchRobust, "bench-robust",
    "pose graphs with injected wrong loop closures: "
    "plain, Huber, Cauchy and GNC against the "
    "outlier-free solution",
    lieslam::app::RunBenchRobustCommand, lieslam::app::ErrorPrefix::kUsageOnly);
