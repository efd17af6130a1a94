#include "lieslam/filter/stereo_filter.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "lieslam/solver/chi_squared.h"

namespace lieslam::filter {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using gyro_velocity::Dataset;
using gyro_velocity::StereoMeasurement;

StereoFilter ParseStereoFilter(const std::string& name) {
  for (StereoFilter filter : kStereoFilters) {
    if (name == StereoFilterName(filter)) return filter;
  }
  throw std::invalid_argument(
      "--filter must be mekf-c, riekf-c, mekf-rl or riekf-rl on a gyro_velocity "
      "log, got '" + name + "'");
}

const char* StereoFilterName(StereoFilter filter) {
  switch (filter) {
    case StereoFilter::kMekfC:
      return "mekf-c";
    case StereoFilter::kRiekfC:
      return "riekf-c";
    case StereoFilter::kMekfRl:
      return "mekf-rl";
    case StereoFilter::kRiekfRl:
      return "riekf-rl";
  }
  return "";
}

const char* StereoFilterLabel(StereoFilter filter) {
  switch (filter) {
    case StereoFilter::kMekfC:
      return "MEKF-C";
    case StereoFilter::kRiekfC:
      return "RIEKF-C";
    case StereoFilter::kMekfRl:
      return "MEKF-RL";
    case StereoFilter::kRiekfRl:
      return "RIEKF-RL";
  }
  return "";
}

FilterKind KindOf(StereoFilter filter) {
  return filter == StereoFilter::kMekfC || filter == StereoFilter::kMekfRl
             ? FilterKind::kMultiplicative
             : FilterKind::kRightInvariant;
}

bool UsesPseudoMeasurements(StereoFilter filter) {
  return filter == StereoFilter::kMekfRl || filter == StereoFilter::kRiekfRl;
}

namespace {

void RequireMap(const Dataset& data) {
  if (data.known_landmarks.empty()) {
    throw std::invalid_argument(
        "the filters need the log's surveyed landmarks (landmark records) as "
        "their map");
  }
}

}  // namespace

PseudoMeasurementNoise EstimatePseudoMeasurementNoise(const Dataset& data) {
  RequireMap(data);
  if (!data.has_truth()) {
    throw std::invalid_argument(
        "the pseudo-measurement noise is estimated against the ground truth, "
        "and the log has no true_pose");
  }
  // Two passes (mean, then centred second moments): exact to rounding for
  // millimetre noise on metre-sized vectors.
  std::vector<Vector3d> noise;
  noise.reserve(data.measurements.size());
  for (const StereoMeasurement& m : data.measurements) {
    Vector3d point;
    if (!PseudoMeasurement(data.camera, m.pixels, &point)) continue;
    const SE3d& truth = data.true_poses[m.pose];
    noise.push_back(point - truth.Inverse().Act(data.known_landmarks[m.landmark]));
  }
  if (noise.size() < 2) {
    throw std::invalid_argument(
        "the pseudo-measurement noise needs at least two stereo measurements "
        "with positive disparity");
  }
  PseudoMeasurementNoise out;
  out.count = static_cast<int>(noise.size());
  for (const Vector3d& nu : noise) out.mean += nu / out.count;
  out.covariance.setZero();
  for (const Vector3d& nu : noise) {
    out.covariance += (nu - out.mean) * (nu - out.mean).transpose();
  }
  out.covariance /= out.count - 1;
  return out;
}

Matrix6 PoseAxesCovarianceToError(FilterKind kind, const SE3d& estimate,
                                  const Matrix6& pose_axes_covariance) {
  const Matrix6 from_axes = ErrorToPoseAxes(kind, estimate).inverse();
  return from_axes * pose_axes_covariance * from_axes.transpose();
}

PseudoNoise ParsePseudoNoise(const std::string& name) {
  if (name == "estimated") return PseudoNoise::kEstimated;
  if (name == "first_order") return PseudoNoise::kFirstOrder;
  throw std::invalid_argument("--pseudo_noise must be estimated or first_order, got '" +
                              name + "'");
}

StereoFilterOptions GaugeStart(const Dataset& data,
                               const gyro_velocity::Window& window,
                               StereoFilter filter, PseudoNoise pseudo_noise) {
  const Prior<SE3d> gauge = gyro_velocity::GaugePrior(data, window);
  StereoFilterOptions options;
  options.filter = filter;
  options.window = window;
  options.initial = gauge.mean;
  // The prior's error Log(T^-1 mean) is the LIEKF's.
  const Matrix6 to_axes = ErrorToPoseAxes(FilterKind::kLeftInvariant, gauge.mean);
  options.initial_covariance = PoseAxesCovarianceToError(
      KindOf(filter), gauge.mean,
      to_axes * gauge.sigma.cwiseAbs2().asDiagonal() * to_axes.transpose());
  options.pseudo_noise = pseudo_noise;
  if (UsesPseudoMeasurements(filter) && pseudo_noise == PseudoNoise::kEstimated) {
    options.pseudo_covariance = EstimatePseudoMeasurementNoise(data).covariance;
  }
  return options;
}

StereoFilterRun RunStereoFilter(const Dataset& data,
                                const StereoFilterOptions& options) {
  RequireMap(data);
  if (options.nees && !data.has_truth()) {
    throw std::invalid_argument("the NEES needs the log's ground truth");
  }
  const double nees_low = options.nees ? ChiSquaredQuantile(6, 0.005) : 0.0;
  const double nees_high = options.nees ? ChiSquaredQuantile(6, 0.995) : 0.0;
  int nees_in_band = 0;
  const gyro_velocity::Window& window = options.window;
  if (window.first < 0 || window.last < window.first || window.last >= data.num_poses()) {
    throw std::invalid_argument(
        "RunStereoFilter: options.window must be a resolved window of the log "
        "(gyro_velocity::ResolveWindow)");
  }
  const FilterKind kind = KindOf(options.filter);
  const bool pseudo = UsesPseudoMeasurements(options.filter);
  Se3Filter filter(kind, options.initial, options.initial_covariance);
  StereoFilterRun run;
  run.estimates.reserve(window.last - window.first + 1);
  run.sigmas.reserve(window.last - window.first + 1);
  // One pose's measurements, gathered into buffers sized once for the most
  // a pose can have (one per landmark and more only for repeated sightings).
  const gyro_velocity::MeasurementRange range = gyro_velocity::MeasurementsOf(data, window);
  size_t most = 0;
  for (auto it = range.begin(); it != range.end();) {
    auto end = it;
    while (end != range.end() && end->pose == it->pose) ++end;
    most = std::max<size_t>(most, end - it);
    it = end;
  }
  std::vector<Vector3d> landmarks(most), points(most);
  std::vector<Vector4d> pixels(most);
  const bool first_order = options.pseudo_noise == PseudoNoise::kFirstOrder;
  std::vector<Matrix3d> covariances(first_order ? most : 0);
  Eigen::Matrix<double, 3, 4> jacobian;
  auto next = range.begin();
  for (int k = window.first; k <= window.last; ++k) {
    if (k > window.first) {
      const gyro_velocity::Input& input = data.inputs[k - 1];
      Vector6 u;
      u << input.gyro, input.velocity;
      filter.Predict(u, input.dt, data.input_variances);
    }
    int count = 0;
    for (; next != range.end() && next->pose == k; ++next) {
      const Vector3d& landmark = data.known_landmarks[next->landmark];
      if (pseudo) {
        if (!PseudoMeasurement(data.camera, next->pixels, &points[count],
                               first_order ? &jacobian : nullptr)) {
          ++run.rejected.non_positive_disparity;
          continue;
        }
        if (first_order) {
          covariances[count] =
              jacobian * data.pixel_variances.asDiagonal() * jacobian.transpose();
        }
      } else {
        pixels[count] = next->pixels;
      }
      landmarks[count++] = landmark;
    }
    if (count > 0) {
      const int rejected_before = run.rejected.total();
      if (pseudo) {
        if (first_order) {
          filter.UpdateLandmarks(landmarks.data(), points.data(), count,
                                 covariances.data());
        } else {
          filter.UpdateLandmarks(landmarks.data(), points.data(), count,
                                 options.pseudo_covariance);
        }
      } else {
        filter.UpdateStereo(data.camera, landmarks.data(), pixels.data(), count,
                            data.pixel_variances, &run.rejected);
      }
      const int used = count - (run.rejected.total() - rejected_before);
      run.measurements += used;
      if (used > 0) {
        ++run.corrections;
        if (options.nees) {
          const Vector6 e = ErrorOf(kind, filter.estimate(), data.true_poses[k]);
          const double nees = e.dot(filter.covariance().llt().solve(e));
          if (nees >= nees_low && nees <= nees_high) ++nees_in_band;
        }
      }
    }
    run.estimates.push_back(filter.estimate());
    const Matrix6 to_axes = ErrorToPoseAxes(kind, filter.estimate());
    run.sigmas.push_back(
        (to_axes * filter.covariance() * to_axes.transpose()).diagonal().cwiseSqrt());
  }
  if (options.nees && run.corrections > 0) {
    run.nees_inside = static_cast<double>(nees_in_band) / run.corrections;
  }
  return run;
}

}  // namespace lieslam::filter
