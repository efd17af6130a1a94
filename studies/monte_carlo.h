// Monte Carlo runs of the IMU batch SLAM (thesis Section 5.4, Table 5.3): for
// each noise sweep, level and trial, one simulated dataset solved by every
// selected approach and Jacobian mode (a paired comparison: same noise
// realization, same initial bias error), with the results written as CSV
// files in a directory (docs/MONTE_CARLO.md). Runs are deterministic: a
// trial's data depends only on (seed, sweep, level index, trial), never on
// the thread count, shard or resume history.
#ifndef LIESLAM_STUDIES_MONTE_CARLO_H_
#define LIESLAM_STUDIES_MONTE_CARLO_H_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lieslam/imu/batch_slam.h"
#include "lieslam/imu/keyframes.h"
#include "lieslam/imu/simulator.h"

namespace lieslam::imu {

// The noise parameter a sweep varies; the enumerator values enter the trial
// seed and fix the row order.
enum class NoiseSweep {
  kGyro = 0,
  kAccel = 1,
  kGyroBias = 2,
  kAccelBias = 3,
  kLandmark = 4,
};
const char* NoiseSweepName(NoiseSweep sweep);
// "gyro" | "accel" | "gyro_bias" | "accel_bias" | "landmark" give one sweep,
// "all" all five; throws std::invalid_argument otherwise.
std::vector<NoiseSweep> ParseNoiseSweeps(const std::string& name);

// START:STEP:END, END included (to within 1e-9 of a step).
struct LevelRange {
  double start = 0.0;
  double step = 0.0;
  double end = 0.0;
};
// Throws std::invalid_argument for malformed text, step <= 0, end < start or
// start <= 0 (a zero noise makes the process covariance singular).
LevelRange ParseLevelRange(const std::string& text);
// Table 5.3: sensor noises 0.05:0.05:1; bias noises 0.005:0.005:0.1 (the
// table's 0 is left out: a zero bias noise makes Q singular).
LevelRange DefaultLevelRange(NoiseSweep sweep);
// start + i * step for i = 0, 1, ... (not accumulated, so reproducible).
std::vector<double> LevelValues(const LevelRange& range);
// `base` with the swept parameter set to `level`.
ImuNoise NoiseAtLevel(const ImuNoise& base, NoiseSweep sweep, double level);

struct TrialKey {
  NoiseSweep sweep = NoiseSweep::kGyro;
  int level_index = 0;
  int trial = 0;
  bool operator<(const TrialKey& other) const;
  bool operator==(const TrialKey& other) const;
};

// splitmix64 folded over the key: h = m(seed), h = m(h ^ sweep),
// h = m(h ^ level_index), h = m(h ^ trial), with m the splitmix64 finalizer
// of (x + 0x9e3779b97f4a7c15).
std::uint64_t TrialSeed(std::uint64_t seed, const TrialKey& key);

struct MonteCarloConfig {
  // The scenario and the base noises; its seed and the swept noise are
  // replaced per trial.
  SimulationOptions scenario;
  std::vector<NoiseSweep> sweeps;
  // The same levels for every sweep; when unset, each sweep's default.
  std::optional<LevelRange> levels;
  int trials = 25;
  std::vector<int> approaches = {1, 2, 3, 4, 5, 6};
  std::vector<JacobianMode> modes = {JacobianMode::kExact,
                                     JacobianMode::kThesis};
  SolverKind solver = SolverKind::kGaussNewton;
  std::string solver_name = "gauss_newton";
  // Gauss-Newton converges in 4 to 6 iterations (exact) and 10 to 23 (the
  // thesis's type-2 Jacobians) on the Table 5.3 sweeps; 30 leaves room to
  // show the slower ones, and a solve not converged by then is counted as
  // not converged (docs/MONTE_CARLO.md, "Convergence").
  int max_iterations = 30;
  std::uint64_t seed = 1;
  // Compute the NEES of the final state (costs a ceres::Covariance per solve).
  bool nees = false;
  // Solve every approach, even those whose problem is equivalent to an
  // approach already solved in the trial (by default their rows are copied;
  // docs/MONTE_CARLO.md, "Equivalent approaches").
  bool solve_every_approach = false;
  // Solve on keyframes (lieslam/imu/keyframes.h) with each approach's own
  // preintegrated error instead of one state per sample.
  std::optional<KeyframeSchedule> keyframes;
};

struct PlannedTrial {
  TrialKey key;
  double level = 0.0;
};
// Every trial of the configuration, in key order (sweep, level, trial).
std::vector<PlannedTrial> PlanTrials(const MonteCarloConfig& config);

// The scenario of one trial: config.scenario with the swept noise at the
// trial's level and the seed TrialSeed(config.seed, trial.key).
SimulationOptions TrialScenario(const MonteCarloConfig& config,
                                const PlannedTrial& trial);

struct IterationResult {
  double cost = 0.0;
  Accuracy accuracy;
};

struct SolveResult {
  int approach = 0;
  JacobianMode mode = JacobianMode::kExact;
  double final_cost = 0.0;
  int iterations = 0;
  // Ceres terminated with CONVERGENCE within max_iterations
  // (docs/MONTE_CARLO.md, "Convergence").
  bool converged = false;
  double time = 0.0;  // s, wall time of ceres::Solve
  Accuracy accuracy;
  // e^T P^-1 e for the final state: e = Minus(X_true, X_hat) on the
  // approach's manifold, P its ceres::Covariance in that tangent space; NaN
  // when not computed (MonteCarloConfig::nees off, or P rank deficient).
  double nees = 0.0;
  // Iteration 0 (the initial estimate) to `iterations`.
  std::vector<IterationResult> history;
};

struct TrialResult {
  PlannedTrial planned;
  // One per (mode, approach), modes outer, in the configuration's order.
  std::vector<SolveResult> solves;
};

// Simulates the trial's data and solves it with every approach and mode,
// each on one thread.
TrialResult RunTrial(const MonteCarloConfig& config, const PlannedTrial& trial);

struct MonteCarloRunOptions {
  std::string out_dir;
  int threads = 1;      // trials solved in parallel
  int shard_index = 0;  // this run does planned trials i with i % count == index
  int shard_count = 1;
  // Keep the complete trials already in out_dir/trials.csv.
  bool resume = false;
  // Run only this trial.
  std::optional<TrialKey> only;
  // Progress goes here when not null: a line at the start (starting, resumed
  // at trial k of n, or nothing left to do), then trials done, rate and ETA
  // at most once a second, redrawn in place on a terminal, else as plain
  // lines.
  std::FILE* progress = nullptr;
  bool progress_is_terminal = false;
  // When it becomes true (a SIGINT handler sets it), no further trial
  // starts; the trials running finish and are written if their
  // predecessors are, and the run returns unfinished.
  const std::atomic<bool>* stop = nullptr;
};

struct MonteCarloRunStatus {
  // All of this run's trials done and summary.csv written; false when
  // MonteCarloRunOptions::stop ended the run early (--resume finishes it).
  bool finished = false;
  // Trials in trials.csv and trials this shard plans.
  size_t trials_written = 0;
  size_t trials_planned = 0;
};

// Runs the trials and writes trials.csv, iterations.csv, summary.csv and
// run.json into options.out_dir (created if missing); rows are appended as
// trials finish, one write per file per trial (AppendFile). Throws
// std::runtime_error / std::invalid_argument with a one-line message.
MonteCarloRunStatus RunMonteCarlo(const MonteCarloConfig& config,
                                  const MonteCarloRunOptions& options);

// Merges the output directories of the shards of one run into out_dir,
// identical to the unsharded run's output. Throws if the shards come from
// different runs, overlap or miss trials.
void MergeMonteCarlo(const std::vector<std::string>& shard_dirs,
                     const std::string& out_dir);

// Two-sided 95% bounds of the average of `trials` NEES values of a
// `dof`-dimensional state when the covariances are right:
// chi2_inv({0.025, 0.975}, dof * trials) / trials (Wilson-Hilferty).
std::pair<double, double> AverageNeesBounds(int dof, int trials);

// "gyro:3:7" -> {kGyro, 3, 7}; throws std::invalid_argument.
TrialKey ParseTrialKey(const std::string& text);
// "1-6", "1,3,5", "2-4,6"; throws std::invalid_argument outside 1..6.
std::vector<int> ParseApproachList(const std::string& text);
// "exact,thesis"; throws std::invalid_argument.
std::vector<JacobianMode> ParseJacobianModeList(const std::string& text);

}  // namespace lieslam::imu

#endif  // LIESLAM_STUDIES_MONTE_CARLO_H_
