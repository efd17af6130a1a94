#include "lieslam/filter/se3_filter.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "lieslam/lie/pose_axes.h"
#include "lieslam/lie/rotation_math.h"
#include "src/filter/information_update.h"

namespace lieslam::filter {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using rotation::ExpQuaternion;
using rotation::LogQuaternion;
using rotation::Skew;

SE3d Pose(const Eigen::Quaterniond& q, const Vector3d& r) {
  return SE3d::FromUnitQuaternionAndVectors(q.normalized(), r);
}

void RequireKind(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

const char* FilterKindName(FilterKind kind) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return "liekf";
    case FilterKind::kRightInvariant:
      return "riekf";
    case FilterKind::kMultiplicative:
      return "mekf";
  }
  return "";
}

Vector6 ErrorOf(FilterKind kind, const SE3d& estimate, const SE3d& truth) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return SE3d(truth.Inverse() * estimate).Log();
    case FilterKind::kRightInvariant:
      return SE3d(estimate * truth.Inverse()).Log();
    case FilterKind::kMultiplicative: {
      Vector6 e;
      e.head<3>() =
          LogQuaternion(Eigen::Quaterniond(estimate.quaternion().conjugate() *
                                           truth.quaternion()));
      e.tail<3>() = truth.vector(0) - estimate.vector(0);
      return e;
    }
  }
  return Vector6::Zero();
}

SE3d EstimateWithError(FilterKind kind, const SE3d& truth, const Vector6& error) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return truth * SE3d::Exp(error);
    case FilterKind::kRightInvariant:
      return SE3d::Exp(error) * truth;
    case FilterKind::kMultiplicative:
      return Pose(truth.quaternion() *
                      ExpQuaternion(Vector3d(-error.head<3>())),
                  truth.vector(0) - error.tail<3>());
  }
  return truth;
}

SE3d TruthWithError(FilterKind kind, const SE3d& estimate, const Vector6& error) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return estimate * SE3d::Exp(-error);
    case FilterKind::kRightInvariant:
      return SE3d::Exp(-error) * estimate;
    case FilterKind::kMultiplicative:
      return Pose(estimate.quaternion() * ExpQuaternion(Vector3d(error.head<3>())),
                  estimate.vector(0) + error.tail<3>());
  }
  return estimate;
}

SE3d Corrected(FilterKind kind, const SE3d& predicted, const Vector6& d) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return predicted * SE3d::Exp(-d);
    case FilterKind::kRightInvariant:
      return SE3d::Exp(-d) * predicted;
    case FilterKind::kMultiplicative:
      return Pose(predicted.quaternion() * ExpQuaternion(Vector3d(d.head<3>())),
                  predicted.vector(0) + d.tail<3>());
  }
  return predicted;
}

Matrix6 ErrorToPoseAxes(FilterKind kind, const SE3d& estimate) {
  switch (kind) {
    case FilterKind::kLeftInvariant:
      return -TangentToPoseAxes(estimate, Perturbation::kRight);
    case FilterKind::kRightInvariant:
      return -TangentToPoseAxes(estimate, Perturbation::kLeft);
    case FilterKind::kMultiplicative:
      return Matrix6::Identity();
  }
  return Matrix6::Identity();
}

ProcessJacobians ProcessJacobiansOf(FilterKind kind, const SE3d& estimate,
                                    const Vector6& u, double dt) {
  const Vector6 step = dt * u;
  ProcessJacobians j;
  switch (kind) {
    case FilterKind::kLeftInvariant:
      j.F = SE3d::Exp(-step).Adjoint();
      j.L = -dt * SE3d::Jr(step);
      break;
    case FilterKind::kRightInvariant:
      j.F = Matrix6::Identity();
      j.L = -dt * estimate.Adjoint() * SE3d::Jl(step);
      break;
    case FilterKind::kMultiplicative: {
      const Matrix3d c = estimate.rotation();
      const Matrix3d c_next =
          c * ExpQuaternion(Vector3d(step.head<3>())).toRotationMatrix();
      j.F = MekfFrame(c_next) * SE3d::Exp(-step).Adjoint() *
            MekfFrame(c).transpose();
      j.L = dt * MekfFrame(c_next) * SE3d::Jr(step);
      break;
    }
  }
  return j;
}

Vector3d PositionInnovation(FilterKind kind, const SE3d& predicted,
                            const Vector3d& y) {
  RequireKind(kind != FilterKind::kRightInvariant,
              "position measurements: the RIEKF is not defined for them");
  const Vector3d difference = y - predicted.vector(0);
  return kind == FilterKind::kLeftInvariant
             ? Vector3d(predicted.rotation().transpose() * difference)
             : difference;
}

MeasurementJacobians PositionJacobians(FilterKind kind, const SE3d& predicted) {
  RequireKind(kind != FilterKind::kRightInvariant,
              "position measurements: the RIEKF is not defined for them");
  MeasurementJacobians j;
  j.H.setZero();
  if (kind == FilterKind::kLeftInvariant) {
    j.H.rightCols<3>() = -Matrix3d::Identity();
    j.M = predicted.rotation().transpose();
  } else {
    j.H.rightCols<3>() = Matrix3d::Identity();
    j.M = Matrix3d::Identity();
  }
  return j;
}

Vector3d LandmarkInnovation(FilterKind kind, const SE3d& predicted,
                            const Vector3d& landmark, const Vector3d& y) {
  RequireKind(kind != FilterKind::kLeftInvariant,
              "landmark measurements: the LIEKF is not defined for them");
  const Matrix3d c = predicted.rotation();
  const Vector3d expected = c.transpose() * (landmark - predicted.vector(0));
  return kind == FilterKind::kRightInvariant ? Vector3d(c * (y - expected))
                                             : Vector3d(y - expected);
}

