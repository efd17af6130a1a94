#include "studies/basin_study.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "lieslam/imu/simulator.h"
#include "lieslam/solver/timing.h"

namespace lieslam::imu {
namespace {

std::vector<BasinSolve> RunBasinTrial(const BasinStudyConfig& config,
                                      const PlannedTrial& trial) {
  const Dataset data = Simulate(TrialScenario(config.trials, trial));
  InitializationOptions options;
  options.solve.solver = config.trials.solver;
  options.solve.max_iterations = config.trials.max_iterations;
  options.solve.threads = 1;
  options.solve.record_iterations = false;
  options.incremental.window = config.window;
  std::vector<BasinSolve> solves;
  for (JacobianMode mode : config.trials.modes) {
    for (int approach : config.trials.approaches) {
      options.approach = approach;
      options.mode = mode;
      const Comparison comparison = CompareInitializations(data, options);
      BasinSolve solve;
      solve.planned = trial;
      solve.approach = approach;
      solve.mode = mode;
      solve.truth_cost = comparison.truth->report.final_cost;
      for (const StartRun& run : comparison.starts.runs) {
        solve.costs.push_back(run.report.final_cost);
        solve.init_times.push_back(run.init_time);
      }
      solve.kept = comparison.starts.kept;
      solves.push_back(std::move(solve));
    }
  }
  return solves;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace

std::vector<PlannedTrial> PlanBasinTrials(const BasinStudyConfig& config) {
  std::vector<PlannedTrial> plan = PlanTrials(config.trials);
  if (config.trials.levels) return plan;
  if (!(config.top_fraction > 0.0 && config.top_fraction <= 1.0)) {
    throw std::invalid_argument("--top must be in (0, 1]");
  }
  plan.erase(std::remove_if(plan.begin(), plan.end(),
                            [&](const PlannedTrial& p) {
                              const double top =
                                  DefaultLevelRange(p.key.sweep).end;
                              return p.level < config.top_fraction * top - 1e-9;
                            }),
             plan.end());
  return plan;
}

std::vector<BasinSolve> RunBasinStudy(const BasinStudyConfig& config,
                                      int threads) {
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1");
  const std::vector<PlannedTrial> plan = PlanBasinTrials(config);
  std::vector<std::vector<BasinSolve>> results(plan.size());
  std::atomic<size_t> next{0};
  const auto worker = [&]() {
    for (size_t i = next.fetch_add(1); i < plan.size(); i = next.fetch_add(1)) {
      results[i] = RunBasinTrial(config, plan[i]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::vector<BasinSolve> solves;
  for (std::vector<BasinSolve>& r : results) {
    for (BasinSolve& s : r) solves.push_back(std::move(s));
  }
  return solves;
}

std::string BasinTable(const std::vector<BasinSolve>& solves) {
  std::string text = "| sweep | levels | jacobians | approach | trials |";
  for (InitStrategy s : kTruthFreeStrategies) {
    text += std::string(" ") + InitStrategyName(s) + " |";
  }
  text += " compare |";
  for (InitStrategy s : kTruthFreeStrategies) {
    text += std::string(" ") + InitStrategyName(s) + " init [s] |";
  }
  text += "\n|---|---|---|---|---|";
  for (size_t i = 0; i < 2 * std::size(kTruthFreeStrategies) + 1; ++i) text += "---|";
  text += "\n";
  // Groups in order of first appearance (trial key order, then modes and
  // approaches in the configuration's order).
  std::vector<std::vector<const BasinSolve*>> groups;
  std::map<std::tuple<int, int, int>, size_t> index;
  for (const BasinSolve& s : solves) {
    const auto id = std::make_tuple(static_cast<int>(s.planned.key.sweep),
                                    static_cast<int>(s.mode), s.approach);
    const auto [it, inserted] = index.emplace(id, groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(&s);
  }
  for (const std::vector<const BasinSolve*>& g : groups) {
    const BasinSolve& first = *g.front();
    double low = first.planned.level, high = first.planned.level;
    std::vector<int> reached(std::size(kTruthFreeStrategies), 0);
    int compare_reached = 0;
    std::vector<std::vector<double>> times(std::size(kTruthFreeStrategies));
    for (const BasinSolve* s : g) {
      low = std::min(low, s->planned.level);
      high = std::max(high, s->planned.level);
      for (size_t i = 0; i < s->costs.size(); ++i) {
        reached[i] += ReachesOptimum(s->costs[i], s->truth_cost) ? 1 : 0;
      }
      compare_reached +=
          ReachesOptimum(s->costs[s->kept], s->truth_cost) ? 1 : 0;
      for (size_t i = 0; i < s->init_times.size(); ++i) {
        times[i].push_back(s->init_times[i]);
      }
    }
    const std::string n = std::to_string(g.size());
    text += std::string("| ") + NoiseSweepName(first.planned.key.sweep) +
            " | " + Format("%g", low) + ".." + Format("%g", high) + " | " +
            JacobianModeName(first.mode) + " | " +
            std::to_string(first.approach) + " | " + n + " |";
    for (int r : reached) text += " " + std::to_string(r) + "/" + n + " |";
    text += " " + std::to_string(compare_reached) + "/" + n + " |";
    for (const std::vector<double>& t : times) text += " " + Format("%.4f", Median(t)) + " |";
    text += "\n";
  }
  return text;
}

std::string BasinCsv(const std::vector<BasinSolve>& solves) {
  std::string text =
      "sweep,level_index,level,trial,approach,jacobians,truth_cost";
  for (InitStrategy s : kTruthFreeStrategies) {
    const std::string name = InitStrategyName(s);
    text += "," + name + "_cost," + name + "_relative_difference," + name +
            "_init_time_s";
  }
  text += ",kept\n";
  for (const BasinSolve& s : solves) {
    text += std::string(NoiseSweepName(s.planned.key.sweep)) + "," +
            std::to_string(s.planned.key.level_index) + "," +
            Format("%.17g", s.planned.level) + "," +
            std::to_string(s.planned.key.trial) + "," +
            std::to_string(s.approach) + "," + JacobianModeName(s.mode) + "," +
            Format("%.17g", s.truth_cost);
    for (size_t i = 0; i < s.costs.size(); ++i) {
      text += "," + Format("%.17g", s.costs[i]) + "," +
              Format("%.17g", RelativeCostDifference(s.costs[i], s.truth_cost)) +
              "," + Format("%.6f", s.init_times[i]);
    }
    text += std::string(",") + InitStrategyName(kTruthFreeStrategies.begin()[s.kept]) +
            "\n";
  }
  return text;
}

}  // namespace lieslam::imu
