// The files of a Monte Carlo run (docs/MONTE_CARLO.md): trials.csv and
// iterations.csv (their rows: monte_carlo_rows.h) read back for --resume and
// montecarlo-merge; summary.csv; run.json. Private to the studies target.
#ifndef LIESLAM_STUDIES_MONTE_CARLO_FILES_H_
#define LIESLAM_STUDIES_MONTE_CARLO_FILES_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "studies/monte_carlo.h"
#include "studies/monte_carlo_rows.h"

namespace lieslam::imu {

// The tangent dimension of the IMU state, the NEES degrees of freedom.
constexpr int kTangentSize = 15;

// The trials found in DIR's trials.csv and iterations.csv (ReadTrialsCsv,
// ReadIterationsCsv; a missing file has no rows) whose solve rows and
// iteration rows are all present; `solves_per_trial` = 0 accepts any number
// of solves (a finished shard).
std::map<TrialKey, TrialResult> ReadCompleteTrials(const std::string& dir,
                                                   size_t solves_per_trial);

double Mean(const std::vector<double>& values);

// Sample standard deviation (n - 1); 0 for fewer than two values.
double StandardDeviation(const std::vector<double>& values);

std::string SummaryText(const std::vector<TrialResult>& trials,
                        int max_iterations);

std::string RangeText(const LevelRange& r);

std::string ShardLine(int index, int count);

// Everything that determines the results (not --threads, which does not).
// The shard line comes last so that montecarlo-merge can compare shards.
std::string RunJson(const MonteCarloConfig& config, size_t total_trials,
                    const std::optional<TrialKey>& only, int shard_index,
                    int shard_count);

// The value of a top-level integer field of run.json, as RunJson writes it.
long JsonIntField(const std::string& json, const std::string& name,
                  const std::string& path);

// run.json without its shard line.
std::string WithoutShard(const std::string& json);

std::string ReadWholeFile(const std::string& path);

void WriteWholeFile(const std::string& path, const std::string& text);

void MakeDirectory(const std::string& dir);

// Writes the four files of a finished run, trials in key order.
void WriteResults(const std::string& dir, std::vector<TrialResult> trials,
                  int max_iterations, const std::string& run_json);

}  // namespace lieslam::imu

#endif  // LIESLAM_STUDIES_MONTE_CARLO_FILES_H_
