#include "studies/filter_study.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <stdexcept>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "lieslam/filter/stereo_filter.h"
#include "lieslam/gyro_velocity/gyro_velocity_log.h"
#include "lieslam/solver/chi_squared.h"

namespace lieslam::filter {
namespace {

// The sigma of each sensor at a sweep's level (Table 4.2).
ScenarioOptions ScenarioAt(const std::string& sweep, double level) {
  ScenarioOptions options;
  if (sweep == "gyro" || sweep == "all") options.sigma_gyro = level;
  if (sweep == "velocity" || sweep == "all") options.sigma_velocity = level;
  if (sweep == "measurement" || sweep == "all") options.sigma_measurement = level;
  return options;
}

// The value below which a share q of `values` lies (nearest rank).
double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const size_t index = static_cast<size_t>(
      std::min<double>(values.size() - 1, std::floor(q * values.size())));
  return values[index];
}

}  // namespace

std::vector<StudyFilter> Table41Filters() {
  return {{"MEKF-L", FilterKind::kMultiplicative, Measurement::kPosition,
           FilterKind::kMultiplicative},
          {"LIEKF", FilterKind::kLeftInvariant, Measurement::kPosition,
           FilterKind::kLeftInvariant},
          {"LIEKF (MEKF init.)", FilterKind::kLeftInvariant,
           Measurement::kPosition, FilterKind::kMultiplicative},
          {"MEKF-R", FilterKind::kMultiplicative, Measurement::kLandmarks,
           FilterKind::kMultiplicative},
          {"RIEKF", FilterKind::kRightInvariant, Measurement::kLandmarks,
           FilterKind::kRightInvariant},
          {"RIEKF (MEKF init.)", FilterKind::kRightInvariant,
           Measurement::kLandmarks, FilterKind::kMultiplicative}};
}

std::vector<StudyFilter> BiasFilters() {
  return {{"MEKF (bias)", FilterKind::kMultiplicative, Measurement::kLandmarks,
           FilterKind::kMultiplicative},
          {"RIEKF (bias)", FilterKind::kRightInvariant, Measurement::kLandmarks,
           FilterKind::kRightInvariant}};
}

Eigen::Matrix<double, 9, 9> BiasInitialCovariance() {
  Eigen::Matrix<double, 9, 9> p0 = Eigen::Matrix<double, 9, 9>::Zero();
  p0.diagonal().head<3>().setConstant(M_PI / 4 * M_PI / 4);
  p0.diagonal().segment<3>(3).setConstant(0.1 * 0.1);
  p0.diagonal().tail<3>().setConstant(0.01 * 0.01);
  return p0;
}

std::vector<StudyFilter> StereoFilters() {
  std::vector<StudyFilter> filters;
  for (StereoFilter f : kStereoFilters) {
    filters.push_back({StereoFilterLabel(f), KindOf(f),
                       UsesPseudoMeasurements(f) ? Measurement::kPseudoLandmarks
                                                 : Measurement::kStereoPixels,
                       KindOf(f)});
  }
  return filters;
}

Matrix6 StereoInitialCovariance(double attitude_sigma) {
  Matrix6 p0 = Matrix6::Zero();
  p0.diagonal().head<3>().setConstant(attitude_sigma * attitude_sigma);
  p0.diagonal().tail<3>().setConstant(0.1 * 0.1);
  return p0;
}

gyro_velocity::SimulationOptions StarryNightLikeSimulation(std::uint64_t seed) {
  gyro_velocity::SimulationOptions options;
  options.duration = 1899 / 11.25;
  options.rate = 11.25;
  options.num_landmarks = 20;
  options.input_variances << 0.12056, 0.077122, 0.27602, 0.0026319, 0.0020748,
      0.00079171;
  options.pixel_variances << 37.980, 129.84, 41.953, 132.49;
  options.seed = seed;
  return options;
}

Matrix6 Table41InitialCovariance() {
  Matrix6 p0 = Matrix6::Zero();
  p0.diagonal().head<3>().setConstant(M_PI / 4 * M_PI / 4);
  p0.diagonal().tail<3>().setConstant(0.1 * 0.1);
  return p0;
}

