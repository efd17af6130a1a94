#include "bench/group_benchmark.h"

#include <chrono>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "lieslam/lie/se3.h"
#include "lieslam/solver/timing.h"

namespace lieslam {

GroupLoopTiming TimeSe3ExpLogLoops(int elements, int repeats,
                                   std::uint64_t seed) {
  if (elements < 1 || repeats < 1) {
    throw std::invalid_argument("bench-groups: --elements and --repeats must "
                                "be >= 1");
  }
  constexpr int kDof = SE3d::kDof;
  constexpr int kSize = SE3d::kNumParameters;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> tangents(static_cast<size_t>(elements) * kDof);
  for (double& x : tangents) x = uniform(random);
  std::vector<double> storage(static_cast<size_t>(elements) * kSize);
  std::vector<double> logs(tangents.size());
  const auto exp_loop = [&](double* out) {
    for (int i = 0; i < elements; ++i) {
      SE3d::Exp(Eigen::Map<const Eigen::Matrix<double, kDof, 1>>(
                    tangents.data() + kDof * i))
          .ToArray(out + kSize * i);
    }
  };
  const auto log_loop = [&](double* out) {
    for (int i = 0; i < elements; ++i) {
      Eigen::Map<Eigen::Matrix<double, kDof, 1>>(out + kDof * i) =
          SE3d::ViewType<ConstMap>(storage.data() + kSize * i).Log();
    }
  };
  // Seconds of loop(out).
  const auto timed = [](const auto& loop, double* out) {
    const auto start = std::chrono::steady_clock::now();
    loop(out);
    return SecondsSince(start);
  };
  std::vector<double> exp_times, log_times, exp_fresh_times, log_fresh_times;
  for (int run = 0; run < repeats; ++run) {
    exp_times.push_back(timed(exp_loop, storage.data()));
    log_times.push_back(timed(log_loop, logs.data()));
    // new double[] leaves the memory untouched: the loop faults it in.
    std::unique_ptr<double[]> fresh_storage(new double[storage.size()]);
    exp_fresh_times.push_back(timed(exp_loop, fresh_storage.get()));
    std::unique_ptr<double[]> fresh_logs(new double[logs.size()]);
    log_fresh_times.push_back(timed(log_loop, fresh_logs.get()));
  }
  GroupLoopTiming timing;
  timing.exp_seconds = Median(exp_times);
  timing.log_seconds = Median(log_times);
  timing.exp_fresh_seconds = Median(exp_fresh_times);
  timing.log_fresh_seconds = Median(log_fresh_times);
  for (double x : logs) timing.checksum += x;
  return timing;
}

}  // namespace lieslam
