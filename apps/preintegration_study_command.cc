// lieslam preintegration-study: the NEES of the left-invariant,
// right-invariant and Forster preintegrated errors against the truth of the
// continuous simulator (studies/preintegration_study.h). --sweep=noise (the
// default datasheet densities times --levels, default 1,3,10,30,100, at
// --interval seconds), --sweep=interval (--levels in s, default
// 0.05,0.1,0.2,0.5,1, at --density_scale times the nominal noise) or
// --sweep=all (both, default levels); --trials (500) per level. Prints a
// table per sweep; with --out=DIR writes DIR/<sweep>.csv (one row per level
// and formulation) and DIR/summary.md. --imu_rate (100 Hz) sets the sample
// rate, --truth_model=discrete the preintegration's own model as the truth,
// --noise_free the pure discretization error, --bias_offset a drawn offset of
// the linearization bias.
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "lieslam/io/atomic_file.h"
#include "lieslam/solver/timing.h"
#include "studies/preintegration_study.h"

DECLARE_double(imu_rate);  // apps/simulate_command.cc: 100 Hz
DEFINE_double(interval, 0.5,
              "preintegration-study, noise sweep: keyframe interval (s)");
DEFINE_double(density_scale, 1.0,
              "preintegration-study, interval sweep: noise densities as a "
              "multiple of the nominal datasheet densities");
DEFINE_bool(noise_free, false,
            "preintegration-study: draw no noise (the covariance keeps the "
            "level's densities): the NEES of the pure discretization error");
DEFINE_string(truth_model, "continuous",
              "preintegration-study: continuous (the continuous simulator's "
              "truth) | discrete (the noise-free samples integrated exactly, "
              "the preintegration's own model)");
DEFINE_double(bias_offset, 0.0,
              "preintegration-study: sigma per axis (rad/s, m/s^2) of a drawn "
              "offset of the linearization bias from the true bias "
              "(0: preintegrate at the true bias)");

namespace lieslam::app {
namespace {

// A comma-separated list of numbers; throws std::invalid_argument.
std::vector<double> ParseLevels(const std::string& text) {
  std::vector<double> levels;
  for (const std::string& item : CommaSeparated(text)) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || used == 0) {
      BadFlag("levels", text, "a comma-separated list of numbers");
    }
    levels.push_back(value);
  }
  if (levels.empty()) BadFlag("levels", text, "a comma-separated list of numbers");
  return levels;
}

int RunPreintegrationStudyCommand(int argc, char** /*argv*/) {
  std::vector<imu::PreintegrationStudyOptions> studies;
  AsUsageErrors([&] {
    if (argc != 1) throw std::invalid_argument("unexpected positional argument");
    std::vector<std::string> sweeps;
    if (FLAGS_sweep == "all") {
      sweeps = {"noise", "interval"};
      if (!FLAGS_levels.empty()) {
        throw std::invalid_argument("--levels needs --sweep=noise or --sweep=interval");
      }
    } else if (FLAGS_sweep == "noise" || FLAGS_sweep == "interval") {
      sweeps = {FLAGS_sweep};
    } else {
      BadFlag("sweep", FLAGS_sweep, "noise | interval | all");
    }
    for (const std::string& sweep : sweeps) {
      imu::PreintegrationStudyOptions options;
      options.sweep = sweep;
      if (!FLAGS_levels.empty()) options.levels = ParseLevels(FLAGS_levels);
      options.interval = FLAGS_interval;
      options.density_scale = FLAGS_density_scale;
      options.noise_free = FLAGS_noise_free;
      options.truth = FLAGS_truth_model;
      options.bias_offset = FLAGS_bias_offset;
      options.imu_rate = FLAGS_imu_rate;
      options.trials = FlagGiven("trials") ? FLAGS_trials : 500;
      options.seed = FLAGS_seed;
      options.threads = FLAGS_threads;
      imu::CheckPreintegrationStudyOptions(options);
      studies.push_back(options);
    }
  });
  // What the study itself refuses of its options is a bad command line too.
  AsUsageErrors([&] {
    if (!FLAGS_out.empty()) std::filesystem::create_directories(FLAGS_out);
    std::string summary = "# Preintegration consistency\n\n";
    for (const imu::PreintegrationStudyOptions& options : studies) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<imu::PreintegrationRow> rows =
          imu::RunPreintegrationStudy(options);
      const double seconds = SecondsSince(start);
      const std::string section = "## " + options.sweep + " sweep\n\n" +
                                  imu::DescribePreintegrationStudy(options) +
                                  "\n\n" + imu::PreintegrationTable(rows) + "\n";
      std::printf("%s", section.c_str());
      std::printf("preintegration-study: %s sweep, %zu levels x %d trials in %.2f s\n\n",
                  options.sweep.c_str(), rows.size() / imu::kNumPreintegrationForms,
                  options.trials, seconds);
      std::fflush(stdout);
      summary += section;
      if (!FLAGS_out.empty()) {
        AtomicFile csv(FLAGS_out + "/" + options.sweep + ".csv");
        csv.stream() << imu::PreintegrationCsv(rows);
        csv.Commit();
      }
    }
    if (!FLAGS_out.empty()) {
      AtomicFile file(FLAGS_out + "/summary.md");
      file.stream() << summary;
      file.Commit();
    }
  });
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kPreintegrationStudy, "preintegration-study",
                         "NEES of the left-invariant, right-invariant and "
                         "Forster preintegration against the continuous "
                         "simulator's truth: --sweep=noise|interval|all",
                         lieslam::app::RunPreintegrationStudyCommand);
