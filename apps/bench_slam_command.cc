// lieslam bench-slam: solve time of one approach on the scenario, median of
// --repeats runs, with Ceres's breakdown (evaluation vs linear solve) and the
// process CPU time (bench/slam_benchmark.h). Each run builds the problem
// from the same initial estimate; iteration recording is off, so only
// Ceres's own work is timed. --scaling runs the scenario at 1x, 10x and 100x
// --duration (the default 10 s: 1e3, 1e4 and 1e5 states) and prints one
// table row per length, the lengths solved in turn within each repeat.
#include <gflags/gflags.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/gyro_velocity_slam.h"
#include "apps/imu_scenario.h"
#include "bench/slam_benchmark.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/imu/simulator.h"
#include "lieslam/models/simulation_length.h"

DEFINE_bool(scaling, false,
            "bench-slam: run the scenario at 1x, 10x and 100x --duration and "
            "print the iteration times, split per state, and a stand-alone "
            "factorization of each final system");

namespace lieslam::app {
namespace {

// --init (dead_reckoning by default); compare is not one start.
InitStrategy BenchInitStrategy() {
  const InitStrategy start = InitStrategyFromFlag(
      InitStrategy::kDeadReckoning, imu::kImuStarts);
  if (start == InitStrategy::kCompare) {
    throw std::invalid_argument(
        "--init=compare solves from several starts; bench-slam times one: "
        "dead_reckoning, incremental, filter or truth");
  }
  return start;
}

void PrintOne(const imu::Dataset& data) {
  ImuBenchCase bench(data, InitializationOptionsFromFlags(),
                     BenchInitStrategy());
  for (int i = 0; i < FLAGS_repeats; ++i) bench.Solve();
  const SlamBenchResult r = bench.Result();
  std::printf("bench-slam: approach %d, jacobians %s, solver %s, %d states, "
              "%d landmarks, %zu measurements, %d iterations, cost %.12g\n",
              FLAGS_approach, FLAGS_jacobians.c_str(), FLAGS_solver.c_str(),
              data.num_states(), data.num_landmarks, data.measurements.size(),
              r.last.iterations, r.last.final_cost);
  std::printf("init %s %.4f s; median of %d: solve %.4f s (evaluation %.4f s, "
              "linear solver %.4f s, other %.4f s), CPU %.4f s; min %.4f s, "
              "max %.4f s\n",
              InitStrategyName(BenchInitStrategy()), r.init, FLAGS_repeats,
              r.wall, r.evaluation, r.linear, r.wall - r.evaluation - r.linear,
              r.cpu, r.min_wall, r.max_wall);
}

// A per-state figure of the stand-alone factorization, or "-" without one.
std::string FactorizationFigure(const SlamBenchResult& r, double value,
                                const char* format) {
  if (!r.factorized) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// One row per trajectory length (bench/slam_benchmark.h; the first
// iteration also runs the symbolic analysis, so the steady-state cost is the
// median of the later ones, split into Ceres's step solve and the rest, with
// a stand-alone CHOLMOD factorization of the final system timed after all
// solves). The last lines compare the longest and shortest runs per state.
void PrintScaling() {
  imu::SimulationOptions scenario = ScenarioFromFlags();
  const double base_duration = scenario.duration;
  constexpr double kLengthFactors[] = {1.0, 10.0, 100.0};
  SimulatedSteps(base_duration * kLengthFactors[2], scenario.imu_rate,
                 "--scaling (100 x --duration)");
  const InitStrategy start = BenchInitStrategy();
  std::printf("bench-slam --scaling: approach %d, jacobians %s, solver %s, "
              "init %s, median of %d\n",
              FLAGS_approach, FLAGS_jacobians.c_str(), FLAGS_solver.c_str(),
              InitStrategyName(start), FLAGS_repeats);
  std::printf("| states | landmarks | measurements | init s | iterations | "
              "converged | solve s | CPU s | first iteration ms | later "
              "iterations ms | later: step solve us/state | later: rest "
              "us/state | factor nnz/state | factor kflop/state | factorize "
              "us/state | final cost |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
              "\n");
  std::vector<imu::Dataset> datasets;
  for (double factor : kLengthFactors) {
    scenario.duration = base_duration * factor;
    datasets.push_back(imu::Simulate(scenario));
  }
  const imu::InitializationOptions options = InitializationOptionsFromFlags();
  std::vector<ImuBenchCase> cases;
  cases.reserve(datasets.size());
  for (const imu::Dataset& data : datasets) cases.emplace_back(data, options, start);
  for (int i = 0; i < FLAGS_repeats; ++i) {
    for (ImuBenchCase& bench : cases) bench.Solve();
  }
  for (ImuBenchCase& bench : cases) bench.TimeFactorization(FLAGS_repeats);

  std::vector<ScalingPerState> per_state;
  for (const ImuBenchCase& bench : cases) {
    const imu::Dataset& data = bench.data();
    const SlamBenchResult r = bench.Result();
    const double states = data.num_states();
    const NormalEquationsTiming& f = r.factorization;
    std::printf(
        "| %d | %d | %zu | %.3f | %d | %s | %.3f | %.3f | %.2f | %.2f | %.2f | "
        "%.2f | %s | %s | %s | %.10g |\n",
        data.num_states(), data.num_landmarks, data.measurements.size(),
        r.init, r.last.iterations, r.last.converged ? "yes" : "no", r.wall,
        r.cpu, 1e3 * r.first_iteration, 1e3 * r.later_iteration,
        1e6 * r.later_step_solve / states, 1e6 * r.later_rest / states,
        FactorizationFigure(r, f.nonzeros_in_factor / states, "%.0f").c_str(),
        FactorizationFigure(r, 1e-3 * f.flops / states, "%.1f").c_str(),
        FactorizationFigure(r, 1e6 * f.factorize_seconds / states, "%.2f")
            .c_str(),
        r.last.final_cost);
    per_state.push_back(PerState(data, r));
  }
  const ScalingPerState& shortest = per_state.front();
  const ScalingPerState& longest = per_state.back();
  if (shortest.later_iteration > 0.0) {
    std::printf("later iteration per state:");
    for (const ScalingPerState& p : per_state) {
      std::printf(" %.2f us (%d states)", 1e6 * p.later_iteration, p.states);
    }
    std::printf("; %.3g x the time for %.3g x the states\n",
                longest.later_iteration * longest.states /
                    (shortest.later_iteration * shortest.states),
                static_cast<double>(longest.states) / shortest.states);
  }
  std::printf("per state, %d against %d states: later iteration %s (step "
              "solve %s, rest %s), stand-alone factorization %s the time for "
              "%s the flops\n",
              longest.states, shortest.states,
              TimesAsMuch(longest.later_iteration, shortest.later_iteration)
                  .c_str(),
              TimesAsMuch(longest.step_solve, shortest.step_solve).c_str(),
              TimesAsMuch(longest.rest, shortest.rest).c_str(),
              TimesAsMuch(longest.factorize, shortest.factorize).c_str(),
              TimesAsMuch(longest.flops, shortest.flops).c_str());
}

// Median of --repeats timed solves of a gyro-velocity log from dead
// reckoning.
int BenchGyroVelocityLog(const gyro_velocity::Dataset& data) {
  RejectGivenFlags({"init", "window_length", "window_lag"},
                   "is for IMU data: bench-slam times gyro_velocity logs from "
                   "dead reckoning");
  const gyro_velocity::InitializationOptions options =
      GyroVelocityOptionsFromFlags();
  const GyroVelocityBenchResult r =
      BenchGyroVelocity(data, options, FLAGS_repeats);
  if (!r.start_note.empty()) std::printf("%s\n", r.start_note.c_str());
  std::printf("bench-slam: gyro_velocity, landmarks %s, measurement %s, "
              "perturbation %s, error %s, solver %s, %zu poses, %d "
              "iterations, cost %.12g (%s)\n",
              FLAGS_landmarks.c_str(), FLAGS_measurement.c_str(),
              PerturbationName(options.problem.perturbation),
              InvariantErrorName(options.problem.error), FLAGS_solver.c_str(),
              r.last.estimate.states.size(), r.last.report.iterations,
              r.last.report.final_cost, r.last.report.termination.c_str());
  std::printf("median of %d: total %.4f s (start + build + solve; min %.4f s, "
              "max %.4f s), of which the final solve %.4f s\n",
              FLAGS_repeats, r.total, r.min_total, r.max_total, r.solve);
  return 0;
}

int RunBenchSlamCommand(int /*argc*/, char** /*argv*/) {
  KeepSolverBuffersMapped();
  if (FLAGS_repeats < 1) throw std::invalid_argument("--repeats must be >= 1");
  if (IsGyroVelocityLog()) {
    return BenchGyroVelocityLog(
        gyro_velocity::ReadGyroVelocityLog(FLAGS_data));
  }
  RejectUnusedCommonFlags();
  RejectGivenFlags({"keyframes", "preintegration"},
                   "is for slam, compare, montecarlo and bench-keyframes");
  InitializationOptionsFromFlags();
  BenchInitStrategy();
  if (FLAGS_scaling) {
    if (!FLAGS_data.empty()) {
      throw std::invalid_argument("--scaling simulates its data; no --data");
    }
    PrintScaling();
  } else {
    PrintOne(LoadOrSimulate());
  }
  return 0;
}

}  // namespace
}  // namespace lieslam::app

LIESLAM_REGISTER_COMMAND(kBenchSlam, "bench-slam",
                         "time one approach on the scenario (median of "
                         "--repeats), with Ceres's time breakdown; --scaling "
                         "at 1e3, 1e4, 1e5 states",
                         lieslam::app::RunBenchSlamCommand);
