// lieslam bench-groups: the C++ loops of SE(3) Exp and Log over --elements
// random elements (bench/group_benchmark.h), the baseline of the Python
// package's vectorized calls (scripts/bench_python.py).
#include <gflags/gflags.h>

#include <cstdio>
#include <exception>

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
  try {
    const GroupLoopTiming timing =
        TimeSe3ExpLogLoops(FLAGS_elements, FLAGS_repeats, FLAGS_seed);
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
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return kExitUsage;
  }
  return kExitSuccess;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchGroups, "bench-groups",
                         "C++ loops of SE(3) Exp and Log over --elements "
                         "random elements (the Python package's baseline)",
                         lieslam::app::RunBenchGroupsCommand);
