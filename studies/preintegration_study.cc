#include "studies/preintegration_study.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "lieslam/factors/preintegrated_imu_factor.h"
#include "lieslam/imu/continuous_simulator.h"
#include "lieslam/imu/preintegration.h"
#include "lieslam/solver/chi_squared.h"

namespace lieslam::imu {
namespace {

// The interval starts at a sample drawn in [0, kStartSamples) (10 s at 100 Hz).
constexpr double kStartWindow = 10.0;  // s

// One trial's NEES per formulation, and its rotation error.
struct Trial {
  double nees9[kNumPreintegrationForms] = {};
  double nees15[kNumPreintegrationForms] = {};
  double rotation_error = 0.0;     // |e_phi|, rad
  double rotation_variance = 0.0;  // trace of the rotation block
};

void Require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("preintegration study: " + message);
}

// Samples of `seconds` at `rate`, or -1 when that is not a whole number.
int SamplesOf(double seconds, double rate) {
  const double n = seconds * rate;
  if (!std::isfinite(n) || std::abs(n - std::round(n)) > 1e-6) return -1;
  return static_cast<int>(std::lround(n));
}

double IntervalOf(const PreintegrationStudyOptions& o, double level) {
  return o.sweep == "interval" ? level : o.interval;
}
double DensityScaleOf(const PreintegrationStudyOptions& o, double level) {
  return o.sweep == "noise" ? level : o.density_scale;
}

ImuNoiseDensity Scaled(const ImuNoiseDensity& d, double s) {
  return {d.gyro_density * s, d.accel_density * s, d.gyro_random_walk * s,
          d.accel_random_walk * s};
}

std::vector<double> LevelsOf(const PreintegrationStudyOptions& o) {
  return o.levels.empty() ? DefaultPreintegrationLevels(o.sweep) : o.levels;
}

std::mt19937_64 JobRandom(std::uint64_t seed, int level_index, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed),
                    static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(level_index),
                    static_cast<std::uint32_t>(trial)};
  return std::mt19937_64(seq);
}

Eigen::Vector3d Normal3(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v(k) = normal(rng);
  return v;
}

ExtendedPoseBiasd StateOf(const SE23d& pose, const Eigen::Vector3d& gyro_bias,
                          const Eigen::Vector3d& accel_bias) {
  ExtendedPoseBiasd::Vectors v;
  v << pose.vector(se23::kVelocity), pose.vector(se23::kPosition), gyro_bias,
      accel_bias;
  return ExtendedPoseBiasd::FromUnitQuaternionAndVectors(pose.quaternion(), v);
}

double Nees(const Eigen::MatrixXd& covariance, const Eigen::VectorXd& e) {
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("preintegration study: covariance not positive definite");
  }
  return e.dot(llt.solve(e));
}

