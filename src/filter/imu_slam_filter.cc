#include "lieslam/filter/imu_slam_filter.h"

#include "lieslam/factors/position_fix_factor.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "lieslam/lie/rotation_math.h"

namespace lieslam::filter {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using imu::Matrix15;
namespace epb = lieslam::epb;

Matrix15 ImuProcessJacobian(const ExtendedPoseBiasd& state, const imu::ImuInput& u) {
  return imu::TimesBL(imu::ProcessXi(state, u).Inverse().Adjoint(), u.dt) +
         imu::ProcessDTilde(state, u);
}

ImuLandmarkJacobian ImuLandmarkJacobianOf(const ExtendedPoseBiasd& state,
                                          const Vector3d& landmark) {
  const Matrix3d c = state.rotation();
  ImuLandmarkJacobian j;
  j.expected = c.transpose() * (landmark - state.vector(epb::kPosition));
  j.state.setZero();
  j.state.block<3, 3>(0, epb::kRot) = rotation::Skew<double>(j.expected);
  j.state.block<3, 3>(0, epb::kPos) = -Matrix3d::Identity();
  j.landmark = c.transpose();
  return j;
}

namespace {

int CheckedCount(int count, const imu::ImuNoise& noise) {
  if (count < 0 || !(noise.landmark > 0.0)) {
    throw std::invalid_argument(
        "ImuSlamFilter: counts >= 0 and a positive landmark noise");
  }
  return count;
}

}  // namespace

ImuSlamFilter::ImuSlamFilter(const ExtendedPoseBiasd& initial,
                             const Matrix15& covariance, int num_landmarks,
                             int max_measurements, const imu::ImuNoise& noise,
                             const Vector3d& gravity)
    : state_(initial),
      noise_(noise),
      gravity_(gravity),
      slot_(CheckedCount(num_landmarks, noise), -1),
      landmarks_(num_landmarks, Vector3d::Zero()),
      max_measurements_(CheckedCount(max_measurements, noise)) {
  const int most = 15 + 3 * num_landmarks;
  // The predict step borrows w_'s first 15 rows for P_xl (15 x 3 landmarks).
  // A position fix needs 3 rows.
  const int rows = 3 * std::max({max_measurements, num_landmarks, 1});
  covariance_ = Eigen::MatrixXd::Zero(most, most);
  covariance_.topLeftCorner<15, 15>() = covariance;
  h_.resize(rows, most);
  w_.resize(most, rows);
  s_.resize(rows, rows);
  z_.resize(rows);
  correction_.resize(most);
  used_.reserve(max_measurements);
}

Vector3d ImuSlamFilter::landmark(int landmark) const {
  return landmarks_[landmark];
}

void ImuSlamFilter::Predict(const imu::ImuInput& u) {
  const Matrix15 a = ImuProcessJacobian(state_, u);
  const int n = dimension_;
  const Matrix15 p_xx = covariance_.topLeftCorner<15, 15>();
  covariance_.topLeftCorner<15, 15>() =
      a * p_xx * a.transpose() + imu::ProcessCovariance(noise_, u.dt);
  if (n > 15) {
    // P_xl = A P_xl, through the workspace w_ (rows 0..15 are free here).
    w_.topLeftCorner(15, n - 15).noalias() = a * covariance_.block(0, 15, 15, n - 15);
    covariance_.block(0, 15, 15, n - 15) = w_.topLeftCorner(15, n - 15);
    covariance_.block(15, 0, n - 15, 15) = w_.topLeftCorner(15, n - 15).transpose();
  }
  state_ = imu::Propagate(state_, u, gravity_);
}

void ImuSlamFilter::Place(const imu::LandmarkMeasurement& m) {
  const Matrix3d c = state_.rotation();
  const int n = dimension_;
  Eigen::Matrix<double, 3, 15> g = Eigen::Matrix<double, 3, 15>::Zero();
  g.block<3, 3>(0, epb::kRot) = -c * rotation::Skew<double>(m.position);
  g.block<3, 3>(0, epb::kPos) = c;
  covariance_.block(n, 0, 3, n).noalias() = g * covariance_.block(0, 0, 15, n);
  covariance_.block(0, n, n, 3) = covariance_.block(n, 0, 3, n).transpose();
  covariance_.block<3, 3>(n, n) =
      g * covariance_.block(0, n, 15, 3) +
      noise_.landmark * noise_.landmark * c * c.transpose();
  landmarks_[m.landmark] = imu::LandmarkFromMeasurement(state_, m);
  slot_[m.landmark] = n;
  dimension_ += 3;
}

void ImuSlamFilter::Update(const imu::LandmarkMeasurement* measurements, int count) {
  if (count > max_measurements_) {
    throw std::invalid_argument("ImuSlamFilter: " + std::to_string(count) +
                                " measurements at one state, sized for " +
                                std::to_string(max_measurements_));
  }
  used_.clear();
  for (int i = 0; i < count; ++i) {
    if (seen(measurements[i].landmark)) {
      used_.push_back(i);
    } else {
      Place(measurements[i]);
    }
  }
  if (used_.empty()) return;
  const int n = dimension_;
  const int rows = 3 * static_cast<int>(used_.size());
  auto h = h_.topLeftCorner(rows, n);
  h.setZero();
  for (size_t i = 0; i < used_.size(); ++i) {
    const imu::LandmarkMeasurement& m = measurements[used_[i]];
    const ImuLandmarkJacobian j = ImuLandmarkJacobianOf(state_, landmarks_[m.landmark]);
    const int row = 3 * static_cast<int>(i);
    h.block<3, 15>(row, 0) = j.state;
    h.block<3, 3>(row, slot_[m.landmark]) = j.landmark;
    z_.segment<3>(row) = m.position - j.expected;
  }
  auto w = w_.topLeftCorner(n, rows);
  w.noalias() = covariance_.topLeftCorner(n, n) * h.transpose();
  auto s = s_.topLeftCorner(rows, rows);
  s.noalias() = h * w;
  s.diagonal().array() += noise_.landmark * noise_.landmark;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(s);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("ImuSlamFilter: innovation covariance not positive definite");
  }
  auto z = z_.head(rows);
  llt.solveInPlace(z);
  correction_.head(n).noalias() = w * z;
  // P -= W S^-1 W^T = V^T V with V = L^-1 W^T (h's storage, no longer needed).
  auto v = h_.topLeftCorner(rows, n);
  v = w.transpose();
  llt.matrixL().solveInPlace(v);
  covariance_.topLeftCorner(n, n).noalias() -= v.transpose() * v;
  ApplyCorrection();
}

