// lieslam bench-filter: one pass of each SE(3) filter over the Section 4.1.5.1
// scenario, median over --repeats (bench/filter_benchmark.h); with
// --data=LOG (a gyro_velocity log) the four Section 4.2 stereo filters over
// it too, in the same run.
#include <gflags/gflags.h>

#include <cstdio>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/filter_benchmark.h"

namespace lieslam::app {
namespace {

int RunBenchFilterCommand(int argc, char** /*argv*/) {
  if (argc != 1) {
    std::fprintf(stderr, "usage: lieslam bench-filter [--repeats=R] [--data=LOG]\n");
    return kExitUsage;
  }
  std::vector<filter::FilterTiming> timings = filter::TimeFilterPasses(FLAGS_repeats);
  if (!FLAGS_data.empty()) {
    for (const filter::FilterTiming& t :
         filter::TimeStereoFilterPasses(FLAGS_data, FLAGS_repeats)) {
      timings.push_back(t);
    }
  }
  for (const filter::FilterTiming& t : timings) {
    std::printf("%-34s %d predictions, %d corrections: median %.3f ms over "
                "%d runs\n",
                t.filter.c_str(), t.predictions, t.corrections,
                1e3 * t.median_seconds, FLAGS_repeats);
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchFilter, "bench-filter",
    "one pass of each SE(3) filter over the thesis's "
    "Section 4.1.5.1 scenario (--repeats)",
    lieslam::app::RunBenchFilterCommand, lieslam::app::ErrorPrefix::kNone);
