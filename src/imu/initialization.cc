#include "lieslam/imu/initialization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "lieslam/filter/imu_slam_filter.h"
#include "lieslam/solver/timing.h"
#include "src/solver/held_block.h"

namespace lieslam::imu {
namespace {

// The IMU batch problem as an IncrementalProblem. "The problem holding the
// factors of states < end" is the dataset cut after state end - 1 (inputs
// 0..end-2, the measurements of states < end; measurements are sorted by
// state), rebuilt with BuildProblem for each window solve: the cut keeps the
// factors exactly as the whole-problem solve builds them. When the first free
// state is not 0 the cut also starts late, at the held state before it, which
// becomes the cut's state 0, held (HoldAtCurrentValue). Each window solve re-fits
// the landmarks it sees from its own measurements only (a lagged window keeps
// no summary of the older ones): the start of a window, not an estimate.
class ImuIncrementalProblem final : public IncrementalProblem {
 public:
  ImuIncrementalProblem(const Dataset& data,
                        const InitializationOptions& options)
      : data_(data), options_(options), landmark_set_(data.num_landmarks) {
    options_.solve.record_iterations = false;
    options_.solve.max_iterations =
        std::min(options.solve.max_iterations,
                 options.incremental.window_max_iterations);
    estimate_.states.resize(data.num_states());
    estimate_.landmarks.assign(data.num_landmarks, Eigen::Vector3d::Zero());
    times_.resize(data.num_states());
    times_[0] = data.start_time;
    for (int k = 1; k < data.num_states(); ++k) {
      times_[k] = times_[k - 1] + data.inputs[k - 1].dt;
    }
  }

  int num_states() const override { return data_.num_states(); }
  double state_time(int k) const override { return times_[k]; }

  void DeadReckon(int begin, int end) override {
    for (int k = begin; k < end; ++k) {
      estimate_.states[k] =
          k == 0 ? data_.prior.mean
                 : ExtendedPoseBiasd(Propagate(estimate_.states[k - 1],
                                               data_.inputs[k - 1],
                                               data_.gravity));
    }
  }

  void InitializeLandmarks(int begin, int end) override {
    for (auto m = MeasurementsBefore(begin); m != MeasurementsBefore(end);
         ++m) {
      if (landmark_set_[m->landmark]) continue;
      landmark_set_[m->landmark] = true;
      estimate_.landmarks[m->landmark] =
          LandmarkFromMeasurement(estimate_.states[m->state], *m);
    }
  }

  void SelectStates(int first, int end) override {
    first_free_ = first;
    end_ = end;
  }

  void SolveCurrent() override {
    // The cut starts at the held state before the first free one, if any.
    const bool holds_a_state = first_free_ > 0;
    const int cut_begin = holds_a_state ? first_free_ - 1 : 0;
    Dataset cut;
    cut.gravity = data_.gravity;
    cut.noise = data_.noise;
    cut.prior = data_.prior;
    cut.num_landmarks = data_.num_landmarks;
    cut.start_time = times_[cut_begin];
    cut.inputs.assign(data_.inputs.begin() + cut_begin,
                      data_.inputs.begin() + (end_ - 1));
    cut.measurements.assign(MeasurementsBefore(cut_begin),
                            MeasurementsBefore(end_));
    for (LandmarkMeasurement& m : cut.measurements) m.state -= cut_begin;
    Estimate initial;
    initial.states.assign(estimate_.states.begin() + cut_begin,
                          estimate_.states.begin() + end_);
    initial.landmarks = estimate_.landmarks;
    const std::unique_ptr<SlamProblem> problem =
        BuildProblem(options_.approach, options_.mode, cut, initial);
    if (holds_a_state) HoldAtCurrentValue(problem->problem(), problem->state(0));
    const Solution solution = Solve(*problem, options_.solve, cut);
    std::copy(solution.estimate.states.begin(), solution.estimate.states.end(),
              estimate_.states.begin() + cut_begin);
    estimate_.landmarks = solution.estimate.landmarks;
  }

  const Estimate& estimate() const { return estimate_; }

 private:
  std::vector<LandmarkMeasurement>::const_iterator MeasurementsBefore(
      int state) const {
    return std::partition_point(
        data_.measurements.begin(), data_.measurements.end(),
        [state](const LandmarkMeasurement& m) { return m.state < state; });
  }

  const Dataset& data_;
  InitializationOptions options_;
  std::vector<bool> landmark_set_;
  std::vector<double> times_;
  Estimate estimate_;
  int first_free_ = 0;
  int end_ = 0;
};

}  // namespace

Estimate InitializeIncrementallyImu(const Dataset& data,
                                    const InitializationOptions& options,
                                    int* windows) {
  ImuIncrementalProblem problem(data, options);
  const int count = InitializeIncrementally(
      problem, options.incremental.window, options.incremental.window_lag);
  if (windows != nullptr) *windows = count;
  return problem.estimate();
}

Estimate InitialEstimate(InitStrategy strategy, const Dataset& data,
                         const InitializationOptions& options, int* windows) {
  switch (strategy) {
    case InitStrategy::kDeadReckoning:
      return Initialize(data);
    case InitStrategy::kIncremental:
      return InitializeIncrementallyImu(data, options, windows);
    case InitStrategy::kFilter:
      return filter::RunImuSlamFilter(data);
    case InitStrategy::kTruth: {
      if (!data.has_truth()) {
        throw std::invalid_argument(
            "--init=truth: the data has no ground truth");
      }
      Estimate truth;
      truth.states = data.true_states;
      truth.landmarks = data.true_landmarks;
      return truth;
    }
    default:
      break;
  }
  throw std::invalid_argument(std::string("--init=") +
                              InitStrategyName(strategy) +
                              " is not a start of IMU problems");
}

Solution SolveFrom(InitStrategy strategy, const Dataset& data,
                   const InitializationOptions& options, StartRun* run) {
  run->strategy = strategy;
  const auto start = std::chrono::steady_clock::now();
  const Estimate initial =
      InitialEstimate(strategy, data, options, &run->windows);
  run->init_time = SecondsSince(start);
  const std::unique_ptr<SlamProblem> problem =
      BuildProblem(options.approach, options.mode, data, initial);
  Solution solution = Solve(*problem, options.solve, data);
  run->report = solution.report;
  run->accuracy = solution.accuracy;
  return solution;
}

Comparison CompareInitializations(const Dataset& data,
                                  const InitializationOptions& options) {
  Comparison comparison;
  comparison.starts = SolveFromEach<Solution>(
      {std::begin(kTruthFreeStrategies), std::end(kTruthFreeStrategies)},
      [&](InitStrategy strategy, StartRun* run) {
        return SolveFrom(strategy, data, options, run);
      });
  if (data.has_truth()) {
    comparison.truth.emplace();
    SolveFrom(InitStrategy::kTruth, data, options, &*comparison.truth);
  }
  return comparison;
}

}  // namespace lieslam::imu
