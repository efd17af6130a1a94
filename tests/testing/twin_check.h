// Analytic factor vs its autodiff twin, any number of parameter blocks: the
// residuals agree to rounding, and so do the tangent Jacobians (each ambient
// block times its manifold's PlusJacobian; a null manifold is Euclidean).
#ifndef LIESLAM_TESTS_TESTING_TWIN_CHECK_H_
#define LIESLAM_TESTS_TESTING_TWIN_CHECK_H_

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "testing/jacobian_check.h"

namespace lieslam::testing {

// Both twins are exact, so 1e-10 relative to max(1, |J|) is rounding.
inline ::testing::AssertionResult TwinsAgree(
    const ceres::CostFunction& analytic, const ceres::CostFunction& autodiff,
    const std::vector<double*>& parameters,
    const std::vector<const ceres::Manifold*>& manifolds) {
  constexpr double kTolerance = 1e-10;
  const int num_residuals = analytic.num_residuals();
  const std::vector<int32_t>& sizes = analytic.parameter_block_sizes();
  std::vector<RowMajorDynamic> a(sizes.size()), b(sizes.size());
  std::vector<double*> a_ptrs(sizes.size()), b_ptrs(sizes.size());
  for (size_t i = 0; i < sizes.size(); ++i) {
    a[i].resize(num_residuals, sizes[i]);
    b[i].resize(num_residuals, sizes[i]);
    a_ptrs[i] = a[i].data();
    b_ptrs[i] = b[i].data();
  }
  Eigen::VectorXd r_a(num_residuals), r_b(num_residuals);
  if (!analytic.Evaluate(parameters.data(), r_a.data(), a_ptrs.data()) ||
      !autodiff.Evaluate(parameters.data(), r_b.data(), b_ptrs.data())) {
    return ::testing::AssertionFailure() << "Evaluate returned false";
  }
  const double residual_error = (r_a - r_b).cwiseAbs().maxCoeff();
  if (!(residual_error <= kTolerance * std::max(1.0, r_a.norm()))) {
    return ::testing::AssertionFailure()
           << "residuals differ by " << residual_error << "\n"
           << r_a.transpose() << "\n"
           << r_b.transpose();
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    RowMajorDynamic tangent_a = a[i];
    RowMajorDynamic tangent_b = b[i];
    if (manifolds[i] != nullptr) {
      RowMajorDynamic plus(sizes[i], manifolds[i]->TangentSize());
      manifolds[i]->PlusJacobian(parameters[i], plus.data());
      tangent_a = a[i] * plus;
      tangent_b = b[i] * plus;
    }
    const double error = (tangent_a - tangent_b).cwiseAbs().maxCoeff();
    const double scale = std::max(1.0, tangent_a.cwiseAbs().maxCoeff());
    if (!(error <= kTolerance * scale)) {
      return ::testing::AssertionFailure()
             << "block " << i << ": Jacobians differ by " << error
             << " (scale " << scale << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_TWIN_CHECK_H_
