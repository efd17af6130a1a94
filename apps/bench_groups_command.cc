// lieslam bench-groups: the C++ loops of SE(3) Exp and Log over --elements
// random elements (bench/group_benchmark.h), the baseline of the Python
// package's vectorized calls (scripts/bench_python.py).
#include <gflags/gflags.h>

#include <cstdio>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "bench/group_benchmark.h"

DEFINE_int32(elements, 1000000, "bench-groups: elements per loop");

namespace lieslam::app {
namespace {

int RunBenchGroupsCommand(int argc, char** /*argv*/) {
  if (argc != 1) {
    std::fprintf(stderr, "usage: lieslam bench-groups [--elements=N "
                         "--repeats=R --seed=S]\n");
    return kExitUsage;
  }
  const GroupLoopTiming timing = AsUsageErrors([] {
    return TimeSe3ExpLogLoops(FLAGS_elements, FLAGS_repeats, FLAGS_seed);
  });
  std::printf("SE3 exp loop: %d elements, median %.6f s over %d runs\n",
              FLAGS_elements, timing.exp_seconds, FLAGS_repeats);
  std::printf("SE3 log loop: %d elements, median %.6f s over %d runs\n",
              FLAGS_elements, timing.log_seconds, FLAGS_repeats);
  std::printf("SE3 exp loop, fresh output: %d elements, median %.6f s over "
              "%d runs\n",
              FLAGS_elements, timing.exp_fresh_seconds, FLAGS_repeats);
  std::printf("SE3 log loop, fresh output: %d elements, median %.6f s over "
              "%d runs\n",
              FLAGS_elements, timing.log_fresh_seconds, FLAGS_repeats);
  std::printf("checksum %.6g\n", timing.checksum);
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND_WITH_ERROR_PREFIX(
    kBenchGroups, "bench-groups",
    "C++ loops of SE(3) Exp and Log over --elements "
    "random elements (the Python package's baseline)",
    lieslam::app::RunBenchGroupsCommand, lieslam::app::ErrorPrefix::kNone);
