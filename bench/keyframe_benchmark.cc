#include "bench/keyframe_benchmark.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/solver/timing.h"

namespace lieslam {
namespace {

constexpr PreintegratedError kErrors[] = {PreintegratedError::kLeftInvariant,
                                          PreintegratedError::kRightInvariant,
                                          PreintegratedError::kForster};
constexpr int kNumRows = 4;

void Accumulate(const Accuracy& a, double weight, Accuracy* sum) {
  sum->attitude_rmse_deg += weight * a.attitude_rmse_deg;
  sum->attitude_max_deg += weight * a.attitude_max_deg;
  sum->velocity_rmse += weight * a.velocity_rmse;
  sum->position_rmse += weight * a.position_rmse;
  sum->position_max += weight * a.position_max;
  sum->gyro_bias_rmse += weight * a.gyro_bias_rmse;
  sum->accel_bias_rmse += weight * a.accel_bias_rmse;
  sum->landmark_rmse += weight * a.landmark_rmse;
}

// Row r's solve of `data`: its accuracy at the keyframes, report and
// wall time.
struct RowRun {
  Accuracy accuracy;
  SolveReport report;
  int states = 0;
  double seconds = 0.0;
};

RowRun SolveRow(int row, const imu::Dataset& data,
                const KeyframeBenchOptions& options) {
  imu::KeyframeOptions keyframes;
  keyframes.approach = options.approach;
  keyframes.schedule = options.schedule;
  const std::vector<int> states = imu::SelectKeyframes(data, options.schedule);
  RowRun run;
  const auto start = std::chrono::steady_clock::now();
  if (row == 0) {
    const imu::Solution s = imu::RunApproach(
        options.approach, JacobianMode::kExact, data, options.solve);
    run.seconds = SecondsSince(start);
    run.report = s.report;
    run.states = data.num_states();
    run.accuracy = imu::EvaluateEstimate(imu::EstimateAt(s.estimate, states),
                                         imu::TruthAt(data, states));
    return run;
  }
  keyframes.error = kErrors[row - 1];
  const imu::KeyframeSolution s =
      imu::SolveKeyframes(data, keyframes, options.solve);
  run.seconds = SecondsSince(start);
  run.report = s.solution.report;
  run.states = static_cast<int>(s.keyframes.size());
  run.accuracy = s.solution.accuracy;
  return run;
}

}  // namespace

std::vector<FormulationResult> RunKeyframeBench(
    const std::function<imu::Dataset(int)>& make,
    const KeyframeBenchOptions& options) {
  if (options.repeats < 1 || options.trials < 1) {
    throw std::invalid_argument("bench-keyframes: --repeats and --trials must be >= 1");
  }
  std::vector<FormulationResult> rows(kNumRows);
  rows[0].name = "per-sample";
  for (int r = 1; r < kNumRows; ++r) rows[r].name = PreintegratedErrorName(kErrors[r - 1]);
  std::vector<std::vector<double>> seconds(kNumRows);
  for (int trial = 0; trial < options.trials; ++trial) {
    const imu::Dataset data = make(trial);
    if (!data.has_truth()) {
      throw std::invalid_argument("bench-keyframes: the log has no ground truth");
    }
    // The first trial is timed: the repeats interleave the rows, so that a
    // change of the machine's speed reaches every row alike.
    const int repeats = trial == 0 ? options.repeats : 1;
    for (int repeat = 0; repeat < repeats; ++repeat) {
      for (int r = 0; r < kNumRows; ++r) {
        const RowRun run = SolveRow(r, data, options);
        if (trial == 0) seconds[r].push_back(run.seconds);
        if (repeat > 0) continue;
        FormulationResult& row = rows[r];
        Accumulate(run.accuracy, 1.0 / options.trials, &row.mean_accuracy);
        if (run.report.converged) ++row.converged_trials;
        if (trial == 0) {
          row.states = run.states;
          row.iterations = run.report.iterations;
          row.final_cost = run.report.final_cost;
        }
      }
    }
  }
  for (int r = 0; r < kNumRows; ++r) {
    rows[r].median_seconds = Median(seconds[r]);
    rows[r].min_seconds = *std::min_element(seconds[r].begin(), seconds[r].end());
    rows[r].max_seconds = *std::max_element(seconds[r].begin(), seconds[r].end());
  }
  return rows;
}

KeyframeScaleResult RunKeyframeScale(const imu::Dataset& data,
                                     const imu::KeyframeOptions& keyframes,
                                     const SolveOptions& solve, int repeats) {
  if (repeats < 1) throw std::invalid_argument("bench-keyframes: --repeats must be >= 1");
  KeyframeScaleResult result;
  result.samples = static_cast<int>(data.inputs.size());
  result.measurements = static_cast<int>(data.measurements.size());
  std::vector<double> preintegration, build, start_times, solve_times, total;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    const imu::KeyframeSolution s = imu::SolveKeyframes(data, keyframes, solve);
    total.push_back(SecondsSince(start));
    preintegration.push_back(s.preintegration_time);
    build.push_back(s.build_time);
    start_times.push_back(s.init_time);
    solve_times.push_back(total.back() - s.build_time - s.init_time);
    result.keyframes = static_cast<int>(s.keyframes.size());
    result.iterations = s.solution.report.iterations;
    result.accuracy = s.solution.accuracy;
  }
  result.preintegration = Median(preintegration);
  result.build = Median(build);
  result.start = Median(start_times);
  result.solve = Median(solve_times);
  result.total = Median(total);
  return result;
}

}  // namespace lieslam
