// The shared factor-Jacobian check: every tangent Jacobian a cost function
// hands Ceres (its ambient block times the manifold's PlusJacobian) is
// compared with central differences of the residual taken through the
// manifold's Plus, as GTSAM's EXPECT_CORRECT_FACTOR_JACOBIANS does.
#ifndef LIESLAM_TESTS_TESTING_JACOBIAN_CHECK_H_
#define LIESLAM_TESTS_TESTING_JACOBIAN_CHECK_H_

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <sstream>
#include <vector>

namespace lieslam::testing {

using RowMajorDynamic =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Numeric step and tolerance. Central differences with step h have truncation
// error h^2/6 |r'''| and rounding error eps |r| / h; with h = 1e-5 and
// residual entries of order 1-10 both are about 1e-10, so 1e-8 relative to
// max(1, |J|) leaves a margin of 100 and still catches any wrong term (a
// missing J^{-1}(e) at |e| ~ 0.1 is an error of about 5e-2).
struct JacobianCheckOptions {
  double step = 1e-5;
  double tolerance = 1e-8;
};

// manifolds[i] may be null for a Euclidean block.
inline ::testing::AssertionResult TangentJacobiansMatchNumeric(
    const ceres::CostFunction& cost, const std::vector<double*>& parameters,
    const std::vector<const ceres::Manifold*>& manifolds,
    const JacobianCheckOptions& options = {}) {
  const int num_residuals = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<RowMajorDynamic> ambient(sizes.size());
  std::vector<double*> jacobian_ptrs(sizes.size());
  for (size_t i = 0; i < sizes.size(); ++i) {
    ambient[i].setConstant(num_residuals, sizes[i], 1e300);
    jacobian_ptrs[i] = ambient[i].data();
  }
  Eigen::VectorXd residual(num_residuals);
  if (!cost.Evaluate(parameters.data(), residual.data(),
                     jacobian_ptrs.data())) {
    return ::testing::AssertionFailure() << "Evaluate returned false";
  }
  std::ostringstream report;
  bool ok = true;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const ceres::Manifold* manifold = manifolds[i];
    const int ambient_size = sizes[i];
    const int tangent_size = manifold ? manifold->TangentSize() : ambient_size;
    RowMajorDynamic analytic = ambient[i];
    if (manifold) {
      RowMajorDynamic plus_jacobian(ambient_size, tangent_size);
      manifold->PlusJacobian(parameters[i], plus_jacobian.data());
      analytic = ambient[i] * plus_jacobian;
    }
    RowMajorDynamic numeric(num_residuals, tangent_size);
    const std::vector<double> original(parameters[i],
                                       parameters[i] + ambient_size);
    std::vector<double*> perturbed_parameters = parameters;
    std::vector<double> shifted(ambient_size);
    perturbed_parameters[i] = shifted.data();
    for (int k = 0; k < tangent_size; ++k) {
      Eigen::VectorXd column[2];
      for (int s = 0; s < 2; ++s) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent_size);
        delta(k) = s == 0 ? options.step : -options.step;
        if (manifold) {
          manifold->Plus(original.data(), delta.data(), shifted.data());
        } else {
          for (int a = 0; a < ambient_size; ++a) {
            shifted[a] = original[a] + delta(a);
          }
        }
        column[s].resize(num_residuals);
        cost.Evaluate(perturbed_parameters.data(), column[s].data(), nullptr);
      }
      numeric.col(k) = (column[0] - column[1]) / (2.0 * options.step);
    }
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    const double error = (analytic - numeric).cwiseAbs().maxCoeff();
    if (!(error <= options.tolerance * scale)) {
      ok = false;
      report << "block " << i << ": max |analytic - numeric| = " << error
             << " (scale " << scale << ")\nanalytic:\n"
             << analytic << "\nnumeric:\n"
             << numeric << "\n";
    }
  }
  if (!ok) return ::testing::AssertionFailure() << report.str();
  return ::testing::AssertionSuccess();
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_JACOBIAN_CHECK_H_
