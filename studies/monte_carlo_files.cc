#include "studies/monte_carlo_files.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "lieslam/io/atomic_file.h"
#include "lieslam/version.h"

namespace lieslam::imu {

std::map<TrialKey, TrialResult> ReadCompleteTrials(const std::string& dir,
                                                   size_t solves_per_trial) {
  std::map<TrialKey, TrialResult> trials;
  const std::string trials_path = dir + "/trials.csv";
  if (std::ifstream in(trials_path); in) trials = ReadTrialsCsv(in, trials_path);
  const std::string iterations_path = dir + "/iterations.csv";
  if (std::ifstream in(iterations_path); in) {
    ReadIterationsCsv(in, iterations_path, &trials);
  }
  for (auto it = trials.begin(); it != trials.end();) {
    bool complete = solves_per_trial == 0 ||
                    it->second.solves.size() == solves_per_trial;
    for (const SolveResult& solve : it->second.solves) {
      complete = complete && solve.history.size() ==
                                 static_cast<size_t>(solve.iterations) + 1;
    }
    it = complete ? std::next(it) : trials.erase(it);
  }
  return trials;
}

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / values.size();
}

// Sample standard deviation (n - 1); 0 for fewer than two values.
double StandardDeviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double mean = Mean(values);
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / (values.size() - 1));
}

std::string SummaryText(const std::vector<TrialResult>& trials,
                        int max_iterations) {
  std::string text =
      "sweep,level_index,level,jacobians,approach,trials,converged_pct";
  for (const char* state : {"attitude_deg", "velocity", "position",
                            "gyro_bias", "accel_bias", "landmark"}) {
    text += std::string(",mean_rmse_") + state + ",std_rmse_" + state;
  }
  text += ",mean_nees,nees_lower_95,nees_upper_95,mean_time_s";
  for (int i = 0; i <= max_iterations; ++i) {
    text += ",converged_pct_by_iteration_" + std::to_string(i);
  }
  text += "\n";
  // Groups in order of first appearance: trials are in key order, solves in
  // the configuration's order.
  struct Group {
    const TrialResult* first;
    int approach;
    JacobianMode mode;
    std::vector<const SolveResult*> solves;
  };
  std::vector<Group> groups;
  std::map<std::tuple<int, int, int, int>, size_t> index;
  for (const TrialResult& trial : trials) {
    for (const SolveResult& s : trial.solves) {
      const auto id = std::make_tuple(static_cast<int>(trial.planned.key.sweep),
                                      trial.planned.key.level_index,
                                      static_cast<int>(s.mode), s.approach);
      const auto [it, inserted] = index.emplace(id, groups.size());
      if (inserted) groups.push_back({&trial, s.approach, s.mode, {}});
      groups[it->second].solves.push_back(&s);
    }
  }
  for (const Group& g : groups) {
    const double n = static_cast<double>(g.solves.size());
    std::vector<std::vector<double>> rmse(6);
    std::vector<double> times, nees;
    int converged = 0;
    for (const SolveResult* s : g.solves) {
      const Accuracy& a = s->accuracy;
      const double values[6] = {a.attitude_rmse_deg, a.velocity_rmse,
                                a.position_rmse,     a.gyro_bias_rmse,
                                a.accel_bias_rmse,   a.landmark_rmse};
      for (int i = 0; i < 6; ++i) rmse[i].push_back(values[i]);
      times.push_back(s->time);
      nees.push_back(s->nees);
      converged += s->converged ? 1 : 0;
    }
    text += std::string(NoiseSweepName(g.first->planned.key.sweep)) + "," +
            std::to_string(g.first->planned.key.level_index) + "," +
            Number(g.first->planned.level) + "," + JacobianModeName(g.mode) +
            "," + std::to_string(g.approach) + "," +
            std::to_string(g.solves.size()) + "," +
            Number(100.0 * converged / n);
    for (int i = 0; i < 6; ++i) {
      text += "," + Number(Mean(rmse[i])) + "," +
              Number(StandardDeviation(rmse[i]));
    }
    const auto [lower, upper] =
        AverageNeesBounds(kTangentSize, static_cast<int>(g.solves.size()));
    text += "," + OptionalNumber(Mean(nees)) + "," + Number(lower) + "," +
            Number(upper) + "," + Seconds(Mean(times));
    for (int i = 0; i <= max_iterations; ++i) {
      int by_i = 0;
      for (const SolveResult* s : g.solves) {
        by_i += (s->converged && s->iterations <= i) ? 1 : 0;
      }
      text += "," + Number(100.0 * by_i / n);
    }
    text += "\n";
  }
  return text;
}

std::string RangeText(const LevelRange& r) {
  return Number(r.start) + ":" + Number(r.step) + ":" + Number(r.end);
}

std::string ShardLine(int index, int count) {
  return "  \"shard\": \"" + std::to_string(index) + "/" +
         std::to_string(count) + "\"\n";
}

