// Gyro-bias estimation (lieslam/filter/se3_bias_filter.h): the 9 x 9
// Jacobians against central differences of the discrete model, one
// noiseless update, and convergence and NEES of the RIEKF on G1 and the MEKF
// with bias over trials of the Section 4.3 scenario.
#include "lieslam/filter/se3_bias_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <functional>
#include <random>
#include <vector>

#include "lieslam/filter/simulator.h"
#include "lieslam/solver/chi_squared.h"
#include "testing/central_difference.h"
#include "testing/random_states.h"

namespace lieslam::filter {
namespace {

using testing::AngleRegime;
using testing::RandomElement;

constexpr FilterKind kBiasKinds[] = {FilterKind::kRightInvariant,
                                     FilterKind::kMultiplicative};

using testing::CentralDifference;
constexpr double kTolerance = testing::kCentralDifferenceTolerance;

TEST(Se3BiasFilter, ProcessAndMeasurementJacobiansMatchTheDiscreteModel) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (FilterKind kind : kBiasKinds) {
    for (AngleRegime regime : testing::kAllRegimes) {
      for (double dt : {0.01, 0.5}) {
        const BiasedPose estimate{RandomElement<SE3d>(rng, regime, 2.0),
                                  Eigen::Vector3d(0.1, -0.2, 0.05)};
        const Vector6 u = Vector6::NullaryExpr([&] { return normal(rng); });
        const BiasProcessJacobians j = BiasProcessJacobiansOf(kind, estimate, u, dt);
        const auto step = [&](const BiasedPose& x, const Vector9& w) {
          Vector6 input = u + w.head<6>();
          input.head<3>() += x.gyro_bias;
          return BiasedPose{x.pose * SE3d::Exp(dt * input),
                            x.gyro_bias + dt * w.tail<3>()};
        };
        const BiasedPose next = step(estimate, Vector9::Zero());
        const auto of_error = [&](const Vector9& e) {
          return BiasErrorOf(kind, next,
                             step(BiasTruthWithError(kind, estimate, e), Vector9::Zero()));
        };
        const auto of_noise = [&](const Vector9& w) {
          return BiasErrorOf(kind, next, step(estimate, w));
        };
        SCOPED_TRACE(::testing::Message() << FilterKindName(kind) << ", dt " << dt
                                          << ", regime " << testing::AngleRegimeName(regime));
        EXPECT_LT((j.F - CentralDifference<9, 9>(of_error)).cwiseAbs().maxCoeff(), kTolerance);
        EXPECT_LT((j.L - CentralDifference<9, 9>(of_noise)).cwiseAbs().maxCoeff(), kTolerance);
        const Eigen::Vector3d p(normal(rng), normal(rng), normal(rng));
        const auto innovation = [&](const Vector9& e) {
          const BiasedPose truth = BiasTruthWithError(kind, estimate, e);
          return LandmarkInnovation(
              kind, estimate.pose, p,
              truth.pose.rotation().transpose() * (p - truth.pose.vector(0)));
        };
        EXPECT_LT((BiasLandmarkH(kind, estimate, p) - CentralDifference<3, 9>(innovation))
                      .cwiseAbs()
                      .maxCoeff(),
                  kTolerance);
      }
    }
  }
}

TEST(Se3BiasFilter, ANoiselessUpdateRemovesThePoseErrorToSecondOrder) {
  std::mt19937 rng(12);
  const std::vector<Eigen::Vector3d> landmarks = {
      {3, 0, 0}, {0, 4, 1}, {-2, -1, 3}, {1, 2, -2}};
  for (FilterKind kind : kBiasKinds) {
    for (double scale : {1e-2, 1e-3}) {
      const BiasedPose truth{RandomElement<SE3d>(rng, AngleRegime::kRandom, 2.0),
                             Eigen::Vector3d(0.01, 0.02, -0.01)};
      Vector9 e = Vector9::Zero();
      e.head<6>() = scale * testing::RandomTangent<SE3d>(rng, AngleRegime::kRandom)
                                .normalized();
      Se3BiasFilter filter(kind, BiasEstimateWithError(kind, truth, e),
                           Matrix9::Identity());
      std::vector<Eigen::Vector3d> y;
      for (const Eigen::Vector3d& p : landmarks) {
        y.push_back(truth.pose.rotation().transpose() * (p - truth.pose.vector(0)));
      }
      filter.UpdateLandmarks(landmarks.data(), y.data(), 4,
                             1e-14 * Eigen::Matrix3d::Identity());
      // Second order, as for the SE(3) filters; the bias, unobserved by one
      // set of landmarks and uncorrelated in P, keeps its (zero) error.
      EXPECT_LT(BiasErrorOf(kind, filter.estimate(), truth).norm(), 10 * scale * scale)
          << FilterKindName(kind);
    }
  }
}

TEST(Se3BiasFilter, EstimatesTheBiasAndStaysConsistent) {
  // Section 4.3's noise (0.05, bias walk 0.005) and P0 with attitude
  // (pi/4)^2 reduced to 0.05^2 so that the filters stay in their linear
  // range; 50 trials: the mean bias error at the end is below half its
  // initial value (the walk itself adds 0.003 rad/s over the run), and the
  // NEES averaged over the trials lies in
  // the 99% band of chi2(9 * 50) / 50 at 90% of the correction times (as the
  // SE(3) filters' test).
  constexpr int kTrials = 50;
  const double lower = ChiSquaredQuantile(9 * kTrials, 0.005) / kTrials;
  const double upper = ChiSquaredQuantile(9 * kTrials, 0.995) / kTrials;
  Matrix9 p0 = Matrix9::Zero();
  p0.diagonal() << Eigen::Vector3d::Constant(0.05 * 0.05),
      Eigen::Vector3d::Constant(0.1 * 0.1), Eigen::Vector3d::Constant(0.01 * 0.01);
  const Eigen::LLT<Matrix9> sqrt_p0(p0);
  for (FilterKind kind : kBiasKinds) {
    std::vector<double> mean;
    double initial_bias_error = 0.0, final_bias_error = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      ScenarioOptions options;
      options.seed = 300 + trial;
      options.sigma_gyro_bias = 0.005;
      const Scenario s = Simulate(options);
      std::mt19937 rng(400 + trial);
      std::normal_distribution<double> normal;
      BiasFilterRunOptions run;
      run.kind = run.initial_error_kind = kind;
      run.initial_covariance = p0;
      run.initial_error = sqrt_p0.matrixL() * Vector9::NullaryExpr([&] { return normal(rng); });
      const FilterRun result = RunBiasFilter(s, run);
      mean.resize(result.nees.size(), 0.0);
      for (size_t k = 0; k < mean.size(); ++k) mean[k] += result.nees[k] / kTrials;
      initial_bias_error += result.gyro_bias_errors.front() / kTrials;
      final_bias_error += result.gyro_bias_errors.back() / kTrials;
    }
    int inside = 0, checked = 0;
    for (size_t k = 10; k < mean.size(); k += 10, ++checked) {
      if (mean[k] >= lower && mean[k] <= upper) ++inside;
    }
    SCOPED_TRACE(FilterKindName(kind));
    EXPECT_GE(inside, 0.9 * checked) << inside << " of " << checked;
    EXPECT_LT(final_bias_error, 0.5 * initial_bias_error)
        << "initial " << initial_bias_error << ", final " << final_bias_error;
  }
}

}  // namespace
}  // namespace lieslam::filter
