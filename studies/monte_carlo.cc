#include "studies/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "lieslam/io/atomic_file.h"
#include "lieslam/solver/marginals.h"
#include "studies/monte_carlo_files.h"
#include "studies/monte_carlo_rows.h"

namespace lieslam::imu {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double FinalStateNees(SlamProblem& problem, const Dataset& data) {
  const int last = problem.num_states() - 1;
  Matrix15 p;
  try {
    p = CovarianceBlocks(problem.problem(), {problem.state(last)}).front();
  } catch (const SingularInformationError&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const ExtendedPoseBiasd estimate = problem.estimate().states[last];
  const ExtendedPoseBiasd& truth = data.true_states[last];
  const Vector15 error =
      ApproachPerturbation(problem.approach()) == Perturbation::kRight
          ? (estimate.Inverse() * truth).Log()
          : (truth * estimate.Inverse()).Log();
  return error.dot(p.ldlt().solve(error));
}

// The problems a trial solves once (docs/MONTE_CARLO.md, "Equivalent
// approaches"). Exact mode: the factors depend only on the manifold, so
// Approaches 1, 2, 4, 5 (right perturbation) share a problem and 3, 6 (left)
// another. Thesis mode: the invariant measurement error of Approaches 4 to 6
// only rotates the residual and its whitening by the same C_op, so their
// whitened residuals and Jacobians equal those of 1 to 3 (docs/THEORY.md, section 4).
int EquivalenceClass(JacobianMode mode, int approach, bool keyframes) {
  // On keyframes thesis mode changes only the measurement factors, which
  // whiten to the plain ones as above: the preintegrated error (the
  // perturbation's) decides.
  if (mode == JacobianMode::kExact || keyframes) {
    return ApproachPerturbation(approach) == Perturbation::kRight ? 0 : 1;
  }
  return (approach - 1) % 3;
}

// An earlier solve of `result` whose problem is equivalent to that of
// (mode, approach), or null.
const SolveResult* EquivalentSolve(const TrialResult& result, JacobianMode mode,
                                   int approach, bool keyframes) {
  for (const SolveResult& solve : result.solves) {
    if (solve.mode == mode &&
        EquivalenceClass(mode, solve.approach, keyframes) ==
            EquivalenceClass(mode, approach, keyframes)) {
      return &solve;
    }
  }
  return nullptr;
}

}  // namespace

std::vector<NoiseSweep> ParseNoiseSweeps(const std::string& name) {
  if (name == "all") return {std::begin(kAllSweeps), std::end(kAllSweeps)};
  return {ParseOneSweep(name)};
}

LevelRange ParseLevelRange(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  LevelRange range;
  if (parts.size() != 3 || !ParseDouble(parts[0], &range.start) ||
      !ParseDouble(parts[1], &range.step) || !ParseDouble(parts[2], &range.end)) {
    throw std::invalid_argument("--levels must be START:STEP:END, got '" +
                                text + "'");
  }
  if (!(range.start > 0.0) || !(range.step > 0.0) ||
      !(range.end >= range.start)) {
    throw std::invalid_argument(
        "--levels needs START > 0 (a zero noise makes Q singular), STEP > 0 "
        "and END >= START, got '" + text + "'");
  }
  return range;
}

LevelRange DefaultLevelRange(NoiseSweep sweep) {
  if (sweep == NoiseSweep::kGyroBias || sweep == NoiseSweep::kAccelBias) {
    return {0.005, 0.005, 0.1};
  }
  return {0.05, 0.05, 1.0};
}

std::vector<double> LevelValues(const LevelRange& range) {
  const int count =
      static_cast<int>(std::floor((range.end - range.start) / range.step + 1e-9)) +
      1;
  std::vector<double> values;
  for (int i = 0; i < count; ++i) values.push_back(range.start + i * range.step);
  return values;
}

ImuNoise NoiseAtLevel(const ImuNoise& base, NoiseSweep sweep, double level) {
  ImuNoise noise = base;
  switch (sweep) {
    case NoiseSweep::kGyro: noise.gyro = level; break;
    case NoiseSweep::kAccel: noise.accel = level; break;
    case NoiseSweep::kGyroBias: noise.gyro_bias = level; break;
    case NoiseSweep::kAccelBias: noise.accel_bias = level; break;
    case NoiseSweep::kLandmark: noise.landmark = level; break;
  }
  return noise;
}

std::uint64_t TrialSeed(std::uint64_t seed, const TrialKey& key) {
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ static_cast<std::uint64_t>(key.sweep));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(key.level_index));
  return SplitMix64(h ^ static_cast<std::uint64_t>(key.trial));
}