namespace {

gyro_velocity::Dataset ReadStereoLog(const std::string& path) {
  return gyro_velocity::ReadGyroVelocityLog(path);
}

// The stereo-real log and its pseudo-measurement R, estimated once for all
// the trials on it.
struct StereoLog {
  gyro_velocity::Dataset data;
  Eigen::Matrix3d pseudo_covariance;
};

// What the stereo-real trials need of their log, checked before any job.
void CheckStereoLog(const gyro_velocity::Dataset& log, const std::string& path) {
  if (!log.has_truth() || log.known_landmarks.empty()) {
    throw std::invalid_argument(
        path + ": the stereo-real study needs a log with ground truth (true_pose) "
               "and surveyed landmarks (landmark)");
  }
}

bool IsStereoSweep(const std::string& sweep) {
  return sweep == "stereo" || sweep == "stereo-attitude" || sweep == "stereo-real";
}

void CheckOptionsWithoutData(const StudyOptions& options) {
  if (options.sweep != "none" && options.sweep != "gyro" &&
      options.sweep != "velocity" && options.sweep != "measurement" &&
      options.sweep != "all" && options.sweep != "attitude" &&
      !IsStereoSweep(options.sweep)) {
    throw std::invalid_argument(
        "filter study: sweep must be none | gyro | velocity | measurement | "
        "all | attitude | stereo | stereo-attitude | stereo-real, got '" +
        options.sweep + "'");
  }
  if (options.own_errors && !IsStereoSweep(options.sweep)) {
    throw std::invalid_argument("filter study: own_errors is for the stereo sweeps");
  }
  if (IsStereoSweep(options.sweep) && options.bias) {
    throw std::invalid_argument("filter study: the stereo sweeps have no bias variant");
  }
  if ((options.sweep == "stereo-real") == options.data.empty()) {
    throw std::invalid_argument(
        "filter study: --data=LOG goes with --sweep=stereo-real, and only with it");
  }
  if (options.sweep == "attitude" && options.bias) {
    throw std::invalid_argument("filter study: the attitude sweep has no bias variant");
  }
  if (options.trials < 1 || options.threads < 1 || options.levels.empty()) {
    throw std::invalid_argument("filter study: need trials, threads and levels");
  }
  for (double level : options.levels) {
    if (!(level >= 0) ||
        ((options.sweep == "measurement" || options.sweep == "all") && !(level > 0))) {
      throw std::invalid_argument(
          "filter study: levels must be >= 0, and > 0 where they set the "
          "measurement noise (R must be invertible)");
    }
  }
}


std::mt19937_64 JobRandom(const StudyOptions& options, int level_index, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(options.seed),
                    static_cast<std::uint32_t>(options.seed >> 32),
                    static_cast<std::uint32_t>(level_index),
                    static_cast<std::uint32_t>(trial)};
  return std::mt19937_64(seq);
}

// The rows of one job of a stereo sweep; `log` is the stereo-real log, null
// for the simulated sweeps.
std::vector<TrialResult> RunStereoJob(const StudyOptions& options, const StereoLog* log,
                                      int job) {
  const int level_index = job / options.trials, trial = job % options.trials;
  const double level = options.levels[level_index];
  std::mt19937_64 rng = JobRandom(options, level_index, trial);
  const std::uint64_t scenario_seed = rng();
  std::optional<gyro_velocity::Dataset> simulated;
  if (log == nullptr) {
    simulated = gyro_velocity::Simulate(StarryNightLikeSimulation(scenario_seed));
  }
  const gyro_velocity::Dataset& data = log != nullptr ? log->data : *simulated;
  std::normal_distribution<double> normal;
  Vector6 draw;
  for (int k = 0; k < 6; ++k) draw(k) = normal(rng);
  const Matrix6 p0 = StereoInitialCovariance(
      options.sweep == "stereo-attitude" ? level : M_PI / 12);
  const Vector6 initial_error = Eigen::LLT<Matrix6>(p0).matrixL() * draw;
  const Eigen::Matrix3d pseudo_covariance =
      log != nullptr ? log->pseudo_covariance
                     : EstimatePseudoMeasurementNoise(data).covariance;
  gyro_velocity::ProblemOptions problem;
  problem.window = gyro_velocity::ResolveWindow(data, problem);
  // One start for the four filters: the error drawn in the pose axes (the
  // MEKF's error), P0 carried into each filter's error.
  const SE3d initial =
      EstimateWithError(FilterKind::kMultiplicative, data.true_poses[0], initial_error);
  std::vector<TrialResult> rows;
  for (StereoFilter filter : kStereoFilters) {
    StereoFilterOptions run;
    run.filter = filter;
    run.window = problem.window;
    if (options.own_errors) {
      run.initial =
          EstimateWithError(KindOf(filter), data.true_poses[0], initial_error);
      run.initial_covariance = p0;
    } else {
      run.initial = initial;
      run.initial_covariance = PoseAxesCovarianceToError(KindOf(filter), initial, p0);
    }
    run.pseudo_covariance = pseudo_covariance;
    run.nees = true;
    const StereoFilterRun r = RunStereoFilter(data, run);
    const Accuracy accuracy =
        gyro_velocity::EvaluateAgainstTruth(data, problem, r.estimates, {});
    TrialResult out;
    out.level_index = level_index;
    out.level = level;
    out.trial = trial;
    out.filter = StereoFilterLabel(filter);
    out.attitude_rmse = accuracy.attitude_rmse_deg * M_PI / 180.0;
    out.position_rmse = accuracy.position_rmse;
    out.nees_inside = r.nees_inside;
    rows.push_back(out);
  }
  return rows;
}

