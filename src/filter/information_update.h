// What the SE(3) filters share: the MEKF's frame change and the stacked
// Kalman update in information form, for N error
// coordinates (lieslam/filter/se3_filter.h states the algebra): from the
// prior covariance P, Omega = sum H_i^T R_i^-1 H_i and
// g = sum H_i^T R_i^-1 z_i, the Joseph-form posterior covariance and the
// correction d = K z. Fixed sizes only: no allocation. Private to src/.
#ifndef LIESLAM_SRC_FILTER_INFORMATION_UPDATE_H_
#define LIESLAM_SRC_FILTER_INFORMATION_UPDATE_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace lieslam::filter {

// D = diag(1, C): the MEKF error [phi; r - r_hat] from the left error
// Log(T_hat^-1 T) = [phi; C_hat^T (r - r_hat)] to first order.
inline Eigen::Matrix<double, 6, 6> MekfFrame(const Eigen::Matrix3d& c) {
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Identity();
  d.bottomRightCorner<3, 3>() = c;
  return d;
}

// Overwrites *covariance; returns d.
template <int N>
Eigen::Matrix<double, N, 1> InformationUpdate(
    const Eigen::Matrix<double, N, N>& information,
    const Eigen::Matrix<double, N, 1>& weighted_innovation,
    Eigen::Matrix<double, N, N>* covariance) {
  using Matrix = Eigen::Matrix<double, N, N>;
  // P+ = (P^-1 + Omega)^-1; K H = P+ Omega; K M R M^T K^T = P+ Omega P+.
  const Matrix identity = Matrix::Identity();
  const Matrix prior_information = covariance->llt().solve(identity);
  const Matrix posterior = (prior_information + information).llt().solve(identity);
  const Matrix i_minus_kh = identity - posterior * information;
  Matrix updated = i_minus_kh * *covariance * i_minus_kh.transpose() +
                   posterior * information * posterior;
  *covariance = 0.5 * (updated + updated.transpose());
  return posterior * weighted_innovation;
}

}  // namespace lieslam::filter

#endif  // LIESLAM_SRC_FILTER_INFORMATION_UPDATE_H_