std::vector<PlannedTrial> PlanTrials(const MonteCarloConfig& config) {
  std::vector<PlannedTrial> plan;
  for (NoiseSweep sweep : config.sweeps) {
    const std::vector<double> levels = LevelValues(
        config.levels ? *config.levels : DefaultLevelRange(sweep));
    for (size_t l = 0; l < levels.size(); ++l) {
      for (int t = 0; t < config.trials; ++t) {
        plan.push_back({{sweep, static_cast<int>(l), t}, levels[l]});
      }
    }
  }
  std::sort(plan.begin(), plan.end(),
            [](const PlannedTrial& a, const PlannedTrial& b) {
              return a.key < b.key;
            });
  return plan;
}

SimulationOptions TrialScenario(const MonteCarloConfig& config,
                                const PlannedTrial& trial) {
  SimulationOptions scenario = config.scenario;
  scenario.noise = NoiseAtLevel(scenario.noise, trial.key.sweep, trial.level);
  scenario.seed = TrialSeed(config.seed, trial.key);
  return scenario;
}

TrialResult RunTrial(const MonteCarloConfig& config, const PlannedTrial& trial) {
  const Dataset data = Simulate(TrialScenario(config, trial));
  SolveOptions options;
  options.solver = config.solver;
  options.max_iterations = config.max_iterations;
  options.threads = 1;
  options.record_iterations = true;
  TrialResult result;
  result.planned = trial;
  for (JacobianMode mode : config.modes) {
    for (int approach : config.approaches) {
      // Equivalent problems give the same iterates (bit for bit in exact
      // mode, to rounding in thesis mode): solve each once and copy its rows,
      // time included, unless every approach is to be solved.
      const SolveResult* same = config.solve_every_approach
                                    ? nullptr
                                    : EquivalentSolve(result, mode, approach,
                                                      config.keyframes.has_value());
      if (same) {
        SolveResult copy = *same;
        copy.approach = approach;
        result.solves.push_back(std::move(copy));
        continue;
      }
      SolveResult solve;
      solve.approach = approach;
      solve.mode = mode;
      Solution solution;
      if (config.keyframes) {
        KeyframeOptions keyframes;
        keyframes.approach = approach;
        keyframes.mode = mode;
        keyframes.schedule = *config.keyframes;
        solution = SolveKeyframes(data, keyframes, options).solution;
        solve.nees = std::numeric_limits<double>::quiet_NaN();
      } else {
        const std::unique_ptr<SlamProblem> problem =
            BuildProblem(approach, mode, data, Initialize(data));
        solution = Solve(*problem, options, data);
        solve.nees = config.nees ? FinalStateNees(*problem, data)
                                 : std::numeric_limits<double>::quiet_NaN();
      }
      const SolveReport& report = solution.report;
      solve.final_cost = report.final_cost;
      solve.iterations = report.iterations;
      solve.converged = report.converged && std::isfinite(report.final_cost);
      solve.time = report.wall_time;
      solve.accuracy = solution.accuracy;
      for (const IterationRecord& record : solution.history) {
        solve.history.push_back({record.cost, record.accuracy});
      }
      result.solves.push_back(std::move(solve));
    }
  }
  return result;
}

