// The filter benchmark behind `lieslam bench-filter`: one pass of each
// filter over the Section 4.1.5.1 scenario (31.4 s: 3140 predictions, 314
// corrections of the position or of 10 landmarks), the filter's own work only
// (no error bookkeeping), median over repeats; and the stereo filters over a
// gyro_velocity log (`--data`).
#ifndef LIESLAM_BENCH_FILTER_BENCHMARK_H_
#define LIESLAM_BENCH_FILTER_BENCHMARK_H_

#include <string>
#include <vector>

namespace lieslam::filter {

struct FilterTiming {
  std::string filter;
  int predictions = 0;
  int corrections = 0;
  double median_seconds = 0.0;
};

std::vector<FilterTiming> TimeFilterPasses(int repeats);

// One pass of each Section 4.2 filter (RunStereoFilter, the pass `lieslam
// filter` makes, with its per-pose estimates and sigmas) over the whole of
// the gyro_velocity log at `path`, from its gauge; the RL filters' R comes
// from the log's truth, estimated before the clock starts.
std::vector<FilterTiming> TimeStereoFilterPasses(const std::string& path,
                                                 int repeats);

}  // namespace lieslam::filter

#endif  // LIESLAM_BENCH_FILTER_BENCHMARK_H_
