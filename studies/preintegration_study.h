// Consistency of the three preintegrated errors of the keyframe factor
// (lieslam/factors/preintegrated_imu_factor.h: left-invariant,
// right-invariant, Forster; docs/THEORY.md section 11) against the truth of
// the continuous simulator (lieslam/imu/continuous_simulator.h), the question
// of Brossard, Barrau, Chauchat, Bonnabel (T-RO 2021) and Delama, Fornasier,
// Mahony, Weiss (RA-L 2025): is the invariant preintegration more consistent
// than Forster's as the noise and the keyframe interval grow?
//
// A trial is one keyframe interval of `interval` seconds at 100 Hz. Its seed
// comes from (seed, level, trial) alone, so its figures do not depend on the
// thread count. It simulates a fresh continuous run (its own initial biases,
// bias walks and sample noise, noise densities the default datasheet's times
// the level's scale) whose interval starts at a drawn sample in the first
// 10 s (the attitude and the body rate differ from trial to trial), and
// preintegrates the interval's samples at the TRUE biases of keyframe i (plus,
// with bias_offset > 0, a drawn offset that the factor's first-order
// correction then has to undo). The errors are evaluated at the true states
// i and j:
//   NEES 15 = |S [e; b_j - b_i]|^2 with S = Motion().sqrt_information,
//   NEES 9  = e^T Sigma_9^{-1} e with Sigma_9 the marginal 9 x 9 block of the
//             motion error's covariance (left: covariance(), right:
//             LeftTangentCovariance(), Forster: covariance()).
// For a consistent formulation NEES d is chi-squared(d): the mean of N draws
// lies in [q(N d, 0.005), q(N d, 0.995)] / N with 99% probability, and 1% of
// the draws lie above q(d, 0.99).
//
// truth "discrete" replaces the continuous truth by the preintegration's own
// model: the true inputs are the noise-free samples held constant over each
// sample, integrated exactly (ImuPreintegration at zero bias), with sample
// noise and a piecewise-constant bias walk drawn here. The invariant form's
// propagation is then exact up to the first order in the noise, so it
// separates the noise propagation from the discretization of the
// continuous truth. noise_free keeps the covariance at the level's densities
// but draws no noise (no sample noise, no bias walk): the NEES then measures
// the pure discretization error against the covariance.
#ifndef LIESLAM_STUDIES_PREINTEGRATION_STUDY_H_
#define LIESLAM_STUDIES_PREINTEGRATION_STUDY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lieslam/models/imu_noise_density.h"

namespace lieslam::imu {

// The continuous simulator's default datasheet noise (0.005 rad/s/sqrt(Hz),
// 0.005 m/s^2/sqrt(Hz), walks 0.0005), which the noise levels scale.
ImuNoiseDensity NominalPreintegrationNoise();

// The formulations in row order: "left", "right", "forster".
constexpr int kNumPreintegrationForms = 3;
const char* PreintegrationFormName(int form);

struct PreintegrationStudyOptions {
  // "noise": levels scale the nominal densities (data and covariance) at
  // `interval`; "interval": levels are keyframe intervals (s) at
  // `density_scale`.
  std::string sweep = "noise";
  // Empty: DefaultPreintegrationLevels(sweep).
  std::vector<double> levels;
  double interval = 0.5;       // s, the noise sweep's interval
  double density_scale = 1.0;  // the interval sweep's noise, x nominal
  // Draw no noise (the covariance keeps the level's densities).
  bool noise_free = false;
  std::string truth = "continuous";  // "continuous" | "discrete"
  // Standard deviation per axis (rad/s for the gyro, m/s^2 for the
  // accelerometer) of the drawn offset of the linearization bias from the
  // true bias at keyframe i; 0: preintegrate at the true bias.
  double bias_offset = 0.0;
  double imu_rate = 100.0;  // Hz
  int trials = 500;
  std::uint64_t seed = 1;
  int threads = 1;
};

// noise: 1, 3, 10, 30, 100; interval: 0.05, 0.1, 0.2, 0.5, 1.0 s. Throws
// std::invalid_argument for another sweep.
std::vector<double> DefaultPreintegrationLevels(const std::string& sweep);

// Throws std::invalid_argument (one line) for options no study runs with: an
// unknown sweep or truth, trials or threads < 1, levels not positive and
// finite, an interval (level or option) shorter than two samples or not a
// whole number of samples, a negative bias offset.
void CheckPreintegrationStudyOptions(const PreintegrationStudyOptions& options);

// One row per (level, formulation), level-major.
struct PreintegrationRow {
  std::string sweep;
  int level_index = 0;
  double level = 0.0;
  double interval = 0.0;       // s
  double density_scale = 0.0;  // x nominal
  std::string form;
  int trials = 0;
  // NEES of the 9-dof motion error and of the 15-dof residual: mean, median,
  // the 99% band of the mean of `trials` chi-squared draws, and the share of
  // trials above the 99% chi-squared quantile.
  double mean_nees9 = 0.0, median_nees9 = 0.0, band9_low = 0.0,
         band9_high = 0.0, above9 = 0.0;
  double mean_nees15 = 0.0, median_nees15 = 0.0, band15_low = 0.0,
         band15_high = 0.0, above15 = 0.0;
  // The level's actual and predicted size of the rotation error: RMS over
  // the trials of |e_phi| (left-invariant error at the truth) and
  // sqrt(mean trace of the rotation block of the covariance).
  double rotation_error_rms = 0.0;  // rad
  double rotation_sigma = 0.0;      // rad
};

// Runs every (level, trial) on options.threads threads; throws as
// CheckPreintegrationStudyOptions.
std::vector<PreintegrationRow> RunPreintegrationStudy(
    const PreintegrationStudyOptions& options);

// [q(n dof, 0.005), q(n dof, 0.995)] / n.
void MeanNeesBand(int trials, int dof, double* low, double* high);

// CSV with a header line: the fields of PreintegrationRow in order.
std::string PreintegrationCsv(const std::vector<PreintegrationRow>& rows);
// A Markdown table: level, formulation, the NEES columns, the rotation error.
std::string PreintegrationTable(const std::vector<PreintegrationRow>& rows);
// One line naming the options (sweep, trials, seed, interval or noise,
// truth, noise_free, bias offset).
std::string DescribePreintegrationStudy(const PreintegrationStudyOptions& options);

}  // namespace lieslam::imu

#endif  // LIESLAM_STUDIES_PREINTEGRATION_STUDY_H_
