// The Monte Carlo studies of thesis Section 4.1.5 on the SE(3) filters
// (lieslam/filter/simulator.h): Table 4.1 (each invariant filter against its
// MEKF, initialized both ways) and the noise sweeps of Table 4.2 (Figures
// 4.4 to 4.11). Each trial draws its own scenario noise and initial error
// from a seed derived from (seed, level, trial), so a trial's figures do not
// depend on the thread count or on which other trials run.
#ifndef LIESLAM_STUDIES_FILTER_STUDY_H_
#define LIESLAM_STUDIES_FILTER_STUDY_H_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "lieslam/filter/simulator.h"
#include "lieslam/gyro_velocity/simulator.h"

namespace lieslam::filter {

// One filter configuration of the studies.
struct StudyFilter {
  const char* name;  // "MEKF-L", "LIEKF", ...
  FilterKind kind;
  Measurement measurement;
  FilterKind initial_error_kind;
};

// Table 4.1's six rows: MEKF-L, LIEKF (own and MEKF initialization),
// MEKF-R, RIEKF (both).
std::vector<StudyFilter> Table41Filters();

// The initial covariance of Table 4.1 and the sweeps: attitude (pi/4)^2,
// position 0.1^2 (docs/THEORY.md section 10 on the printed order).
Matrix6 Table41InitialCovariance();

struct TrialResult {
  int level_index = 0;
  double level = 0.0;
  int trial = 0;
  std::string filter;
  double attitude_rmse = 0.0;  // rad
  double position_rmse = 0.0;  // m
  // Share of correction times whose NEES lies inside the two-sided 99%
  // chi-squared band of 6 degrees of freedom.
  double nees_inside = 0.0;
};

// sweep: the stereo sweeps above, or "none" (Table 4.1: sigma 0.05 everywhere), "gyro", "velocity",
// "measurement" or "all" (Table 4.2; `levels` are the swept sigma), or
// "attitude" (Section 4.1.5.4, Figure 4.12: `levels` are the initial attitude
// error delta phi_3 about z in rad, applied exactly in each filter's error
// with zero position error, P0 = diag(max(delta phi_3^2, 1e-4) 1, 1e-4 1);
// the floor keeps P0 invertible at delta phi_3 = 0, where the thesis's is
// singular).
// The bias study of Section 4.3 (Figures 4.16 to 4.19): the RIEKF on G1 and
// the MEKF with bias on the landmarks, bias walk 0.005, P0 = diag((pi/4)^2 1,
// 0.1^2 1, 0.01^2 1) (attitude, position, bias; the thesis prints the first
// two in the other order, as for Table 4.1).
std::vector<StudyFilter> BiasFilters();
Eigen::Matrix<double, 9, 9> BiasInitialCovariance();

// The stereo studies of Section 4.2.4 (lieslam/filter/stereo_filter.h): the
// four filters MEKF-C, RIEKF-C, MEKF-RL, RIEKF-RL from one initial estimate
// per trial, its error drawn in the pose axes (attitude about the body axes,
// position along the world axes) from P0 = diag((pi/12)^2 1, 0.1^2 1)
// (attitude, position; the thesis prints them in the other order), P0 carried
// into each filter's error (PoseAxesCovarianceToError), and R of the
// pseudo-measurements estimated against the trial's ground truth. With
// StudyOptions::own_errors the draw is applied in each filter's own error
// with P0 as it is (the Table 4.1 rows' "own initialization"); the RIEKF's
// initial position error then grows with the distance from the world origin
// (Exp(e) T moves r by about phi x r).
//   sweep "stereo"           Figure 4.14: simulated runs like Starry Night
//                            (StarryNightLikeSimulation), one per trial;
//   sweep "stereo-attitude"  Figure 4.13: the same, the attitude sigma of
//                            P0 set to each level (rad);
//   sweep "stereo-real"      Figure 4.15: the gyro_velocity log `data`
//                            (the real Starry Night run), the initial error
//                            drawn at its first true pose.
std::vector<StudyFilter> StereoFilters();
Matrix6 StereoInitialCovariance(double attitude_sigma);
// 1900 poses over 169 s (11.25 Hz) of the circling run of
// lieslam/gyro_velocity/simulator.h with 20 landmarks and Starry Night's
// logged variances (its noise record, scripts/convert_starry_night.py).
gyro_velocity::SimulationOptions StarryNightLikeSimulation(std::uint64_t seed);

struct StudyOptions {
  std::string sweep = "none";
  // The log of sweep "stereo-real".
  std::string data;
  // The stereo sweeps: each filter starts from the draw in its own error.
  bool own_errors = false;
  // Run the bias filters (BiasFilters(); `filters` is then ignored).
  bool bias = false;
  std::vector<double> levels = {0.05};
  int trials = 50;
  std::uint64_t seed = 1;
  int threads = 1;
  std::vector<StudyFilter> filters = Table41Filters();
};

// Throws std::invalid_argument for options no study runs with, and for a
// stereo-real log without ground truth or surveyed landmarks (InputError for
// one that does not read).
void CheckStudyOptions(const StudyOptions& options);

// The filters of a study's rows, in row order: the stereo filters for the
// stereo sweeps, the bias filters with `bias`, else options.filters.
std::vector<StudyFilter> StudyFiltersOf(const StudyOptions& options);

// Every (level, trial, filter), in that order. Throws std::invalid_argument
// for an unknown sweep or a non-positive measurement noise.
std::vector<TrialResult> RunFilterStudy(const StudyOptions& options);

// A job is one (level, trial): job = level_index * trials + trial. Runs the
// jobs of `jobs` on options.threads threads and calls on_job(job, rows)
// (serialized) as each finishes; no further job starts once *stop is true.
// Returns how many jobs finished.
size_t RunFilterStudyJobs(
    const StudyOptions& options, const std::vector<int>& jobs,
    const std::function<void(int, const std::vector<TrialResult>&)>& on_job,
    const std::atomic<bool>* stop);

// A study run into a folder, as `lieslam montecarlo` runs its sweeps
// (docs/MONTE_CARLO.md): run.txt (the options, which resume and merge check),
// trials.csv grown one whole job at a time (AppendFile) and, when this run's
// jobs are all done, rewritten in job order with summary.md (shard 0/1) or
// left for filter-study-merge (a shard: jobs j with j % count == index).
struct StudyRunOptions {
  std::string out_dir;
  int shard_index = 0;
  int shard_count = 1;
  // Keep the complete jobs already in out_dir/trials.csv.
  bool resume = false;
  // Progress lines (jobs done, rate, ETA) at most once a second.
  std::FILE* progress = nullptr;
  const std::atomic<bool>* stop = nullptr;
};
struct StudyRunStatus {
  bool finished = false;
  size_t jobs_done = 0;
  size_t jobs_planned = 0;
};
// Throws std::runtime_error naming the file for a folder of another run or
// an unreadable trials.csv.
StudyRunStatus RunFilterStudyInFolder(const StudyOptions& options,
                                      const StudyRunOptions& run);

// Joins the folders of the shards of one run into out_dir: trials.csv and
// summary.md identical to the unsharded run's. Throws std::runtime_error if
// the shards come from different runs, overlap or miss jobs.
void MergeFilterStudy(const std::vector<std::string>& shard_dirs,
                      const std::string& out_dir);

// A trial's filter stayed consistent when at least this share of its
// correction times have their NEES inside the 99% band (a consistent filter
// has 99% there; the margin allows for the correlation between neighbouring
// times).
constexpr double kConsistentShare = 0.95;

// Per (level, filter): mean RMSEs, and against the MEKF of the same
// measurement the mean difference MEKF - filter with its 10% and 90%
// quantiles over the trials and the share of trials where the filter beat
// the MEKF, the mean NEES-in-band share and the share of consistent trials;
// as a Markdown table.
std::string StudySummaryTable(const StudyOptions& options,
                              const std::vector<TrialResult>& results);

// trials.csv: level_index, level, trial, filter, attitude_rmse,
// position_rmse, nees_inside.
std::string StudyCsv(const std::vector<TrialResult>& results);

}  // namespace lieslam::filter

#endif  // LIESLAM_STUDIES_FILTER_STUDY_H_
