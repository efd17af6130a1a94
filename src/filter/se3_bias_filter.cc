#include "lieslam/filter/se3_bias_filter.h"

#include <stdexcept>

#include "lieslam/lie/rotation_math.h"
#include "src/filter/information_update.h"

namespace lieslam::filter {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using rotation::ExpQuaternion;

void RequireBiasKind(FilterKind kind) {
  if (kind == FilterKind::kLeftInvariant) {
    throw std::invalid_argument(
        "bias estimation: the RIEKF on G1 or the MEKF, not the LIEKF");
  }
}

// u_hat = [u1 + beta_hat; u2].
Vector6 CorrectedInput(const Vector6& u, const Vector3d& bias) {
  Vector6 corrected = u;
  corrected.head<3>() += bias;
  return corrected;
}

}  // namespace

Vector9 BiasErrorOf(FilterKind kind, const BiasedPose& estimate,
                    const BiasedPose& truth) {
  RequireBiasKind(kind);
  Vector9 e;
  e.head<6>() = ErrorOf(kind, estimate.pose, truth.pose);
  e.tail<3>() = kind == FilterKind::kRightInvariant
                    ? Vector3d(estimate.gyro_bias - truth.gyro_bias)
                    : Vector3d(truth.gyro_bias - estimate.gyro_bias);
  return e;
}

BiasedPose BiasEstimateWithError(FilterKind kind, const BiasedPose& truth,
                                 const Vector9& error) {
  RequireBiasKind(kind);
  const double sign = kind == FilterKind::kRightInvariant ? 1.0 : -1.0;
  return {EstimateWithError(kind, truth.pose, error.head<6>()),
          truth.gyro_bias + sign * error.tail<3>()};
}

BiasedPose BiasTruthWithError(FilterKind kind, const BiasedPose& estimate,
                              const Vector9& error) {
  RequireBiasKind(kind);
  const double sign = kind == FilterKind::kRightInvariant ? 1.0 : -1.0;
  return {TruthWithError(kind, estimate.pose, error.head<6>()),
          estimate.gyro_bias - sign * error.tail<3>()};
}

BiasedPose BiasCorrected(FilterKind kind, const BiasedPose& predicted,
                         const Vector9& d) {
  RequireBiasKind(kind);
  // Removing d_beta from e_beta: beta_hat - beta (RIEKF) falls by d_beta when
  // beta_hat does; beta - beta_hat (MEKF) when beta_hat rises.
  const double sign = kind == FilterKind::kRightInvariant ? -1.0 : 1.0;
  return {Corrected(kind, predicted.pose, d.head<6>()),
          predicted.gyro_bias + sign * d.tail<3>()};
}

BiasProcessJacobians BiasProcessJacobiansOf(FilterKind kind,
                                            const BiasedPose& estimate,
                                            const Vector6& u, double dt) {
  RequireBiasKind(kind);
  const Vector6 step = dt * CorrectedInput(u, estimate.gyro_bias);
  BiasProcessJacobians j;
  j.F.setIdentity();
  j.L.setZero();
  if (kind == FilterKind::kRightInvariant) {
    const Matrix6 g = estimate.pose.Adjoint() * SE3d::Jl(step);
    j.F.topRightCorner<6, 3>() = dt * g.leftCols<3>();
    j.L.topLeftCorner<6, 6>() = -dt * g;
    j.L.bottomRightCorner<3, 3>() = -dt * Matrix3d::Identity();
  } else {
    const Matrix3d c = estimate.pose.rotation();
    const Matrix3d c_next =
        c * ExpQuaternion(Vector3d(step.head<3>())).toRotationMatrix();
    const Matrix6 g = MekfFrame(c_next) * SE3d::Jr(step);
    j.F.topLeftCorner<6, 6>() =
        MekfFrame(c_next) * SE3d::Exp(-step).Adjoint() * MekfFrame(c).transpose();
    j.F.topRightCorner<6, 3>() = dt * g.leftCols<3>();
    j.L.topLeftCorner<6, 6>() = dt * g;
    j.L.bottomRightCorner<3, 3>() = dt * Matrix3d::Identity();
  }
  return j;
}

Matrix39 BiasLandmarkH(FilterKind kind, const BiasedPose& predicted,
                       const Vector3d& landmark) {
  RequireBiasKind(kind);
  Matrix39 h = Matrix39::Zero();
  h.leftCols<6>() = LandmarkJacobians(kind, predicted.pose, landmark).H;
  return h;
}

Se3BiasFilter::Se3BiasFilter(FilterKind kind, const BiasedPose& initial,
                             const Matrix9& covariance)
    : kind_(kind), estimate_(initial), covariance_(covariance) {
  RequireBiasKind(kind);
}

void Se3BiasFilter::Predict(const Vector6& u, double dt,
                            const Vector9& input_variances) {
  const BiasProcessJacobians j = BiasProcessJacobiansOf(kind_, estimate_, u, dt);
  covariance_ = j.F * covariance_ * j.F.transpose() +
                j.L * input_variances.asDiagonal() * j.L.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
  estimate_.pose =
      estimate_.pose * SE3d::Exp(dt * CorrectedInput(u, estimate_.gyro_bias));
}

void Se3BiasFilter::UpdateLandmarks(const Vector3d* landmarks,
                                    const Vector3d* measurements, int count,
                                    const Matrix3d& r) {
  Matrix9 information = Matrix9::Zero();
  Vector9 weighted = Vector9::Zero();
  for (int i = 0; i < count; ++i) {
    const MeasurementJacobians j = LandmarkJacobians(kind_, estimate_.pose, landmarks[i]);
    Matrix39 h = Matrix39::Zero();
    h.leftCols<6>() = j.H;
    const Matrix3d& m = j.M;
    const Matrix3d weight = (m * r * m.transpose()).inverse();
    information += h.transpose() * weight * h;
    weighted += h.transpose() * weight *
                LandmarkInnovation(kind_, estimate_.pose, landmarks[i], measurements[i]);
  }
  estimate_ = BiasCorrected(kind_, estimate_,
                            InformationUpdate<9>(information, weighted, &covariance_));
}

}  // namespace lieslam::filter
