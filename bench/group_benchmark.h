// The C++ side of the Python package's overhead benchmark
// (scripts/bench_python.py, `lieslam bench-groups`): Exp of N random SE(3)
// tangent vectors into an N x 7 storage array, and Log of those N elements
// into an N x 6 array, the loops the vectorized Python calls SE3.exp_many
// and SE3.log_many run. Into arrays written before (the `out=` calls), and
// into fresh uninitialized ones, which the loop first touches (the calls
// without `out`, whose new numpy arrays fault their pages in).
#ifndef LIESLAM_BENCH_GROUP_BENCHMARK_H_
#define LIESLAM_BENCH_GROUP_BENCHMARK_H_

#include <cstdint>

namespace lieslam {

struct GroupLoopTiming {
  // Medians over the repeats of the whole loop (s).
  double exp_seconds = 0.0;
  double log_seconds = 0.0;
  double exp_fresh_seconds = 0.0;
  double log_fresh_seconds = 0.0;
  double checksum = 0.0;     // sum of the logs: keeps the loops observable
};

// Tangent vectors with components uniform in [-1, 1] (rotation angles up to
// sqrt(3) rad), drawn from `seed`; `repeats` timed runs of each loop.
GroupLoopTiming TimeSe3ExpLogLoops(int elements, int repeats,
                                   std::uint64_t seed);

}  // namespace lieslam

#endif  // LIESLAM_BENCH_GROUP_BENCHMARK_H_
