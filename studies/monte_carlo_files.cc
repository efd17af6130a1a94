#include "studies/monte_carlo_files.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lieslam/io/atomic_file.h"
#include "lieslam/version.h"

namespace lieslam::imu {

NoiseSweep ParseOneSweep(const std::string& name) {
  for (NoiseSweep sweep : kAllSweeps) {
    if (name == NoiseSweepName(sweep)) return sweep;
  }
  throw std::invalid_argument(
      "sweep must be gyro, accel, gyro_bias, accel_bias, landmark or all, "
      "got '" + name + "'");
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// Whole-string number parsing; false on trailing garbage.
bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0';
}

// The inverse of OptionalNumber; "nan" is read too (files of older versions).
bool ParseOptionalDouble(const std::string& text, double* value) {
  if (text.empty()) {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  return ParseDouble(text, value);
}

bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  const long parsed = std::strtol(text.c_str(), &end, 10);
  *value = static_cast<int>(parsed);
  return *end == '\0';
}

// %.17g round-trips every double, so rows re-read by --resume and
// montecarlo-merge are written back byte for byte.
std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// A value that may be absent (the NEES without --nees or without a
// covariance): empty for NaN, so that no file holds "nan".
std::string OptionalNumber(double value) {
  return std::isnan(value) ? std::string() : Number(value);
}

std::string KeyColumns(const PlannedTrial& trial, const SolveResult& solve) {
  return std::string(NoiseSweepName(trial.key.sweep)) + "," +
         std::to_string(trial.key.level_index) + "," + Number(trial.level) +
         "," + std::to_string(trial.key.trial) + "," +
         std::to_string(solve.approach) + "," + JacobianModeName(solve.mode);
}

std::string AccuracyColumns(const Accuracy& r) {
  return Number(r.attitude_rmse_deg) + "," + Number(r.velocity_rmse) + "," +
         Number(r.position_rmse) + "," + Number(r.gyro_bias_rmse) + "," +
         Number(r.accel_bias_rmse) + "," + Number(r.landmark_rmse);
}

std::string TrialRows(const TrialResult& result) {
  std::string rows;
  for (const SolveResult& s : result.solves) {
    char time[32];
    std::snprintf(time, sizeof(time), "%.6f", s.time);
    rows += KeyColumns(result.planned, s) + "," + Number(s.final_cost) + "," +
            std::to_string(s.iterations) + "," + (s.converged ? "1" : "0") +
            "," + AccuracyColumns(s.accuracy) + "," + OptionalNumber(s.nees) + "," + time +
            "\n";
  }
  return rows;
}

std::string IterationRows(const TrialResult& result) {
  std::string rows;
  for (const SolveResult& s : result.solves) {
    for (size_t i = 0; i < s.history.size(); ++i) {
      rows += KeyColumns(result.planned, s) + "," + std::to_string(i) + "," +
              Number(s.history[i].cost) + "," +
              AccuracyColumns(s.history[i].accuracy) + "\n";
    }
  }
  return rows;
}

bool ParseAccuracy(const std::vector<std::string>& f, size_t first,
                   Accuracy* r) {
  return ParseDouble(f[first], &r->attitude_rmse_deg) &&
         ParseDouble(f[first + 1], &r->velocity_rmse) &&
         ParseDouble(f[first + 2], &r->position_rmse) &&
         ParseDouble(f[first + 3], &r->gyro_bias_rmse) &&
         ParseDouble(f[first + 4], &r->accel_bias_rmse) &&
         ParseDouble(f[first + 5], &r->landmark_rmse);
}

// The key columns of a row; false if malformed.
bool ParseKeyColumns(const std::vector<std::string>& f, PlannedTrial* trial,
                     int* approach, JacobianMode* mode) {
  try {
    trial->key.sweep = ParseOneSweep(f[0]);
    *mode = ParseJacobianMode(f[5]);
  } catch (const std::invalid_argument&) {
    return false;
  }
  return ParseInt(f[1], &trial->key.level_index) &&
         ParseDouble(f[2], &trial->level) && ParseInt(f[3], &trial->key.trial) &&
         ParseInt(f[4], approach);
}

// The newline-terminated lines of a file after its header; a final line
// without a newline (an interrupted write) is dropped.
std::vector<std::string> CompleteLines(const std::string& path,
                                       const std::string& header) {
  std::ifstream file(path);
  if (!file) return {};
  std::stringstream text;
  text << file.rdbuf();
  const std::string content = text.str();
  std::vector<std::string> lines;
  size_t begin = 0;
  while (true) {
    const size_t end = content.find('\n', begin);
    if (end == std::string::npos) break;
    lines.push_back(content.substr(begin, end - begin));
    begin = end + 1;
  }
  if (lines.empty()) return {};
  if (lines.front() + "\n" != header) {
    throw std::runtime_error(path + ": unexpected header");
  }
  lines.erase(lines.begin());
  return lines;
}

// The trials found in DIR's trials.csv and iterations.csv whose solve rows
// and iteration rows are all present; `solves_per_trial` = 0 accepts any
// number of solves (a finished shard).
std::map<TrialKey, TrialResult> ReadCompleteTrials(const std::string& dir,
                                                   size_t solves_per_trial) {
  std::map<TrialKey, TrialResult> trials;
  for (const std::string& line :
       CompleteLines(dir + "/trials.csv", kTrialsHeader)) {
    const std::vector<std::string> f = Split(line, ',');
    PlannedTrial planned;
    SolveResult solve;
    int converged = 0;
    if (f.size() != kTrialsFields ||
        !ParseKeyColumns(f, &planned, &solve.approach, &solve.mode) ||
        !ParseDouble(f[6], &solve.final_cost) ||
        !ParseInt(f[7], &solve.iterations) || !ParseInt(f[8], &converged) ||
        !ParseAccuracy(f, 9, &solve.accuracy) || !ParseOptionalDouble(f[15], &solve.nees) ||
        !ParseDouble(f[16], &solve.time)) {
      continue;
    }
    solve.converged = converged == 1;
    TrialResult& trial = trials[planned.key];
    trial.planned = planned;
    trial.solves.push_back(solve);
  }
  for (const std::string& line :
       CompleteLines(dir + "/iterations.csv", kIterationsHeader)) {
    const std::vector<std::string> f = Split(line, ',');
    PlannedTrial planned;
    int approach = 0;
    JacobianMode mode;
    int iteration = 0;
    IterationResult record;
    if (f.size() != kIterationsFields ||
        !ParseKeyColumns(f, &planned, &approach, &mode) ||
        !ParseInt(f[6], &iteration) || !ParseDouble(f[7], &record.cost) ||
        !ParseAccuracy(f, 8, &record.accuracy)) {
      continue;
    }
    const auto trial = trials.find(planned.key);
    if (trial == trials.end()) continue;
    for (SolveResult& solve : trial->second.solves) {
      if (solve.approach == approach && solve.mode == mode &&
          static_cast<int>(solve.history.size()) == iteration) {
        solve.history.push_back(record);
      }
    }
  }
  for (auto it = trials.begin(); it != trials.end();) {
    bool complete = solves_per_trial == 0 ||
                    it->second.solves.size() == solves_per_trial;
    for (const SolveResult& solve : it->second.solves) {
      complete = complete && static_cast<int>(solve.history.size()) ==
                                 solve.iterations + 1;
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
    char time[32];
    std::snprintf(time, sizeof(time), "%.6f", Mean(times));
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
            Number(upper) + "," + time;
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
