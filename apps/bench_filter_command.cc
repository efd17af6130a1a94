// lieslam bench-filter: one pass of each SE(3) filter over the Section 4.1.5.1
// scenario, median over --repeats (bench/filter_benchmark.h).
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/filter_benchmark.h"

namespace lieslam::app {
namespace {

int RunBenchFilterCommand(int argc, char** /*argv*/) {
  if (argc != 1) {
    std::fprintf(stderr, "usage: lieslam bench-filter [--repeats=R]\n");
    return kExitUsage;
  }
  try {
    for (const filter::FilterTiming& t : filter::TimeFilterPasses(FLAGS_repeats)) {
      std::printf("%-34s %d predictions, %d corrections: median %.3f ms over "
                  "%d runs\n",
                  t.filter.c_str(), t.predictions, t.corrections,
                  1e3 * t.median_seconds, FLAGS_repeats);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchFilter, "bench-filter",
                         "one pass of each SE(3) filter over the thesis's "
                         "Section 4.1.5.1 scenario (--repeats)",
                         lieslam::app::RunBenchFilterCommand);
