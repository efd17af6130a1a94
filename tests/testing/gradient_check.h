// ceres::GradientChecker with the settings every factor test uses.
#ifndef LIESLAM_TESTS_TESTING_GRADIENT_CHECK_H_
#define LIESLAM_TESTS_TESTING_GRADIENT_CHECK_H_

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace lieslam::testing {

// GradientChecker multiplies the ambient Jacobian by each manifold's
// PlusJacobian and compares with numeric differences in the ambient space.
// Ceres 2.1's GradientChecker differentiates with Ridders' extrapolation
// (relative_step_size is not used), starting from a step of
// ridders_relative_initial_step_size * |x| per coordinate. Its default, 1e-2,
// can stop at a poor estimate on a stiff residual (1.7e-2 relative on a
// stereo factor's landmark column, pixels ~ 1/z at z ~ 1 m, with steps of
// 4 cm); from 1e-3 the extrapolation converges to about 1e-12 of the
// Jacobian's scale on every factor here, so 1e-6 (Ceres's own choice in its
// tests) keeps a wide margin. The error is measured per block against
// max(1, max |J|), as in TangentJacobiansMatchNumeric: GradientChecker's own
// element-wise relative error flags entries that are zero to rounding (1e-15
// absolute on an entry of 1e-9, e.g. at angles near zero), which says
// nothing about the Jacobian.
inline ::testing::AssertionResult GradientCheckerPasses(
    const ceres::CostFunction& cost, const std::vector<double*>& parameters,
    const std::vector<const ceres::Manifold*>& manifolds) {
  constexpr double kTolerance = 1e-6;
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(&cost, &manifolds, numeric_options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), kTolerance, &results);
  if (!results.return_value) {
    return ::testing::AssertionFailure() << "Evaluate failed\n"
                                         << results.error_log;
  }
  for (size_t i = 0; i < results.local_jacobians.size(); ++i) {
    const ceres::Matrix& analytic = results.local_jacobians[i];
    const ceres::Matrix& numeric = results.local_numeric_jacobians[i];
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    const double error = (analytic - numeric).cwiseAbs().maxCoeff();
    if (!(error <= kTolerance * scale)) {
      return ::testing::AssertionFailure()
             << "block " << i << ": max |analytic - numeric| = " << error
             << " (scale " << scale << ")\n"
             << results.error_log;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace lieslam::testing

#endif  // LIESLAM_TESTS_TESTING_GRADIENT_CHECK_H_
