#include "bench/filter_benchmark.h"

#include <chrono>
#include <functional>
#include <stdexcept>

#include "lieslam/filter/se3_bias_filter.h"
#include "lieslam/filter/simulator.h"
#include "lieslam/filter/stereo_filter.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/solver/timing.h"

namespace lieslam::filter {
namespace {

// One pass of `filter` (Se3Filter or Se3BiasFilter) over the scenario;
// `update` applies the correction at correction index c.
template <class Filter, class Variances, class Update>
double TimePass(Filter filter, const Scenario& s, const Variances& variances,
                const Update& update) {
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 1; k < s.truth.size(); ++k) {
    filter.Predict(s.inputs[k - 1], s.dt, variances);
    if (k % s.correction_stride == 0) update(filter, k / s.correction_stride - 1);
  }
  const double seconds = SecondsSince(start);
  // Keep the pass observable.
  if (!(filter.covariance().trace() > 0)) throw std::logic_error("bench-filter");
  return seconds;
}

}  // namespace

std::vector<FilterTiming> TimeFilterPasses(int repeats) {
  if (repeats < 1) throw std::invalid_argument("bench-filter: --repeats >= 1");
  ScenarioOptions options;
  options.sigma_gyro_bias = 0.005;
  const Scenario s = Simulate(options);
  const Eigen::Matrix3d r = s.measurement_variance * Eigen::Matrix3d::Identity();
  const Matrix6 p0 = 0.01 * Matrix6::Identity();
  const auto position = [&](Se3Filter& f, size_t c) { f.UpdatePosition(s.positions[c], r); };
  const auto landmarks = [&](auto& f, size_t c) {
    f.UpdateLandmarks(s.landmarks.data(), s.landmark_measurements[c].data(),
                      static_cast<int>(s.landmarks.size()), r);
  };
  Vector9 bias_variances;
  bias_variances << s.input_variances, Eigen::Vector3d::Constant(s.bias_variance);
  const BiasedPose start{s.truth[0], Eigen::Vector3d::Zero()};
  struct Case {
    const char* name;
    std::function<double()> pass;
  };
  const std::vector<Case> cases = {
      {"LIEKF, position",
       [&] { return TimePass(Se3Filter(FilterKind::kLeftInvariant, s.truth[0], p0), s,
                             s.input_variances, position); }},
      {"MEKF-L, position",
       [&] { return TimePass(Se3Filter(FilterKind::kMultiplicative, s.truth[0], p0), s,
                             s.input_variances, position); }},
      {"RIEKF, 10 landmarks",
       [&] { return TimePass(Se3Filter(FilterKind::kRightInvariant, s.truth[0], p0), s,
                             s.input_variances, landmarks); }},
      {"MEKF-R, 10 landmarks",
       [&] { return TimePass(Se3Filter(FilterKind::kMultiplicative, s.truth[0], p0), s,
                             s.input_variances, landmarks); }},
      {"RIEKF on G1 (bias), 10 landmarks",
       [&] {
         return TimePass(Se3BiasFilter(FilterKind::kRightInvariant, start,
                                       0.01 * Matrix9::Identity()),
                         s, bias_variances, landmarks);
       }},
      {"MEKF with bias, 10 landmarks",
       [&] {
         return TimePass(Se3BiasFilter(FilterKind::kMultiplicative, start,
                                       0.01 * Matrix9::Identity()),
                         s, bias_variances, landmarks);
       }}};
  std::vector<FilterTiming> timings;
  for (const Case& c : cases) {
    std::vector<double> seconds;
    for (int run = 0; run < repeats; ++run) seconds.push_back(c.pass());
    timings.push_back({c.name, static_cast<int>(s.inputs.size()),
                       static_cast<int>(s.positions.size()), Median(seconds)});
  }
  return timings;
}

std::vector<FilterTiming> TimeStereoFilterPasses(const std::string& path,
                                                 int repeats) {
  if (repeats < 1) throw std::invalid_argument("bench-filter: --repeats >= 1");
  const gyro_velocity::Dataset data = gyro_velocity::ReadGyroVelocityLog(path);
  const gyro_velocity::Window window =
      gyro_velocity::ResolveWindow(data, gyro_velocity::ProblemOptions());
  std::vector<FilterTiming> timings;
  for (StereoFilter filter : kStereoFilters) {
    const StereoFilterOptions options = GaugeStart(data, window, filter);
    std::vector<double> seconds;
    int corrections = 0;
    for (int run = 0; run < repeats; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const StereoFilterRun pass = RunStereoFilter(data, options);
      seconds.push_back(SecondsSince(start));
      corrections = pass.corrections;
    }
    timings.push_back({std::string(StereoFilterLabel(filter)) + ", " +
                           std::to_string(data.measurements.size()) + " stereo",
                       static_cast<int>(data.inputs.size()), corrections,
                       Median(seconds)});
  }
  return timings;
}

}  // namespace lieslam::filter
