#include "lieslam/gyro_velocity/initialization.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "lieslam/filter/stereo_filter.h"
#include "lieslam/models/gyro_velocity_process_model.h"
#include "lieslam/solver/timing.h"
#include "src/solver/held_block.h"

namespace lieslam::gyro_velocity {
namespace {

// State k is log pose window.first + k. "The problem holding the factors of
// states < end" is the SlamProblem of the poses window.first..first+end-1,
// rebuilt for each window solve with the gauge prior of its first pose
// (GaugePrior). When the first free state is not 0 the problem starts at the
// held pose before it, held with its prior removed (HoldAtCurrentValue);
// without ground truth GaugePrior still dead-reckons from the log's first
// pose to it, a cost linear in the run per window. Each window solve re-fits
// the landmarks it sees from its own measurements.
class GyroVelocityIncrementalProblem final : public IncrementalProblem {
 public:
  GyroVelocityIncrementalProblem(const Dataset& data,
                                 const InitializationOptions& options)
      : data_(data),
        options_(options.problem),
        solve_(options.solve),
        window_(ResolveWindow(data, options.problem)),
        times_(data.PoseTimes()),
        placed_(data.num_landmarks, false) {
    solve_.max_iterations = std::min(
        solve_.max_iterations, options.incremental.window_max_iterations);
    estimate_.states.resize(window_.last - window_.first + 1);
    estimate_.landmarks = options_.landmarks == LandmarkMode::kKnown
                              ? data.known_landmarks
                              : std::vector<Eigen::Vector3d>(
                                    data.num_landmarks, Eigen::Vector3d::Zero());
  }

  int num_states() const override {
    return static_cast<int>(estimate_.states.size());
  }
  double state_time(int k) const override { return times_[window_.first + k]; }

  void DeadReckon(int begin, int end) override {
    for (int k = begin; k < end; ++k) {
      if (k == 0) {
        estimate_.states[0] = GaugePrior(data_, window_).mean;
        continue;
      }
      const Input& input = data_.inputs[window_.first + k - 1];
      estimate_.states[k] = PropagateGyroVelocity(
          estimate_.states[k - 1], input.gyro, input.velocity, input.dt);
    }
  }

  void InitializeLandmarks(int begin, int end) override {
    if (options_.landmarks == LandmarkMode::kKnown) return;
    const Window states = {window_.first + begin, window_.first + end - 1};
    for (const StereoMeasurement& m : MeasurementsOf(data_, states)) {
      Eigen::Vector3d point_in_camera;
      if (placed_[m.landmark] ||
          !data_.camera.Triangulate(m.pixels, &point_in_camera)) {
        continue;
      }
      estimate_.landmarks[m.landmark] =
          (estimate_.states[m.pose - window_.first] *
           data_.camera.camera_in_vehicle)
              .Act(point_in_camera);
      placed_[m.landmark] = true;
    }
  }

  void SelectStates(int first, int end) override {
    first_free_ = first;
    end_ = end;
  }

  void SolveCurrent() override {
    // The problem starts at the held pose before the first free one, if any.
    const bool holds_a_pose = first_free_ > 0;
    const int problem_begin = holds_a_pose ? first_free_ - 1 : 0;
    ProblemOptions options = options_;
    options.window = {window_.first + problem_begin, window_.first + end_ - 1};
    Estimate initial;
    initial.states.assign(estimate_.states.begin() + problem_begin,
                         estimate_.states.begin() + end_);
    initial.landmarks = estimate_.landmarks;
    if (options.measurement == MeasurementModel::kStereo &&
        CountBehindCamera(data_, options, initial) > 0) {
      options.measurement = MeasurementModel::kRelative;
    }
    SlamProblem problem(data_, options, initial);
    if (holds_a_pose) HoldAtCurrentValue(problem.problem(), problem.pose(0));
    Solve(problem, solve_);
    const Estimate solved = problem.estimate();
    std::copy(solved.states.begin(), solved.states.end(),
              estimate_.states.begin() + problem_begin);
    estimate_.landmarks = solved.landmarks;
  }

  const Estimate& estimate() const { return estimate_; }

