// Central differences of a map between fixed-size vectors at 0, for the
// filter Jacobian tests (the factor tests go through jacobian_check.h).
#ifndef LIESLAM_TESTS_TESTING_CENTRAL_DIFFERENCE_H_
#define LIESLAM_TESTS_TESTING_CENTRAL_DIFFERENCE_H_

#include <Eigen/Core>
#include <functional>

namespace lieslam::testing {

// d f / d x at x = 0 by (f(h e_k) - f(-h e_k)) / 2h, h = 1e-6: for maps of
// order-one numbers truncation h^2 |f'''| ~ 1e-12 and rounding eps |f| / h ~
// 1e-10, so 1e-8 is a tolerance with a margin of 100.
template <int M, int N>
Eigen::Matrix<double, M, N> CentralDifference(
    const std::function<Eigen::Matrix<double, M, 1>(const Eigen::Matrix<double, N, 1>&)>& f) {
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, M, N> j;
  for (int k = 0; k < N; ++k) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d(k) = kStep;
    j.col(k) = (f(d) - f(-d)) / (2 * kStep);
  }
  return j;
}
constexpr double kCentralDifferenceTolerance = 1e-8;

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_CENTRAL_DIFFERENCE_H_
