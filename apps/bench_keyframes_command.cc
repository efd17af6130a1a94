// lieslam bench-keyframes: the keyframe solves against the per-sample batch
// on the same simulated logs (bench/keyframe_benchmark.h): for each
// formulation the median whole-solve time of --repeats on the first trial,
// the ratio to the per-sample solve measured in the same run, and the mean
// RMSE at the keyframe states over --trials logs (seeds derived per trial).
// --scale: one long run (default 600 s at 1 kHz, keyframes dt:0.1): the time
// to preintegrate every sample, build and solve.
#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/imu_scenario.h"
#include "apps/keyframe_slam.h"
#include "bench/keyframe_benchmark.h"
#include "lieslam/imu/simulator.h"

DEFINE_bool(scale, false,
            "bench-keyframes: one long run (--duration 600, --imu_rate 1000 "
            "unless given) solved on keyframes (dt:0.1 unless given)");

DECLARE_double(duration);
DECLARE_string(simulator);
DECLARE_double(imu_rate);

namespace lieslam::app {
namespace {

// "0.879", or "-" against a zero per-sample error (noise-free data).
std::string Ratio(double value, double base) {
  if (!(base > 0.0)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%5.3f", value / base);
  return text;
}

void PrintAccuracyRow(const FormulationResult& row, const FormulationResult& base) {
  const Accuracy& a = row.mean_accuracy;
  const Accuracy& b = base.mean_accuracy;
  std::printf("%-10s %7d %9.4f %9.4f %9.4f %9.4f %9.4f  %5s %5s %5s %5s %5s\n",
              row.name.c_str(), row.states, a.attitude_rmse_deg,
              1e3 * a.velocity_rmse, 1e3 * a.position_rmse,
              1e3 * a.gyro_bias_rmse, 1e3 * a.accel_bias_rmse,
              Ratio(a.attitude_rmse_deg, b.attitude_rmse_deg).c_str(),
              Ratio(a.velocity_rmse, b.velocity_rmse).c_str(),
              Ratio(a.position_rmse, b.position_rmse).c_str(),
              Ratio(a.gyro_bias_rmse, b.gyro_bias_rmse).c_str(),
              Ratio(a.accel_bias_rmse, b.accel_bias_rmse).c_str());
}

// The scenario of trial `trial`: the simulator's seed mixed with the trial
// number, so that every trial has its own data and a shard of trials
// needs no others.
imu::Dataset TrialData(int trial) {
  const std::uint64_t seed = FLAGS_seed + 1000003ULL * static_cast<std::uint64_t>(trial);
  if (SimulatorFromFlag() == ImuSimulator::kContinuous) {
    imu::ContinuousSimulationOptions options = ContinuousScenarioFromFlags();
    options.seed = seed;
    return imu::SimulateContinuous(options);
  }
  imu::SimulationOptions options = ScenarioFromFlags();
  options.seed = seed;
  return imu::Simulate(options);
}

// The long run starts incrementally by default (windows of --window_length,
// lag 1): ten minutes of dead reckoning are no start.
int RunScale(imu::InitializationOptions options) {
  if (!FlagGiven("duration")) FLAGS_duration = 600.0;
  if (!FlagGiven("imu_rate")) FLAGS_imu_rate = 1000.0;
  if (!FlagGiven("window_lag")) options.incremental.window_lag = 1;
  const InitStrategy init =
      InitStrategyFromFlag(InitStrategy::kIncremental, imu::kImuStarts);
  std::optional<imu::KeyframeOptions> keyframes =
      KeyframeOptionsFromFlags(options, init);
  if (!keyframes) {
    keyframes = imu::KeyframeOptions{};
    keyframes->approach = options.approach;
    keyframes->schedule = imu::ParseKeyframeSchedule("dt:0.1");
    keyframes->start = init;
    keyframes->incremental = options.incremental;
  }
  const imu::Dataset data = TrialData(0);
  const KeyframeScaleResult r =
      RunKeyframeScale(data, *keyframes, options.solve, FLAGS_repeats);
  std::printf("bench-keyframes --scale: %d samples (%.0f s at %.0f Hz), %d "
              "keyframes (%s), %d landmark measurements, preintegration %s\n",
              r.samples, FLAGS_duration, FLAGS_imu_rate, r.keyframes,
              imu::KeyframeScheduleName(keyframes->schedule).c_str(),
              r.measurements,
              PreintegratedErrorName(keyframes->error.value_or(
                  imu::ApproachPreintegratedError(options.approach))));
  std::printf("median of %d: preintegrating every sample %.4f s, building "
              "%.4f s (preintegration included), start (%s) %.4f s, solving "
              "%.4f s (%d iterations), total %.4f s\n",
              FLAGS_repeats, r.preintegration, r.build,
              InitStrategyName(keyframes->start), r.start, r.solve,
              r.iterations, r.total);
  std::printf("RMSE at the keyframes: attitude %.4g deg, velocity %.4g m/s, "
              "position %.4g m\n",
              r.accuracy.attitude_rmse_deg, r.accuracy.velocity_rmse,
              r.accuracy.position_rmse);
  return kExitSuccess;
}

int RunBenchKeyframes() {
  RejectUnusedCommonFlags();
  if (FlagGiven("data")) {
    throw std::invalid_argument(
        "bench-keyframes simulates its logs (--simulator, the scenario "
        "flags, --seed, --trials); time a log with slam --keyframes");
  }
  if (FLAGS_jacobians != "exact") {
    throw std::invalid_argument("bench-keyframes compares exact Jacobians only");
  }
  const imu::InitializationOptions options = InitializationOptionsFromFlags();
  if (FLAGS_scale) return RunScale(options);
  KeyframeBenchOptions bench;
  bench.approach = options.approach;
  bench.solve = options.solve;
  bench.repeats = FLAGS_repeats;
  bench.trials = FLAGS_trials;
  const std::optional<imu::KeyframeOptions> keyframes =
      KeyframeOptionsFromFlags(options);
  if (FlagGiven("preintegration")) {
    throw std::invalid_argument(
        "bench-keyframes runs every preintegrated error; --preintegration "
        "is for slam");
  }
  bench.schedule = keyframes ? keyframes->schedule
                             : imu::ParseKeyframeSchedule("every:10");
  const std::vector<FormulationResult> rows = RunKeyframeBench(TrialData, bench);
  std::printf("bench-keyframes: approach %d, simulator %s, keyframes %s, "
              "solver %s, %d trials, timing on trial 0 (median of %d, "
              "interleaved)\n",
              bench.approach, FLAGS_simulator.c_str(),
              imu::KeyframeScheduleName(bench.schedule).c_str(),
              FLAGS_solver.c_str(), bench.trials, bench.repeats);
  std::printf("%-10s %7s %10s %10s %10s %12s %8s %8s %8s %9s\n", "solve",
              "states", "median[s]", "min[s]", "max[s]", "per-sample/x",
              "iters", "converged", "", "cost");
  for (const FormulationResult& row : rows) {
    std::printf("%-10s %7d %10.4f %10.4f %10.4f %12.2f %8d %5d/%-5d %14.8g\n",
                row.name.c_str(), row.states, row.median_seconds,
                row.min_seconds, row.max_seconds,
                rows[0].median_seconds / row.median_seconds, row.iterations,
                row.converged_trials, bench.trials, row.final_cost);
  }
  std::printf("mean RMSE at the keyframe states over %d trials (attitude "
              "deg; velocity mm/s, position mm, gyro bias mrad/s, accel "
              "bias mm/s^2) and the ratio to per-sample:\n",
              bench.trials);
  std::printf("%-10s %7s %9s %9s %9s %9s %9s  %5s %5s %5s %5s %5s\n",
              "solve", "states", "att", "vel", "pos", "bg", "ba", "att",
              "vel", "pos", "bg", "ba");
  for (const FormulationResult& row : rows) PrintAccuracyRow(row, rows[0]);
  return kExitSuccess;
}

// Every std::invalid_argument of the run is a bad command line: the logs
// are simulated from the flags.
int RunBenchKeyframesCommand(int /*argc*/, char** /*argv*/) {
  return AsUsageErrors(RunBenchKeyframes);
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchKeyframes, "bench-keyframes",
                         "keyframe solves (left, right, Forster) against the "
                         "per-sample batch: time and accuracy on the same "
                         "logs; --scale for a long run",
                         lieslam::app::RunBenchKeyframesCommand);
