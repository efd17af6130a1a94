// The four filters of thesis Section 4.2 on the gyro + velocity + stereo
// model (lieslam/gyro_velocity/dataset.h: `lieslam slam`'s logs, Starry
// Night among them), run forward over a window of a log:
//   MEKF-C, RIEKF-C    the stereo pixels through the camera model (4.14),
//                      standard innovation, H of (4.16) / (4.17)
//                      (Se3Filter::UpdateStereo);
//   MEKF-RL, RIEKF-RL  each stereo measurement turned into the
//                      relative-landmark pseudo-measurement h(y) of Section
//                      4.2.3 (PseudoMeasurement) and used as the landmark
//                      measurement of Section 4.1 (Se3Filter::UpdateLandmarks)
//                      with one covariance R for all of them, estimated from
//                      the ground truth as the thesis does
//                      (EstimatePseudoMeasurementNoise), or with each one's
//                      first-order covariance (PseudoNoise::kFirstOrder).
// The filters use the log's surveyed landmarks as their map.
//
// A pass: the estimate starts at the window's first pose, is corrected with
// that pose's measurements, then for each later pose predicted with the
// input that leads to it (Se3Filter::Predict, the log's per-sample input
// variances) and corrected with its measurements, all of one pose in one
// stacked update.
#ifndef LIESLAM_FILTER_STEREO_FILTER_H_
#define LIESLAM_FILTER_STEREO_FILTER_H_

#include <string>
#include <vector>

#include "lieslam/filter/se3_filter.h"
#include "lieslam/gyro_velocity/batch_slam.h"

namespace lieslam::filter {

enum class StereoFilter { kMekfC, kRiekfC, kMekfRl, kRiekfRl };
constexpr StereoFilter kStereoFilters[] = {StereoFilter::kMekfC, StereoFilter::kRiekfC,
                                           StereoFilter::kMekfRl, StereoFilter::kRiekfRl};
// "mekf-c" | "riekf-c" | "mekf-rl" | "riekf-rl"; std::invalid_argument
// otherwise.
StereoFilter ParseStereoFilter(const std::string& name);
const char* StereoFilterName(StereoFilter filter);
// The thesis's label: "MEKF-C", "RIEKF-C", "MEKF-RL", "RIEKF-RL".
const char* StereoFilterLabel(StereoFilter filter);
FilterKind KindOf(StereoFilter filter);
bool UsesPseudoMeasurements(StereoFilter filter);

// The statistics of the pseudo-measurement noise nu = h(y) - C^T (p - r)
// (the thesis's upsilon - upsilon_hat, (4.18) at the true pose) over every
// stereo measurement of the log with positive disparity: sample mean and
// sample covariance (divisor count - 1).
struct PseudoMeasurementNoise {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int count = 0;
};
// Throws std::invalid_argument without ground truth, surveyed landmarks or
// at least two triangulable measurements.
PseudoMeasurementNoise EstimatePseudoMeasurementNoise(
    const gyro_velocity::Dataset& data);

// A covariance of the pose-axes error (ErrorToPoseAxes: attitude about the
// body axes, position along the world axes; the MEKF's error) as the
// covariance of `kind`'s error at `estimate`, to first order:
// G^-1 P G^-T with G = ErrorToPoseAxes(kind, estimate). The starts of the
// four filters from one estimate then describe the same uncertainty.
Matrix6 PoseAxesCovarianceToError(FilterKind kind, const SE3d& estimate,
                                  const Matrix6& pose_axes_covariance);

enum class PseudoNoise { kEstimated, kFirstOrder };
// "estimated" | "first_order"; std::invalid_argument otherwise.
PseudoNoise ParsePseudoNoise(const std::string& name);

struct StereoFilterOptions {
  StereoFilter filter = StereoFilter::kRiekfC;
  // Resolved (gyro_velocity::ResolveWindow).
  gyro_velocity::Window window;
  SE3d initial;
  // Of the filter's own error at the first pose (Se3Filter).
  Matrix6 initial_covariance = Matrix6::Identity();
  // The RL filters' measurement covariance: `pseudo_covariance` for all
  // (the thesis's R, estimated against the truth), or each measurement's
  // first-order J diag(pixel variances) J^T, J = dh/dy (needs no truth).
  PseudoNoise pseudo_noise = PseudoNoise::kEstimated;
  Eigen::Matrix3d pseudo_covariance = Eigen::Matrix3d::Identity();
  // Check the NEES against the ground truth (StereoFilterRun::nees_inside).
  bool nees = false;
};

// The start of a pass over `window` from the log's gauge
// (gyro_velocity::GaugePrior: the true first pose when the log has truth,
// with the prior's sigmas, mapped to the filter's error to first order), and
// for the RL filters with kEstimated R from EstimatePseudoMeasurementNoise
// (which needs ground truth).
StereoFilterOptions GaugeStart(const gyro_velocity::Dataset& data,
                               const gyro_velocity::Window& window,
                               StereoFilter filter,
                               PseudoNoise pseudo_noise = PseudoNoise::kEstimated);

struct StereoFilterRun {
  // One per pose of the window, after its correction.
  std::vector<SE3d> estimates;
  // Per pose in the pose axes (ErrorToPoseAxes), as `slam` writes them.
  std::vector<Vector6> sigmas;
  StereoRejections rejected;
  int corrections = 0;  // poses with at least one measurement used
  int measurements = 0;  // measurements used
  // With options.nees: the share of corrected poses whose NEES
  // e^T P^-1 e (e = ErrorOf(kind, estimate, truth)) lies inside the
  // two-sided 99% chi-squared band of 6 degrees of freedom.
  double nees_inside = 0.0;
};

// Throws std::invalid_argument when the log has no surveyed landmarks, for
// options.nees without ground truth, or an unresolved window.
StereoFilterRun RunStereoFilter(const gyro_velocity::Dataset& data,
                                const StereoFilterOptions& options);

}  // namespace lieslam::filter

#endif  // LIESLAM_FILTER_STEREO_FILTER_H_
