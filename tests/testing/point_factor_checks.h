// Shared by the pose-to-point factor tests: ambient vectors of group
// elements, seeded Gaussian vectors, and the analytic-vs-autodiff twin check
// for a factor with a pose block and a Euclidean point block.
#ifndef LIESLAM_TESTS_TESTING_POINT_FACTOR_CHECKS_H_
#define LIESLAM_TESTS_TESTING_POINT_FACTOR_CHECKS_H_

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <random>
#include <vector>

#include "lieslam/lie/storage.h"

namespace lieslam::testing {

template <class G>
Eigen::VectorXd Ambient(const G& x) {
  Eigen::VectorXd v(G::kNumParameters);
  x.ToArray(v.data());
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> RandomVector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = normal(rng);
  return v;
}

// Residuals of both twins agree to rounding, and so do the tangent pose
// Jacobians and the point Jacobians (1e-10 relative to max(1, |J|)).
template <class Manifold, int kRes, int kPoint>
void ExpectSameResidualAndJacobians(const ceres::CostFunction& analytic,
                                    const ceres::CostFunction& autodiff,
                                    const std::vector<double*>& parameters) {
  using PoseAmbient = RowMajorMatrix<double, kRes, Manifold::kAmbient>;
  using PointJacobian = RowMajorMatrix<double, kRes, kPoint>;
  PoseAmbient pose_a, pose_b;
  PointJacobian point_a, point_b;
  double* a_ptrs[] = {pose_a.data(), point_a.data()};
  double* b_ptrs[] = {pose_b.data(), point_b.data()};
  Eigen::Matrix<double, kRes, 1> r_a, r_b;
  ASSERT_TRUE(analytic.Evaluate(parameters.data(), r_a.data(), a_ptrs));
  ASSERT_TRUE(autodiff.Evaluate(parameters.data(), r_b.data(), b_ptrs));
  EXPECT_LT((r_a - r_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, r_a.norm()));
  const typename Manifold::GroupType pose{
      typename Manifold::ConstView(parameters[0])};
  const auto plus = Manifold::PlusJacobianAt(pose);
  const Eigen::MatrixXd tangent_a = pose_a * plus;
  const Eigen::MatrixXd tangent_b = pose_b * plus;
  EXPECT_LT((tangent_a - tangent_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, tangent_a.cwiseAbs().maxCoeff()));
  EXPECT_LT((point_a - point_b).cwiseAbs().maxCoeff(),
            1e-10 * std::max(1.0, point_a.cwiseAbs().maxCoeff()));
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_POINT_FACTOR_CHECKS_H_