Trial RunTrial(const PreintegrationStudyOptions& o, int level_index, int trial_index) {
  const double level = LevelsOf(o)[level_index];
  const double interval = IntervalOf(o, level);
  const ImuNoiseDensity density =
      Scaled(NominalPreintegrationNoise(), DensityScaleOf(o, level));
  const int n = SamplesOf(interval, o.imu_rate);
  std::mt19937_64 rng = JobRandom(o.seed, level_index, trial_index);
  const std::uint64_t simulation_seed = rng();
  const int start_window = std::max(1, SamplesOf(kStartWindow, o.imu_rate));
  const int first =
      std::uniform_int_distribution<int>(0, start_window - 1)(rng);
  Eigen::Matrix<double, 6, 1> offset;
  offset << Normal3(rng), Normal3(rng);
  offset *= o.bias_offset;

  const bool discrete = o.truth == "discrete";
  ContinuousSimulationOptions sim;
  sim.duration = (first + n) / o.imu_rate;
  sim.imu_rate = o.imu_rate;
  sim.measurement_rate = o.imu_rate;
  sim.num_landmarks = 0;
  sim.noise_density = density;
  // The discrete truth draws its own noise on the noise-free samples.
  sim.noise_scale = (o.noise_free || discrete) ? 0.0 : 1.0;
  sim.seed = simulation_seed;
  const Dataset data = SimulateContinuous(sim);

  const ExtendedPoseBiasd& start = data.true_states[first];
  const Eigen::Vector3d bg_i = start.bias(epb::kGyro);
  const Eigen::Vector3d ba_i = start.bias(epb::kAccel);
  std::vector<ImuInput> samples(data.inputs.begin() + first,
                                data.inputs.begin() + first + n);
  ExtendedPoseBiasd x_i = start, x_j = data.true_states[first + n];
  if (discrete) {
    // True inputs: the noise-free samples plus the (constant) simulated
    // biases, held over each sample; the bias then walks by steps between
    // samples and the measured sample is true - bias + noise.
    ImuPreintegration exact(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                            density);
    const double scale = o.noise_free ? 0.0 : 1.0;
    Eigen::Vector3d bg = bg_i, ba = ba_i;
    for (ImuInput& s : samples) {
      const ImuInput truth{s.dt, s.gyro + bg_i, s.accel + ba_i};
      exact.Integrate(truth);
      s.gyro = truth.gyro - bg +
               scale * std::sqrt(density.GyroSampleVariance(s.dt)) * Normal3(rng);
      s.accel = truth.accel - ba +
                scale * std::sqrt(density.AccelSampleVariance(s.dt)) * Normal3(rng);
      bg += scale * std::sqrt(density.GyroBiasStepVariance(s.dt)) * Normal3(rng);
      ba += scale * std::sqrt(density.AccelBiasStepVariance(s.dt)) * Normal3(rng);
    }
    const SE23d pose_j =
        GravityAndDrift(PoseOf(start), exact.elapsed(), data.gravity) * exact.delta();
    x_j = StateOf(pose_j, bg, ba);
  }

  const Eigen::Vector3d bg_bar = bg_i + offset.head<3>();
  const Eigen::Vector3d ba_bar = ba_i + offset.tail<3>();
  ImuPreintegration invariant(bg_bar, ba_bar, density);
  ForsterPreintegration forster(bg_bar, ba_bar, density);
  for (const ImuInput& s : samples) {
    invariant.Integrate(s);
    forster.Integrate(s);
  }

  Trial out;
  const PreintegratedMotion motions[kNumPreintegrationForms] = {
      invariant.Motion(PreintegratedError::kLeftInvariant),
      invariant.Motion(PreintegratedError::kRightInvariant), forster.Motion()};
  const PreintegratedError errors[kNumPreintegrationForms] = {
      PreintegratedError::kLeftInvariant, PreintegratedError::kRightInvariant,
      PreintegratedError::kForster};
  const Matrix15 covariances[kNumPreintegrationForms] = {
      invariant.covariance(), invariant.LeftTangentCovariance(),
      forster.covariance()};
  for (int f = 0; f < kNumPreintegrationForms; ++f) {
    const PreintegratedImuFactor<Perturbation::kRight> factor(&motions[f], errors[f],
                                                              data.gravity);
    const Vector15 e = factor.Error(x_i, x_j, nullptr, nullptr);
    out.nees15[f] = (motions[f].sqrt_information * e).squaredNorm();
    out.nees9[f] = Nees(covariances[f].topLeftCorner<9, 9>(), e.head<9>());
    if (f == 0) {
      out.rotation_error = e.head<3>().norm();
      out.rotation_variance = covariances[f].topLeftCorner<3, 3>().trace();
    }
  }
  return out;
}

double Median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  }
  return m;
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// Two decimals, as the bands; small values (the noise-free runs) in %.3g.
std::string NeesText(double nees) {
  return Format(nees >= 1.0 ? "%.2f" : "%.3g", nees);
}

}  // namespace

ImuNoiseDensity NominalPreintegrationNoise() {
  return ContinuousSimulationOptions().noise_density;
}

const char* PreintegrationFormName(int form) {
  static const char* const kNames[kNumPreintegrationForms] = {"left", "right",
                                                              "forster"};
  return kNames[form];
}

std::vector<double> DefaultPreintegrationLevels(const std::string& sweep) {
  if (sweep == "noise") return {1, 3, 10, 30, 100};
  if (sweep == "interval") return {0.05, 0.1, 0.2, 0.5, 1.0};
  throw std::invalid_argument("preintegration study: sweep must be noise or interval, got '" +
                              sweep + "'");
}