MonteCarloRunStatus RunMonteCarlo(const MonteCarloConfig& config,
                                  const MonteCarloRunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count) {
    throw std::invalid_argument("--shard must be I/N with 0 <= I < N");
  }
  if (options.threads < 1) throw std::invalid_argument("--threads must be >= 1");
  std::vector<PlannedTrial> plan = PlanTrials(config);
  if (options.only) {
    const auto it = std::find_if(plan.begin(), plan.end(),
                                 [&](const PlannedTrial& p) {
                                   return p.key == *options.only;
                                 });
    if (it == plan.end()) {
      throw std::invalid_argument("--only names a trial outside the sweep");
    }
    plan = {*it};
  }
  const std::string run_json =
      RunJson(config, plan.size(), options.only, options.shard_index,
              options.shard_count);
  std::vector<PlannedTrial> mine;
  for (size_t i = 0; i < plan.size(); ++i) {
    if (static_cast<int>(i % options.shard_count) == options.shard_index) {
      mine.push_back(plan[i]);
    }
  }
  MakeDirectory(options.out_dir);
  const std::string dir = options.out_dir;
  std::vector<TrialResult> done;
  if (options.resume && std::ifstream(dir + "/run.json")) {
    if (ReadWholeFile(dir + "/run.json") != run_json) {
      throw std::invalid_argument(
          dir + "/run.json: --resume with different parameters");
    }
    const std::map<TrialKey, TrialResult> found = ReadCompleteTrials(
        dir, config.approaches.size() * config.modes.size());
    std::vector<PlannedTrial> remaining;
    for (const PlannedTrial& p : mine) {
      const auto it = found.find(p.key);
      if (it == found.end()) {
        remaining.push_back(p);
      } else {
        done.push_back(it->second);
      }
    }
    mine = remaining;
  }
  // One line on every start, so that a log (a requeued Slurm task's, say)
  // shows where each attempt began, also when there is nothing left to run.
  if (options.progress != nullptr) {
    const size_t planned = mine.size() + done.size();
    if (done.empty()) {
      std::fprintf(options.progress, "montecarlo: starting %zu trials in %s\n",
                   planned, dir.c_str());
    } else if (mine.empty()) {
      std::fprintf(options.progress,
                   "montecarlo: nothing left to do: all %zu trials complete in "
                   "%s\n",
                   planned, dir.c_str());
    } else {
      std::fprintf(options.progress,
                   "montecarlo: resumed at trial %zu of %zu in %s (%zu "
                   "complete)\n",
                   done.size() + 1, planned, dir.c_str(), done.size());
    }
    std::fflush(options.progress);
  }
  // Start the row files with the complete trials only (dropping the partial
  // rows of an interrupted run); new trials are appended as they finish.
  {
    std::string trial_rows = kTrialsHeader, iteration_rows = kIterationsHeader;
    for (const TrialResult& t : done) {
      trial_rows += TrialRows(t);
      iteration_rows += IterationRows(t);
    }
    WriteWholeFile(dir + "/iterations.csv", iteration_rows);
    WriteWholeFile(dir + "/trials.csv", trial_rows);
    WriteWholeFile(dir + "/run.json", run_json);
    std::remove((dir + "/summary.csv").c_str());
  }
  AppendFile trial_file(dir + "/trials.csv");
  AppendFile iteration_file(dir + "/iterations.csv");

  // Workers take trials in plan order; finished trials are appended in that
  // order too (buffered until their predecessors finish), so the files never
  // depend on thread timing.
  std::vector<std::optional<TrialResult>> results(mine.size());
  std::atomic<size_t> next{0};
  std::mutex mutex;
  size_t flushed = 0, finished = 0;
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  auto worker = [&]() {
    while (true) {
      const size_t i = next.fetch_add(1);
      if (i >= mine.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error.empty()) return;
      }
      if (options.stop != nullptr && options.stop->load()) return;
      std::optional<TrialResult> result;
      std::string failure;
      try {
        result = RunTrial(config, mine[i]);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure.empty()) {
        if (error.empty()) error = failure;
        return;
      }
      results[i] = std::move(result);
      ++finished;
      try {
        while (flushed < results.size() && results[flushed]) {
          // Iterations first: a trial whose trials.csv rows are complete has
          // all its iteration rows.
          iteration_file.Append(IterationRows(*results[flushed]));
          trial_file.Append(TrialRows(*results[flushed]));
          ++flushed;
        }
      } catch (const std::exception& e) {
        if (error.empty()) error = e.what();
        return;
      }
      const auto now = std::chrono::steady_clock::now();
      if (options.progress != nullptr &&
          (now - last_progress > std::chrono::seconds(1) ||
           finished == mine.size())) {
        last_progress = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double rate = finished / std::max(elapsed, 1e-9);
        const bool last = finished == mine.size();
        std::fprintf(options.progress,
                     "%smontecarlo: %zu/%zu trials, %.2f trials/s, ETA %.0f s%s",
                     options.progress_is_terminal ? "\r" : "",
                     finished + done.size(), mine.size() + done.size(), rate,
                     (mine.size() - finished) / rate,
                     options.progress_is_terminal && !last ? "   " : "\n");
        std::fflush(options.progress);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < options.threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  if (flushed < results.size()) {
    return {false, done.size() + flushed, done.size() + mine.size()};
  }
  for (std::optional<TrialResult>& r : results) done.push_back(std::move(*r));
  const size_t total = done.size();
  WriteResults(dir, std::move(done), config.max_iterations, run_json);
  return {true, total, total};
}

void MergeMonteCarlo(const std::vector<std::string>& shard_dirs,
                     const std::string& out_dir) {
  if (shard_dirs.empty()) {
    throw std::invalid_argument("no shard directories given");
  }
  const std::string first_json = ReadWholeFile(shard_dirs[0] + "/run.json");
  std::map<TrialKey, TrialResult> merged;
  for (const std::string& dir : shard_dirs) {
    const std::string json = ReadWholeFile(dir + "/run.json");
    if (WithoutShard(json) != WithoutShard(first_json)) {
      throw std::invalid_argument(dir + ": run.json differs from " +
                                  shard_dirs[0] + " (not the same run)");
    }
    if (!std::ifstream(dir + "/summary.csv")) {
      throw std::invalid_argument(dir + ": shard not finished (no summary.csv)");
    }
    for (auto& [key, trial] : ReadCompleteTrials(dir, 0)) {
      if (!merged.emplace(key, trial).second) {
        throw std::invalid_argument(dir + ": trial in two shards");
      }
    }
  }
  const long total = JsonIntField(first_json, "total_trials", shard_dirs[0]);
  if (static_cast<long>(merged.size()) != total) {
    throw std::invalid_argument(std::to_string(merged.size()) + " of " +
                                std::to_string(total) + " trials present");
  }
  std::vector<TrialResult> trials;
  for (auto& [key, trial] : merged) trials.push_back(std::move(trial));
  MakeDirectory(out_dir);
  WriteResults(out_dir, std::move(trials),
               static_cast<int>(
                   JsonIntField(first_json, "max_iterations", shard_dirs[0])),
               WithoutShard(first_json) + ShardLine(0, 1) + "}\n");
}

std::pair<double, double> AverageNeesBounds(int dof, int trials) {
  // Wilson-Hilferty: (chi2_k / k)^(1/3) ~ N(1 - 2/(9k), 2/(9k)); relative
  // error below 1e-3 for k >= 15.
  constexpr double kZ975 = 1.959963984540054;
  const double k = static_cast<double>(dof) * trials;
  const double c = 2.0 / (9.0 * k);
  const auto quantile = [&](double z) {
    return k * std::pow(1.0 - c + z * std::sqrt(c), 3) / trials;
  };
  return {quantile(-kZ975), quantile(kZ975)};
}

TrialKey ParseTrialKey(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  TrialKey key;
  if (parts.size() != 3 || !ParseInt(parts[1], &key.level_index) ||
      !ParseInt(parts[2], &key.trial)) {
    throw std::invalid_argument("--only must be SWEEP:LEVEL_INDEX:TRIAL, got '" +
                                text + "'");
  }
  key.sweep = ParseOneSweep(parts[0]);
  return key;
}

std::vector<int> ParseApproachList(const std::string& text) {
  std::vector<int> approaches;
  for (const std::string& item : Split(text, ',')) {
    const std::vector<std::string> ends = Split(item, '-');
    int first = 0, last = 0;
    const bool ok = (ends.size() == 1 || ends.size() == 2) &&
                    ParseInt(ends.front(), &first) &&
                    ParseInt(ends.back(), &last);
    if (!ok || first < 1 || last > kNumApproaches || first > last) {
      throw std::invalid_argument(
          "--approaches must list approaches 1..6 like 1-6 or 1,3,5, got '" +
          text + "'");
    }
    for (int a = first; a <= last; ++a) {
      if (std::find(approaches.begin(), approaches.end(), a) ==
          approaches.end()) {
        approaches.push_back(a);
      }
    }
  }
  if (approaches.empty()) throw std::invalid_argument("--approaches is empty");
  return approaches;
}

std::vector<JacobianMode> ParseJacobianModeList(const std::string& text) {
  std::vector<JacobianMode> modes;
  for (const std::string& item : Split(text, ',')) {
    const JacobianMode mode = ParseJacobianMode(item);
    if (std::find(modes.begin(), modes.end(), mode) == modes.end()) {
      modes.push_back(mode);
    }
  }
  if (modes.empty()) throw std::invalid_argument("--jacobians is empty");
  return modes;
}

}  // namespace lieslam::imu