 private:
  const Dataset& data_;
  ProblemOptions options_;
  SolveOptions solve_;
  const Window window_;
  const std::vector<double> times_;
  std::vector<bool> placed_;
  Estimate estimate_;
  int first_free_ = 0;
  int end_ = 0;
};

}  // namespace

Estimate InitializeIncrementally(const Dataset& data,
                                 const InitializationOptions& options,
                                 int* windows) {
  GyroVelocityIncrementalProblem problem(data, options);
  const int count = lieslam::InitializeIncrementally(
      problem, options.incremental.window, options.incremental.window_lag);
  if (windows != nullptr) *windows = count;
  return problem.estimate();
}

std::vector<InitStrategy> StartsOf(InitStrategy strategy, const Dataset& data) {
  if (strategy != InitStrategy::kCompare) return {strategy};
  std::vector<InitStrategy> starts;
  for (InitStrategy s : kTruthFreeStrategies) {
    if (s == InitStrategy::kFilter && data.known_landmarks.empty()) continue;
    starts.push_back(s);
  }
  return starts;
}

Estimate StartInFrontOfCameras(const Dataset& data,
                               const InitializationOptions& options,
                               const Estimate& start, std::string* note) {
  const int behind = CountBehindCamera(data, options.problem, start);
  if (options.problem.measurement != MeasurementModel::kStereo || behind == 0) {
    return start;
  }
  ProblemOptions relative = options.problem;
  relative.measurement = MeasurementModel::kRelative;
  SlamProblem problem(data, relative, start);
  const SolveReport report = Solve(problem, options.solve);
  char line[256];
  std::snprintf(line, sizeof(line),
                "start: %d stereo measurements behind their camera at the "
                "start; starting from the relative-landmark solution (cost "
                "%.10g, %d iterations)",
                behind, report.final_cost, report.iterations);
  *note = line;
  return problem.estimate();
}

Estimate InitialEstimate(InitStrategy strategy, const Dataset& data,
                         const InitializationOptions& options, StartRun* run) {
  run->strategy = strategy;
  const auto start_time = std::chrono::steady_clock::now();
  switch (strategy) {
    case InitStrategy::kTruth: {
      if (!data.has_truth()) {
        throw std::invalid_argument(
            "--init=truth, but the log has no true_pose");
      }
      Estimate truth = TruthStart(data, options.problem);
      run->init_time = SecondsSince(start_time);
      return truth;
    }
    case InitStrategy::kDeadReckoning: {
      const Estimate start = StartInFrontOfCameras(
          data, options, DeadReckon(data, options.problem), &run->note);
      run->init_time = SecondsSince(start_time);
      return start;
    }
    case InitStrategy::kIncremental: {
      const Estimate start = StartInFrontOfCameras(
          data, options, InitializeIncrementally(data, options, &run->windows),
          &run->note);
      run->init_time = SecondsSince(start_time);
      return start;
    }
    case InitStrategy::kFilter: {
      const Window window = ResolveWindow(data, options.problem);
      filter::StereoFilterRun pass = filter::RunStereoFilter(
          data, filter::GaugeStart(data, window, filter::StereoFilter::kRiekfC));
      const Estimate start = StartInFrontOfCameras(
          data, options,
          StartFromPoses(data, options.problem, std::move(pass.estimates)),
          &run->note);
      run->init_time = SecondsSince(start_time);
      return start;
    }
    default:
      break;
  }
  throw std::invalid_argument(std::string("--init=") +
                              InitStrategyName(strategy) +
                              " is not a start of gyro_velocity logs");
}

Solution SolveFrom(InitStrategy strategy, const Dataset& data,
                   const InitializationOptions& options, StartRun* run) {
  const Estimate start = InitialEstimate(strategy, data, options, run);
  Solution solution =
      SolveFromStart(data, options.problem, options.solve, start);
  run->report = solution.report;
  if (data.has_truth()) {
    run->accuracy = EvaluateAgainstTruth(data, options.problem,
                                         solution.estimate.states, {});
  }
  return solution;
}

Comparison SolveFromStarts(const std::vector<InitStrategy>& strategies,
                           const Dataset& data,
                           const InitializationOptions& options,
                           bool with_truth) {
  Comparison comparison;
  comparison.starts = SolveFromEach<Solution>(
      strategies, [&](InitStrategy strategy, StartRun* run) {
        return SolveFrom(strategy, data, options, run);
      });
  if (with_truth) {
    StartRun truth_run;
    comparison.truth = SolveFrom(InitStrategy::kTruth, data, options, &truth_run);
  }
  return comparison;
}

}  // namespace lieslam::gyro_velocity