void CheckPreintegrationStudyOptions(const PreintegrationStudyOptions& o) {
  Require(o.sweep == "noise" || o.sweep == "interval",
          "sweep must be noise or interval, got '" + o.sweep + "'");
  const std::vector<double> levels = LevelsOf(o);
  Require(o.truth == "continuous" || o.truth == "discrete",
          "truth must be continuous or discrete, got '" + o.truth + "'");
  Require(o.trials >= 1 && o.threads >= 1, "trials and threads must be >= 1");
  Require(std::isfinite(o.imu_rate) && o.imu_rate > 0, "imu_rate must be positive");
  Require(std::isfinite(o.bias_offset) && o.bias_offset >= 0,
          "bias offset must be >= 0 and finite");
  for (double level : levels) {
    Require(std::isfinite(level) && level > 0, "levels must be positive and finite");
  }
  const auto check_interval = [&](double t) {
    const int n = SamplesOf(t, o.imu_rate);
    Require(n >= 2 && t <= 100.0,
            "an interval must be a whole number of at least two samples and at "
            "most 100 s, got " + Format("%g", t) + " s");
  };
  const auto check_scale = [&](double s) {
    Require(std::isfinite(s) && s > 0 && s <= 1e4,
            "a noise scale must be positive and at most 1e4, got " + Format("%g", s));
  };
  if (o.sweep == "interval") {
    for (double level : levels) check_interval(level);
    check_scale(o.density_scale);
  } else {
    for (double level : levels) check_scale(level);
    check_interval(o.interval);
  }
}

void MeanNeesBand(int trials, int dof, double* low, double* high) {
  *low = ChiSquaredQuantile(trials * dof, 0.005) / trials;
  *high = ChiSquaredQuantile(trials * dof, 0.995) / trials;
}

std::vector<PreintegrationRow> RunPreintegrationStudy(
    const PreintegrationStudyOptions& options) {
  CheckPreintegrationStudyOptions(options);
  const std::vector<double> levels = LevelsOf(options);
  const int trials = options.trials;
  const size_t jobs = levels.size() * static_cast<size_t>(trials);
  std::vector<Trial> results(jobs);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex mutex;
  const auto work = [&] {
    for (size_t job = next++; job < jobs; job = next++) {
      if (failed.load()) return;
      try {
        results[job] = RunTrial(options, static_cast<int>(job / trials),
                                static_cast<int>(job % trials));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failed.exchange(true)) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < options.threads; ++t) pool.emplace_back(work);
  } catch (...) {
    // A thread that could not start: the started ones finish first.
    failed = true;
    for (std::thread& t : pool) t.join();
    throw;
  }
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  double band9_low, band9_high, band15_low, band15_high;
  MeanNeesBand(trials, 9, &band9_low, &band9_high);
  MeanNeesBand(trials, 15, &band15_low, &band15_high);
  const double q9 = ChiSquaredQuantile(9, 0.99);
  const double q15 = ChiSquaredQuantile(15, 0.99);
  std::vector<PreintegrationRow> rows;
  for (size_t l = 0; l < levels.size(); ++l) {
    double squared_rotation = 0.0, rotation_variance = 0.0;
    for (int t = 0; t < trials; ++t) {
      const Trial& r = results[l * trials + t];
      squared_rotation += r.rotation_error * r.rotation_error;
      rotation_variance += r.rotation_variance;
    }
    for (int f = 0; f < kNumPreintegrationForms; ++f) {
      PreintegrationRow row;
      row.sweep = options.sweep;
      row.level_index = static_cast<int>(l);
      row.level = levels[l];
      row.interval = IntervalOf(options, levels[l]);
      row.density_scale = DensityScaleOf(options, levels[l]);
      row.form = PreintegrationFormName(f);
      row.trials = trials;
      std::vector<double> nees9, nees15;
      for (int t = 0; t < trials; ++t) {
        nees9.push_back(results[l * trials + t].nees9[f]);
        nees15.push_back(results[l * trials + t].nees15[f]);
      }
      double sum9 = 0.0, sum15 = 0.0;
      int above9 = 0, above15 = 0;
      for (int t = 0; t < trials; ++t) {
        sum9 += nees9[t];
        sum15 += nees15[t];
        above9 += nees9[t] > q9;
        above15 += nees15[t] > q15;
      }
      row.mean_nees9 = sum9 / trials;
      row.median_nees9 = Median(nees9);
      row.band9_low = band9_low;
      row.band9_high = band9_high;
      row.above9 = static_cast<double>(above9) / trials;
      row.mean_nees15 = sum15 / trials;
      row.median_nees15 = Median(nees15);
      row.band15_low = band15_low;
      row.band15_high = band15_high;
      row.above15 = static_cast<double>(above15) / trials;
      row.rotation_error_rms = std::sqrt(squared_rotation / trials);
      row.rotation_sigma = std::sqrt(rotation_variance / trials);
      rows.push_back(row);
    }
  }
  return rows;
}