// The rows of one job (level, trial), one per filter.
std::vector<TrialResult> RunJob(const StudyOptions& options,
                                const StereoLog* log, int job) {
  if (IsStereoSweep(options.sweep)) return RunStereoJob(options, log, job);
  const bool attitude_sweep = options.sweep == "attitude";
  const std::vector<StudyFilter> study_filters = StudyFiltersOf(options);
  const Matrix6 table_p0 = Table41InitialCovariance();
  const Eigen::LLT<Matrix6> sqrt_p0(table_p0);
  const Eigen::Matrix<double, 9, 9> bias_p0 = BiasInitialCovariance();
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> sqrt_bias_p0(bias_p0);
  const int dof = options.bias ? 9 : 6;
  const double nees_low = ChiSquaredQuantile(dof, 0.005);
  const double nees_high = ChiSquaredQuantile(dof, 0.995);
  const int level_index = job / options.trials, trial = job % options.trials;
  const double level = options.levels[level_index];
  std::mt19937_64 rng = JobRandom(options, level_index, trial);
  ScenarioOptions scenario = ScenarioAt(options.sweep, level);
  scenario.seed = rng();
  if (options.bias) scenario.sigma_gyro_bias = 0.005;
  const Scenario s = Simulate(scenario);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 9, 1> draw9;
  for (int k = 0; k < 9; ++k) draw9(k) = normal(rng);
  const Vector6 draw = draw9.head<6>();
  Matrix6 p0 = table_p0;
  Vector6 initial_error = sqrt_p0.matrixL() * draw;
  if (attitude_sweep) {
    p0.diagonal().head<3>().setConstant(std::max(level * level, 1e-4));
    p0.diagonal().tail<3>().setConstant(1e-4);
    initial_error << 0, 0, level, 0, 0, 0;
  }
  std::vector<TrialResult> rows;
  for (const StudyFilter& filter : study_filters) {
    FilterRun r;
    if (options.bias) {
      BiasFilterRunOptions run;
      run.kind = filter.kind;
      run.initial_covariance = bias_p0;
      run.initial_error_kind = filter.initial_error_kind;
      run.initial_error = sqrt_bias_p0.matrixL() * draw9;
      r = RunBiasFilter(s, run);
    } else {
      FilterRunOptions run;
      run.kind = filter.kind;
      run.measurement = filter.measurement;
      run.initial_covariance = p0;
      run.initial_error_kind = filter.initial_error_kind;
      run.initial_error = initial_error;
      r = RunFilter(s, run);
    }
    int inside = 0, checked = 0;
    for (size_t k = s.correction_stride; k < r.nees.size();
         k += s.correction_stride, ++checked) {
      if (r.nees[k] >= nees_low && r.nees[k] <= nees_high) ++inside;
    }
    TrialResult out;
    out.level_index = level_index;
    out.level = level;
    out.trial = trial;
    out.filter = filter.name;
    out.attitude_rmse = r.attitude_rmse;
    out.position_rmse = r.position_rmse;
    out.nees_inside = checked > 0 ? static_cast<double>(inside) / checked : 0.0;
    rows.push_back(out);
  }
  return rows;
}

}  // namespace

void CheckStudyOptions(const StudyOptions& options) {
  CheckOptionsWithoutData(options);
  if (!options.data.empty()) CheckStereoLog(ReadStereoLog(options.data), options.data);
}

std::vector<StudyFilter> StudyFiltersOf(const StudyOptions& options) {
  if (IsStereoSweep(options.sweep)) return StereoFilters();
  return options.bias ? BiasFilters() : options.filters;
}