MeasurementJacobians LandmarkJacobians(FilterKind kind, const SE3d& predicted,
                                       const Vector3d& landmark) {
  RequireKind(kind != FilterKind::kLeftInvariant,
              "landmark measurements: the LIEKF is not defined for them");
  const Matrix3d c = predicted.rotation();
  MeasurementJacobians j;
  if (kind == FilterKind::kRightInvariant) {
    j.H.leftCols<3>() = -Skew(landmark);
    j.H.rightCols<3>() = Matrix3d::Identity();
    j.M = c;
  } else {
    j.H.leftCols<3>() = Skew(Vector3d(c.transpose() * (landmark - predicted.vector(0))));
    j.H.rightCols<3>() = -c.transpose();
    j.M = Matrix3d::Identity();
  }
  return j;
}

StereoCheck StereoJacobians(FilterKind kind, const SE3d& predicted,
                            const StereoCamera& camera, const Vector3d& landmark,
                            StereoJacobian* jacobian) {
  RequireKind(kind != FilterKind::kLeftInvariant,
              "stereo measurements: the LIEKF is not defined for them");
  const Matrix3d c = predicted.rotation();
  const Vector3d in_vehicle = c.transpose() * (landmark - predicted.vector(0));
  const Vector3d in_camera = camera.camera_in_vehicle.Inverse().Act(in_vehicle);
  if (!(in_camera.z() >= kMinStereoDepth)) return StereoCheck::kBehindCamera;
  Matrix36 vehicle_jacobian = LandmarkJacobians(kind, predicted, landmark).H;
  if (kind == FilterKind::kRightInvariant) {
    vehicle_jacobian = (c.transpose() * vehicle_jacobian).eval();
  }
  jacobian->expected = camera.Project<double>(in_camera);
  jacobian->H = camera.ProjectJacobian(in_camera) *
                camera.camera_in_vehicle.rotation().transpose() * vehicle_jacobian;
  return StereoCheck::kAccepted;
}

Se3Filter::Se3Filter(FilterKind kind, const SE3d& initial,
                     const Matrix6& covariance)
    : kind_(kind), estimate_(initial), covariance_(covariance) {}

void Se3Filter::Predict(const Vector6& u, double dt,
                        const Vector6& input_variances) {
  const ProcessJacobians j = ProcessJacobiansOf(kind_, estimate_, u, dt);
  covariance_ = j.F * covariance_ * j.F.transpose() +
                j.L * input_variances.asDiagonal() * j.L.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
  estimate_ = estimate_ * SE3d::Exp(dt * u);
}

void Se3Filter::UpdatePosition(const Vector3d& y, const Matrix3d& r) {
  const MeasurementJacobians j = PositionJacobians(kind_, estimate_);
  const Matrix3d weight = (j.M * r * j.M.transpose()).inverse();
  Update(j.H.transpose() * weight * j.H,
         j.H.transpose() * weight * PositionInnovation(kind_, estimate_, y));
}

void Se3Filter::UpdateLandmarks(const Vector3d* landmarks,
                                const Vector3d* measurements, int count,
                                const Matrix3d& r) {
  UpdateLandmarks(landmarks, measurements, count, &r, 0);
}

void Se3Filter::UpdateLandmarks(const Vector3d* landmarks,
                                const Vector3d* measurements, int count,
                                const Matrix3d* r) {
  UpdateLandmarks(landmarks, measurements, count, r, 1);
}

void Se3Filter::UpdateLandmarks(const Vector3d* landmarks,
                                const Vector3d* measurements, int count,
                                const Matrix3d* r, int r_stride) {
  Matrix6 information = Matrix6::Zero();
  Vector6 weighted = Vector6::Zero();
  for (int i = 0; i < count; ++i) {
    const MeasurementJacobians j = LandmarkJacobians(kind_, estimate_, landmarks[i]);
    const Matrix3d weight = (j.M * r[i * r_stride] * j.M.transpose()).inverse();
    information += j.H.transpose() * weight * j.H;
    weighted += j.H.transpose() * weight *
                LandmarkInnovation(kind_, estimate_, landmarks[i], measurements[i]);
  }
  Update(information, weighted);
}

void Se3Filter::UpdateStereo(const StereoCamera& camera, const Vector3d* landmarks,
                             const Vector4d* pixels, int count,
                             const Vector4d& pixel_variances,
                             StereoRejections* rejections) {
  const Vector4d weight = pixel_variances.cwiseInverse();
  Matrix6 information = Matrix6::Zero();
  Vector6 weighted = Vector6::Zero();
  int used = 0;
  for (int i = 0; i < count; ++i) {
    if (!(pixels[i](0) - pixels[i](2) > 0.0)) {
      ++rejections->non_positive_disparity;
      continue;
    }
    StereoJacobian j;
    if (StereoJacobians(kind_, estimate_, camera, landmarks[i], &j) !=
        StereoCheck::kAccepted) {
      ++rejections->behind_camera;
      continue;
    }
    const Eigen::Matrix<double, 6, 4> weighted_jacobian =
        j.H.transpose() * weight.asDiagonal();
    information += weighted_jacobian * j.H;
    weighted += weighted_jacobian * (pixels[i] - j.expected);
    ++used;
  }
  if (used > 0) Update(information, weighted);
}

void Se3Filter::Update(const Matrix6& information, const Vector6& weighted) {
  estimate_ = Corrected(kind_, estimate_,
                        InformationUpdate<6>(information, weighted, &covariance_));
}

}  // namespace lieslam::filter