void ImuSlamFilter::UpdatePositionFix(const imu::PositionFix& fix) {
  const int n = dimension_;
  const Eigen::Matrix<double, 3, 15> hx =
      PositionFixJacobian<Perturbation::kRight>(state_, fix.lever_arm);
  const Vector3d z =
      fix.position - state_.vector(epb::kPosition) - state_.rotation() * fix.lever_arm;
  // H = [hx, 0]: W = P H^T = P_{., x} hx^T, S = hx W_x + R.
  auto w = w_.topLeftCorner(n, 3);
  w.noalias() = covariance_.block(0, 0, n, 15) * hx.transpose();
  Matrix3d s = hx * w.topRows<15>() + fix.covariance;
  const Eigen::LLT<Matrix3d> llt(s);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("ImuSlamFilter: innovation covariance not positive definite");
  }
  correction_.head(n).noalias() = w * llt.solve(z);
  auto v = h_.topLeftCorner(3, n);
  v = w.transpose();
  llt.matrixL().solveInPlace(v);
  covariance_.topLeftCorner(n, n).noalias() -= v.transpose() * v;
  ApplyCorrection();
}

void ImuSlamFilter::ApplyCorrection() {
  const int n = dimension_;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double mean = 0.5 * (covariance_(i, j) + covariance_(j, i));
      covariance_(i, j) = covariance_(j, i) = mean;
    }
  }
  state_ = state_ * ExtendedPoseBiasd::Exp(correction_.head<15>());
  for (size_t j = 0; j < slot_.size(); ++j) {
    if (slot_[j] >= 0) landmarks_[j] += correction_.segment<3>(slot_[j]);
  }
}

imu::Estimate RunImuSlamFilter(const imu::Dataset& data,
                               std::vector<imu::Matrix15>* covariances) {
  const Matrix15 p0 = data.prior.sigma.cwiseAbs2().asDiagonal();
  int most = 0;
  for (auto it = data.measurements.begin(); it != data.measurements.end();) {
    auto end = it;
    while (end != data.measurements.end() && end->state == it->state) ++end;
    most = std::max<int>(most, end - it);
    it = end;
  }
  ImuSlamFilter filter(data.prior.mean, p0, data.num_landmarks, most, data.noise,
                       data.gravity);
  imu::Estimate estimate;
  estimate.states.reserve(data.num_states());
  std::vector<imu::LandmarkMeasurement> now;
  now.reserve(most);
  auto next = data.measurements.begin();
  auto next_fix = data.position_fixes.begin();
  if (covariances != nullptr) {
    covariances->clear();
    covariances->reserve(data.num_states());
  }
  for (int k = 0; k < data.num_states(); ++k) {
    if (k > 0) filter.Predict(data.inputs[k - 1]);
    now.clear();
    for (; next != data.measurements.end() && next->state == k; ++next) {
      now.push_back(*next);
    }
    filter.Update(now.data(), static_cast<int>(now.size()));
    for (; next_fix != data.position_fixes.end() && next_fix->state == k; ++next_fix) {
      filter.UpdatePositionFix(*next_fix);
    }
    estimate.states.push_back(filter.state());
    if (covariances != nullptr) covariances->push_back(filter.state_covariance());
  }
  estimate.landmarks.assign(data.num_landmarks, Vector3d::Zero());
  for (int j = 0; j < data.num_landmarks; ++j) {
    if (filter.seen(j)) estimate.landmarks[j] = filter.landmark(j);
  }
  return estimate;
}

}  // namespace lieslam::filter