// Everything that determines the results (not --threads, which does not).
// The shard line comes last so that montecarlo-merge can compare shards.
std::string RunJson(const MonteCarloConfig& config, size_t total_trials,
                    const std::optional<TrialKey>& only, int shard_index,
                    int shard_count) {
  const SimulationOptions& s = config.scenario;
  std::string sweeps, approaches, modes;
  for (NoiseSweep sweep : config.sweeps) {
    sweeps += std::string(sweeps.empty() ? "" : ", ") + "\"" +
              NoiseSweepName(sweep) + "\"";
  }
  for (int a : config.approaches) {
    approaches += (approaches.empty() ? "" : ", ") + std::to_string(a);
  }
  for (JacobianMode m : config.modes) {
    modes += std::string(modes.empty() ? "" : ", ") + "\"" +
             JacobianModeName(m) + "\"";
  }
  std::string levels = "\"default\"";
  if (config.levels) levels = "\"" + RangeText(*config.levels) + "\"";
  std::string only_text = "null";
  if (only) {
    only_text = std::string("\"") + NoiseSweepName(only->sweep) + ":" +
                std::to_string(only->level_index) + ":" +
                std::to_string(only->trial) + "\"";
  }
  std::ostringstream j;
  j << "{\n"
    << "  \"version\": \"" << VersionString() << "\",\n"
    << "  \"seed\": " << config.seed << ",\n"
    << "  \"trial_seed\": \"splitmix64(seed, sweep, level_index, trial)\",\n"
    << "  \"sweeps\": [" << sweeps << "],\n"
    << "  \"levels\": " << levels << ",\n"
    << "  \"trials\": " << config.trials << ",\n"
    << "  \"approaches\": [" << approaches << "],\n"
    << "  \"jacobians\": [" << modes << "],\n"
    << "  \"solver\": \"" << config.solver_name << "\",\n"
    << "  \"max_iterations\": " << config.max_iterations << ",\n"
    << "  \"nees\": " << (config.nees ? "true" : "false") << ",\n"
    << "  \"solve_every_approach\": "
    << (config.solve_every_approach ? "true" : "false") << ",\n"
    << (config.keyframes ? "  \"keyframes\": \"" +
                               KeyframeScheduleName(*config.keyframes) + "\",\n"
                         : std::string())
    << "  \"scenario\": {\"duration\": " << Number(s.duration)
    << ", \"imu_rate\": " << Number(s.imu_rate)
    << ", \"measurement_rate\": " << Number(s.measurement_rate)
    << ", \"num_landmarks\": " << s.num_landmarks
    << ", \"max_range\": " << Number(s.max_range)
    << ", \"noise_scale\": " << Number(s.noise_scale)
    << ", \"pose_prior_sigma\": " << Number(s.pose_prior_sigma)
    << ", \"bias_prior_sigma\": " << Number(s.bias_prior_sigma) << "},\n"
    << "  \"base_noise\": {\"gyro\": " << Number(s.noise.gyro)
    << ", \"accel\": " << Number(s.noise.accel)
    << ", \"gyro_bias\": " << Number(s.noise.gyro_bias)
    << ", \"accel_bias\": " << Number(s.noise.accel_bias)
    << ", \"landmark\": " << Number(s.noise.landmark)
    << ", \"position\": " << Number(s.noise.position) << "},\n"
    << "  \"only\": " << only_text << ",\n"
    << "  \"total_trials\": " << total_trials << ",\n"
    << ShardLine(shard_index, shard_count) << "}\n";
  return j.str();
}

// The value of a top-level integer field of run.json, as RunJson writes it.
long JsonIntField(const std::string& json, const std::string& name,
                  const std::string& path) {
  const std::string tag = "\"" + name + "\": ";
  const size_t at = json.find(tag);
  if (at == std::string::npos) {
    throw std::runtime_error(path + ": no " + name + " field");
  }
  return std::strtol(json.c_str() + at + tag.size(), nullptr, 10);
}

// run.json without its shard line.
std::string WithoutShard(const std::string& json) {
  const size_t at = json.find("  \"shard\": ");
  return at == std::string::npos ? json : json.substr(0, at);
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot read");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

void WriteWholeFile(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.Commit();
}

void MakeDirectory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) {
    throw std::runtime_error(dir + ": cannot create directory");
  }
}

// Writes the four files of a finished run, trials in key order.
void WriteResults(const std::string& dir, std::vector<TrialResult> trials,
                  int max_iterations, const std::string& run_json) {
  std::sort(trials.begin(), trials.end(),
            [](const TrialResult& a, const TrialResult& b) {
              return a.planned.key < b.planned.key;
            });
  std::string trial_rows = kTrialsHeader, iteration_rows = kIterationsHeader;
  for (const TrialResult& t : trials) {
    trial_rows += TrialRows(t);
    iteration_rows += IterationRows(t);
  }
  WriteWholeFile(dir + "/iterations.csv", iteration_rows);
  WriteWholeFile(dir + "/trials.csv", trial_rows);
  WriteWholeFile(dir + "/summary.csv", SummaryText(trials, max_iterations));
  WriteWholeFile(dir + "/run.json", run_json);
}

}  // namespace lieslam::imu