std::string PreintegrationCsv(const std::vector<PreintegrationRow>& rows) {
  std::ostringstream out;
  out << "sweep,level_index,level,interval,density_scale,formulation,trials,"
         "mean_nees9,median_nees9,band9_low,band9_high,above9,"
         "mean_nees15,median_nees15,band15_low,band15_high,above15,"
         "rotation_error_rms,rotation_sigma\n";
  char line[512];
  for (const PreintegrationRow& r : rows) {
    std::snprintf(line, sizeof line,
                  "%s,%d,%.17g,%.17g,%.17g,%s,%d,%.9g,%.9g,%.9g,%.9g,%.6g,"
                  "%.9g,%.9g,%.9g,%.9g,%.6g,%.9g,%.9g\n",
                  r.sweep.c_str(), r.level_index, r.level, r.interval,
                  r.density_scale, r.form.c_str(), r.trials, r.mean_nees9,
                  r.median_nees9, r.band9_low, r.band9_high, r.above9,
                  r.mean_nees15, r.median_nees15, r.band15_low, r.band15_high,
                  r.above15, r.rotation_error_rms, r.rotation_sigma);
    out << line;
  }
  return out.str();
}

std::string PreintegrationTable(const std::vector<PreintegrationRow>& rows) {
  std::ostringstream out;
  out << "| level | formulation | mean NEES 9 | band 9 (99%) | > q99(9) | "
         "mean NEES 15 | band 15 (99%) | > q99(15) | median 9 / 15 | "
         "rotation error RMS / predicted (rad) |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const PreintegrationRow& r : rows) {
    const std::string level = r.sweep == "noise" ? Format("x%g", r.level)
                                                 : Format("%g s", r.level);
    const std::string inside9 =
        r.mean_nees9 >= r.band9_low && r.mean_nees9 <= r.band9_high ? "" : " *";
    const std::string inside15 =
        r.mean_nees15 >= r.band15_low && r.mean_nees15 <= r.band15_high ? "" : " *";
    std::snprintf(line, sizeof line,
                  "| %s | %s | %s%s | %.2f-%.2f | %.1f%% | %s%s | %.2f-%.2f | "
                  "%.1f%% | %s / %s | %.3g / %.3g |\n",
                  level.c_str(), r.form.c_str(), NeesText(r.mean_nees9).c_str(),
                  inside9.c_str(), r.band9_low, r.band9_high, 100.0 * r.above9,
                  NeesText(r.mean_nees15).c_str(), inside15.c_str(), r.band15_low,
                  r.band15_high, 100.0 * r.above15,
                  NeesText(r.median_nees9).c_str(),
                  NeesText(r.median_nees15).c_str(),
                  r.rotation_error_rms, r.rotation_sigma);
    out << line;
  }
  out << "\n(* : mean outside its band)\n";
  return out.str();
}

std::string DescribePreintegrationStudy(const PreintegrationStudyOptions& o) {
  std::ostringstream out;
  out << "sweep " << o.sweep << ", " << o.trials << " trials per level, seed "
      << o.seed << ", "
      << (o.sweep == "noise" ? "interval " + Format("%g", o.interval) + " s"
                             : "noise x" + Format("%g", o.density_scale))
      << " (nominal densities gyro 0.005 rad/s/sqrt(Hz), accel 0.005 m/s^2/sqrt(Hz), "
         "walks 0.0005), "
      << Format("%g", o.imu_rate) << " Hz, truth " << o.truth
      << (o.noise_free ? ", noise-free samples" : "")
      << ", bias offset sigma " << Format("%g", o.bias_offset);
  return out.str();
}

}  // namespace lieslam::imu