size_t RunFilterStudyJobs(
    const StudyOptions& options, const std::vector<int>& jobs,
    const std::function<void(int, const std::vector<TrialResult>&)>& on_job,
    const std::atomic<bool>* stop) {
  CheckOptionsWithoutData(options);
  std::optional<StereoLog> log;
  if (!options.data.empty()) {
    gyro_velocity::Dataset data = ReadStereoLog(options.data);
    CheckStereoLog(data, options.data);
    const Eigen::Matrix3d r = EstimatePseudoMeasurementNoise(data).covariance;
    log = StereoLog{std::move(data), r};
  }
  std::atomic<size_t> next{0};
  std::atomic<size_t> finished{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex report;
  // A job that throws stops the others; the first exception is rethrown
  // here, after every thread has joined.
  const auto work = [&] {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      if ((stop != nullptr && stop->load()) || failed.load()) return;
      try {
        const std::vector<TrialResult> rows =
            RunJob(options, log ? &*log : nullptr, jobs[i]);
        const std::lock_guard<std::mutex> lock(report);
        on_job(jobs[i], rows);
        ++finished;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(report);
        if (!failed.exchange(true)) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < options.threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return finished;
}

std::vector<TrialResult> RunFilterStudy(const StudyOptions& options) {
  CheckOptionsWithoutData(options);
  const int filters = static_cast<int>(StudyFiltersOf(options).size());
  const int count = static_cast<int>(options.levels.size()) * options.trials;
  std::vector<int> jobs(count);
  for (int j = 0; j < count; ++j) jobs[j] = j;
  std::vector<TrialResult> results(static_cast<size_t>(count) * filters);
  RunFilterStudyJobs(
      options, jobs,
      [&](int job, const std::vector<TrialResult>& rows) {
        std::copy(rows.begin(), rows.end(), results.begin() + job * filters);
      },
      nullptr);
  return results;
}

std::string StudySummaryTable(const StudyOptions& options,
                              const std::vector<TrialResult>& results) {
  const std::vector<StudyFilter> study_filters = StudyFiltersOf(options);
  const int filters = static_cast<int>(study_filters.size());
  std::string table =
      "| level | filter | mean attitude RMSE (rad) | mean position RMSE (m) | "
      "MEKF - filter, attitude: mean [10%, 90%] | position: mean [10%, 90%] | "
      "beats its MEKF (attitude, position) | NEES inside 99% band | "
      "consistent trials |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (size_t l = 0; l < options.levels.size(); ++l) {
    for (int f = 0; f < filters; ++f) {
      const StudyFilter& filter = study_filters[f];
      int mekf = -1;
      for (int g = 0; g < filters; ++g) {
        if (study_filters[g].kind == FilterKind::kMultiplicative &&
            study_filters[g].measurement == filter.measurement) {
          mekf = g;
          break;
        }
      }
      std::vector<double> attitude, position, attitude_difference,
          position_difference;
      double nees = 0.0, consistent = 0.0;
      for (int t = 0; t < options.trials; ++t) {
        const size_t base = (l * options.trials + t) * filters;
        const TrialResult& r = results[base + f];
        attitude.push_back(r.attitude_rmse);
        position.push_back(r.position_rmse);
        nees += r.nees_inside / options.trials;
        if (r.nees_inside >= kConsistentShare) consistent += 100.0 / options.trials;
        if (mekf >= 0) {
          attitude_difference.push_back(results[base + mekf].attitude_rmse -
                                        r.attitude_rmse);
          position_difference.push_back(results[base + mekf].position_rmse -
                                        r.position_rmse);
        }
      }
      const auto mean = [](const std::vector<double>& v) {
        double sum = 0.0;
        for (double x : v) sum += x;
        return sum / v.size();
      };
      const auto share_positive = [](const std::vector<double>& v) {
        return 100.0 * std::count_if(v.begin(), v.end(), [](double x) { return x > 0; }) /
               v.size();
      };
      if (mekf >= 0 && mekf != f) {
        std::snprintf(line, sizeof(line),
                      "| %.3g | %s | %.4f | %.4f | %.4f [%.4f, %.4f] | %.4f [%.4f, "
                      "%.4f] | %.0f%%, %.0f%% | %.0f%% | %.0f%% |\n",
                      options.levels[l], filter.name, mean(attitude), mean(position),
                      mean(attitude_difference), Quantile(attitude_difference, 0.1),
                      Quantile(attitude_difference, 0.9), mean(position_difference),
                      Quantile(position_difference, 0.1),
                      Quantile(position_difference, 0.9),
                      share_positive(attitude_difference),
                      share_positive(position_difference), 100 * nees, consistent);
      } else {
        std::snprintf(line, sizeof(line),
                      "| %.3g | %s | %.4f | %.4f | | | | %.0f%% | %.0f%% |\n",
                      options.levels[l], filter.name, mean(attitude), mean(position),
                      100 * nees, consistent);
      }
      table += line;
    }
  }
  return table;
}

std::string StudyCsv(const std::vector<TrialResult>& results) {
  std::string csv =
      "level_index,level,trial,filter,attitude_rmse,position_rmse,nees_inside\n";
  char line[256];
  for (const TrialResult& r : results) {
    std::snprintf(line, sizeof(line), "%d,%.17g,%d,%s,%.17g,%.17g,%.17g\n",
                  r.level_index, r.level, r.trial, r.filter.c_str(),
                  r.attitude_rmse, r.position_rmse, r.nees_inside);
    csv += line;
  }
  return csv;
}

}  // namespace lieslam::filter
