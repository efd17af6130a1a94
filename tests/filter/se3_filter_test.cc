// The SE(3) filters of thesis Section 4.1 (lieslam/filter/se3_filter.h):
// every Jacobian (F, L, H, M) against central differences of the discrete
// model through the group's Exp, at random estimates with rotations of
// random size, near zero and near pi; one noiseless update removes the error
// to second order with each filter's correction (and the thesis's printed
// RIEKF correction does not: erratum); the invariance property; convergence
// and NEES over Monte Carlo trials of the Section 4.1.5.1 scenario.
#include "lieslam/filter/se3_filter.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <vector>

#include "lieslam/filter/simulator.h"
#include "lieslam/lie/pose_axes.h"
#include "lieslam/solver/chi_squared.h"
#include "testing/central_difference.h"
#include "testing/random_states.h"

namespace lieslam::filter {
namespace {

using testing::AngleRegime;
using testing::RandomElement;

constexpr FilterKind kKinds[] = {FilterKind::kLeftInvariant,
                                 FilterKind::kRightInvariant,
                                 FilterKind::kMultiplicative};

using testing::CentralDifference;
constexpr double kTolerance = testing::kCentralDifferenceTolerance;

std::vector<SE3d> Estimates(std::mt19937& rng) {
  std::vector<SE3d> estimates;
  for (AngleRegime regime : testing::kAllRegimes) {
    estimates.push_back(RandomElement<SE3d>(rng, regime, 2.0));
  }
  return estimates;
}

TEST(Se3Filter, ProcessJacobiansMatchTheDiscreteModel) {
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (FilterKind kind : kKinds) {
    for (const SE3d& estimate : Estimates(rng)) {
      for (double dt : {0.01, 0.5}) {
        const Vector6 u = Vector6::NullaryExpr([&] { return normal(rng); });
        const ProcessJacobians j = ProcessJacobiansOf(kind, estimate, u, dt);
        const SE3d next = estimate * SE3d::Exp(dt * u);
        // e_k as a function of e_{k-1} (no noise) and of w (no error).
        const auto of_error = [&](const Vector6& e) {
          const SE3d truth = TruthWithError(kind, estimate, e);
          return ErrorOf(kind, next, truth * SE3d::Exp(dt * u));
        };
        const auto of_noise = [&](const Vector6& w) {
          return ErrorOf(kind, next, estimate * SE3d::Exp(dt * (u + w)));
        };
        SCOPED_TRACE(::testing::Message() << FilterKindName(kind) << ", dt " << dt
                                          << ", angle "
                                          << estimate.Log().head<3>().norm());
        EXPECT_LT((j.F - CentralDifference<6, 6>(of_error)).cwiseAbs().maxCoeff(), kTolerance);
        EXPECT_LT((j.L - CentralDifference<6, 6>(of_noise)).cwiseAbs().maxCoeff(), kTolerance);
      }
    }
  }
}

TEST(Se3Filter, MeasurementJacobiansMatchTheInnovations) {
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (FilterKind kind : kKinds) {
    for (const SE3d& predicted : Estimates(rng)) {
      SCOPED_TRACE(::testing::Message() << FilterKindName(kind) << ", angle "
                                        << predicted.Log().head<3>().norm());
      if (kind != FilterKind::kRightInvariant) {
        const MeasurementJacobians j = PositionJacobians(kind, predicted);
        const auto of_error = [&](const Vector6& e) {
          return PositionInnovation(kind, predicted,
                                    TruthWithError(kind, predicted, e).vector(0));
        };
        const auto of_noise = [&](const Eigen::Vector3d& v) {
          return PositionInnovation(kind, predicted, predicted.vector(0) + v);
        };
        EXPECT_LT((j.H - CentralDifference<3, 6>(of_error)).cwiseAbs().maxCoeff(), kTolerance);
        EXPECT_LT((j.M - CentralDifference<3, 3>(of_noise)).cwiseAbs().maxCoeff(), kTolerance);
      }
      if (kind != FilterKind::kLeftInvariant) {
        const Eigen::Vector3d p(normal(rng), normal(rng), normal(rng));
        const MeasurementJacobians j = LandmarkJacobians(kind, predicted, p);
        const auto measured = [&](const SE3d& truth, const Eigen::Vector3d& v) {
          return Eigen::Vector3d(truth.rotation().transpose() * (p - truth.vector(0)) + v);
        };
        const auto of_error = [&](const Vector6& e) {
          return LandmarkInnovation(
              kind, predicted, p,
              measured(TruthWithError(kind, predicted, e), Eigen::Vector3d::Zero()));
        };
        const auto of_noise = [&](const Eigen::Vector3d& v) {
          return LandmarkInnovation(kind, predicted, p, measured(predicted, v));
        };
        EXPECT_LT((j.H - CentralDifference<3, 6>(of_error)).cwiseAbs().maxCoeff(), kTolerance);
        const Eigen::Matrix3d m = CentralDifference<3, 3>(of_noise);
        EXPECT_LT((j.M - m).cwiseAbs().maxCoeff(), kTolerance);
        const double angle = predicted.Log().head<3>().norm();
        if (kind == FilterKind::kRightInvariant && angle > 0.1 &&
            angle < M_PI - 0.1) {
          // Erratum: the thesis's M_k = C_check^T for (4.10); the innovation
          // C_check (y - y_check) has M = C_check (the two coincide only at
          // angles 0 and pi, where C is symmetric).
          EXPECT_GT((predicted.rotation().transpose() - m).cwiseAbs().maxCoeff(), 0.01);
        }
      }
    }
  }
}

// One update with (nearly) noiseless measurements that observe the whole
// error, from a weak prior: the remaining error is second order in the
// initial one.
TEST(Se3Filter, ANoiselessUpdateRemovesTheErrorToSecondOrder) {
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3d> landmarks = {
      {3, 0, 0}, {0, 4, 1}, {-2, -1, 3}, {1, 2, -2}};
  const Eigen::Matrix3d tiny = 1e-14 * Eigen::Matrix3d::Identity();
  for (FilterKind kind : {FilterKind::kRightInvariant, FilterKind::kMultiplicative}) {
    for (double scale : {1e-2, 1e-3}) {
      const SE3d truth = RandomElement<SE3d>(rng, AngleRegime::kRandom, 2.0);
      const Vector6 e = scale * testing::RandomTangent<SE3d>(rng, AngleRegime::kRandom)
                                    .normalized();
      Se3Filter filter(kind, EstimateWithError(kind, truth, e), Matrix6::Identity());
      std::vector<Eigen::Vector3d> y;
      for (const Eigen::Vector3d& p : landmarks) {
        y.push_back(truth.rotation().transpose() * (p - truth.vector(0)));
      }
      filter.UpdateLandmarks(landmarks.data(), y.data(), 4, tiny);
      const double remaining = ErrorOf(kind, filter.estimate(), truth).norm();
      SCOPED_TRACE(::testing::Message() << FilterKindName(kind) << ", |e| " << scale);
      // Second order: below 10 |e|^2 (the constant is the curvature of the
      // measurement model over the landmarks' distances, about 1 here).
      EXPECT_LT(remaining, 10 * scale * scale);
      if (kind == FilterKind::kRightInvariant) {
        // The thesis's printed correction T_check Exp(-d) for the RIEKF
        // leaves a first-order error (Ad(T_check) mixes it): erratum.
        const SE3d predicted = EstimateWithError(kind, truth, e);
        Se3Filter reference(kind, predicted, Matrix6::Identity());
        reference.UpdateLandmarks(landmarks.data(), y.data(), 4, tiny);
        const Vector6 d = -SE3d(reference.estimate() * predicted.Inverse()).Log();
        const SE3d printed = predicted * SE3d::Exp(-d);
        EXPECT_GT(ErrorOf(kind, printed, truth).norm(), 0.1 * scale);
      }
    }
  }
  // The position measurement observes the position part only: LIEKF and
  // MEKF remove it to second order.
  for (FilterKind kind : {FilterKind::kLeftInvariant, FilterKind::kMultiplicative}) {
    for (double scale : {1e-2, 1e-3}) {
      const SE3d truth = RandomElement<SE3d>(rng, AngleRegime::kRandom, 2.0);
      Vector6 e = Vector6::Zero();
      e.tail<3>() = scale * Eigen::Vector3d(0.6, -0.48, 0.64);
      Se3Filter filter(kind, EstimateWithError(kind, truth, e), Matrix6::Identity());
      filter.UpdatePosition(truth.vector(0), tiny);
      EXPECT_LT(ErrorOf(kind, filter.estimate(), truth).norm(), 10 * scale * scale)
          << FilterKindName(kind);
    }
  }
}

TEST(Se3Filter, ErrorToPoseAxesMatchesThePoseAxesError) {
  std::mt19937 rng(6);
  for (FilterKind kind : kKinds) {
    for (const SE3d& estimate : Estimates(rng)) {
      const auto pose_axes = [&](const Vector6& e) {
        return PoseAxesError(estimate, TruthWithError(kind, estimate, e));
      };
      EXPECT_LT((ErrorToPoseAxes(kind, estimate) - CentralDifference<6, 6>(pose_axes))
                    .cwiseAbs()
                    .maxCoeff(),
                kTolerance)
          << FilterKindName(kind);
    }
  }
}

TEST(Se3Filter, InvariantJacobiansDoNotDependOnTheEstimateMekfsDo) {
  std::mt19937 rng(4);
  const SE3d a = RandomElement<SE3d>(rng, AngleRegime::kRandom, 2.0);
  const SE3d b = RandomElement<SE3d>(rng, AngleRegime::kRandom, 2.0);
  const Vector6 u = (Vector6() << 0.1, -0.2, 0.3, 1.0, 0.0, 0.2).finished();
  const Eigen::Vector3d p(1, 2, 3);
  const auto differs = [](const auto& x, const auto& y) {
    return (x - y).cwiseAbs().maxCoeff() > 1e-6;
  };
  EXPECT_FALSE(differs(ProcessJacobiansOf(FilterKind::kLeftInvariant, a, u, 0.01).F,
                       ProcessJacobiansOf(FilterKind::kLeftInvariant, b, u, 0.01).F));
  EXPECT_FALSE(differs(PositionJacobians(FilterKind::kLeftInvariant, a).H,
                       PositionJacobians(FilterKind::kLeftInvariant, b).H));
  EXPECT_FALSE(differs(ProcessJacobiansOf(FilterKind::kRightInvariant, a, u, 0.01).F,
                       ProcessJacobiansOf(FilterKind::kRightInvariant, b, u, 0.01).F));
  EXPECT_FALSE(differs(LandmarkJacobians(FilterKind::kRightInvariant, a, p).H,
                       LandmarkJacobians(FilterKind::kRightInvariant, b, p).H));
  EXPECT_TRUE(differs(ProcessJacobiansOf(FilterKind::kMultiplicative, a, u, 0.01).F,
                      ProcessJacobiansOf(FilterKind::kMultiplicative, b, u, 0.01).F));
  EXPECT_TRUE(differs(LandmarkJacobians(FilterKind::kMultiplicative, a, p).H,
                      LandmarkJacobians(FilterKind::kMultiplicative, b, p).H));
}

// The scenario transformed by a group element G: for the left-invariant
// error, truth and estimate and position measurements left-multiplied by G
// (same body inputs); for the right-invariant error, truth and estimate
// right-multiplied by a rotation G, inputs Ad(G^-1) u and landmark
// measurements G^-1 y (isotropic noise keeps its covariance). The errors are
// unchanged for the invariant filters; not for the MEKF.
std::vector<Vector6> ErrorsOfRun(FilterKind kind, const Scenario& s,
                                 Measurement measurement, const SE3d& g,
                                 bool left_action) {
  const Vector6 e0 = (Vector6() << 0.3, -0.2, 0.4, 0.5, 0.2, -0.3).finished();
  const SE3d start =
      left_action ? g * EstimateWithError(kind, s.truth[0], e0)
                  : EstimateWithError(kind, s.truth[0], e0) * g;
  Matrix6 p0 = Matrix6::Identity() * 0.1;
  Se3Filter filter(kind, start, p0);
  std::vector<Vector6> errors;
  const Eigen::Matrix3d r = s.measurement_variance * Eigen::Matrix3d::Identity();
  for (size_t k = 1; k < s.truth.size(); ++k) {
    const Vector6 u = left_action ? s.inputs[k - 1] : Vector6(g.Inverse().Adjoint() * s.inputs[k - 1]);
    filter.Predict(u, s.dt, s.input_variances);
    if (k % s.correction_stride == 0) {
      const size_t c = k / s.correction_stride - 1;
      if (measurement == Measurement::kPosition) {
        filter.UpdatePosition(left_action ? g.Act(s.positions[c]) : s.positions[c], r);
      } else {
        std::vector<Eigen::Vector3d> y = s.landmark_measurements[c];
        if (!left_action) {
          for (Eigen::Vector3d& v : y) v = g.rotation().transpose() * v;
        }
        filter.UpdateLandmarks(s.landmarks.data(), y.data(),
                               static_cast<int>(y.size()), r);
      }
    }
    const SE3d truth = left_action ? g * s.truth[k] : s.truth[k] * g;
    errors.push_back(ErrorOf(kind, filter.estimate(), truth));
  }
  return errors;
}

double LargestDifference(const std::vector<Vector6>& a, const std::vector<Vector6>& b) {
  double largest = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    largest = std::max(largest, (a[k] - b[k]).cwiseAbs().maxCoeff());
  }
  return largest;
}

TEST(Se3Filter, InvariantFiltersErrorsDoNotDependOnTheTrajectory) {
  ScenarioOptions options;
  options.duration = 5.0;
  const Scenario s = Simulate(options);
  std::mt19937 rng(5);
  const SE3d g = RandomElement<SE3d>(rng, AngleRegime::kRandom, 3.0);
  Vector6 rotation_only = Vector6::Zero();
  rotation_only.head<3>() = Eigen::Vector3d(0.7, -1.1, 0.4);
  const SE3d rotation = SE3d::Exp(rotation_only);
  // Rounding of 500 steps of order-one products: 1e-11 leaves margin.
  EXPECT_LT(LargestDifference(
                ErrorsOfRun(FilterKind::kLeftInvariant, s, Measurement::kPosition,
                            SE3d::Identity(), true),
                ErrorsOfRun(FilterKind::kLeftInvariant, s, Measurement::kPosition, g, true)),
            1e-11);
  EXPECT_LT(LargestDifference(
                ErrorsOfRun(FilterKind::kRightInvariant, s, Measurement::kLandmarks,
                            SE3d::Identity(), false),
                ErrorsOfRun(FilterKind::kRightInvariant, s, Measurement::kLandmarks,
                            rotation, false)),
            1e-11);
  EXPECT_GT(LargestDifference(
                ErrorsOfRun(FilterKind::kMultiplicative, s, Measurement::kPosition,
                            SE3d::Identity(), true),
                ErrorsOfRun(FilterKind::kMultiplicative, s, Measurement::kPosition, g, true)),
            1e-4);
  EXPECT_GT(LargestDifference(
                ErrorsOfRun(FilterKind::kMultiplicative, s, Measurement::kLandmarks,
                            SE3d::Identity(), false),
                ErrorsOfRun(FilterKind::kMultiplicative, s, Measurement::kLandmarks,
                            rotation, false)),
            1e-4);
}

struct Pairing {
  FilterKind kind;
  Measurement measurement;
};
constexpr Pairing kPairings[] = {
    {FilterKind::kLeftInvariant, Measurement::kPosition},
    {FilterKind::kMultiplicative, Measurement::kPosition},
    {FilterKind::kRightInvariant, Measurement::kLandmarks},
    {FilterKind::kMultiplicative, Measurement::kLandmarks}};

TEST(Se3Filter, TinyNoiseAndASmallInitialErrorConvergeToTheTruth) {
  ScenarioOptions options;
  options.sigma_gyro = options.sigma_velocity = options.sigma_measurement = 1e-4;
  const Scenario s = Simulate(options);
  for (const Pairing& p : kPairings) {
    FilterRunOptions run;
    run.kind = run.initial_error_kind = p.kind;
    run.measurement = p.measurement;
    run.initial_covariance = 0.01 * Matrix6::Identity();
    run.initial_error = (Vector6() << 0.05, -0.05, 0.08, 0.1, -0.1, 0.05).finished();
    const FilterRun result = RunFilter(s, run);
    SCOPED_TRACE(FilterKindName(p.kind));
    // At the end: within a few noise sigmas (1e-4) of the truth.
    EXPECT_LT(result.attitude_errors.back(), 1e-3);
    EXPECT_LT(result.position_errors.back(), 1e-3);
  }
}

TEST(Se3Filter, MeanNeesOverFiftyTrialsIsInsideTheNinetyNinePercentBand) {
  // Default noise (0.05), initial errors drawn from P0 = 0.05^2 1 in each
  // filter's own error; the NEES at each correction time averaged over 50
  // trials, against the two-sided 99% band of chi2(6 * 50) / 50.
  constexpr int kTrials = 50;
  const double lower = ChiSquaredQuantile(6 * kTrials, 0.005) / kTrials;
  const double upper = ChiSquaredQuantile(6 * kTrials, 0.995) / kTrials;
  const Matrix6 p0 = 0.05 * 0.05 * Matrix6::Identity();
  const Eigen::LLT<Matrix6> sqrt_p0(p0);
  for (const Pairing& p : kPairings) {
    std::vector<double> mean;
    for (int trial = 0; trial < kTrials; ++trial) {
      ScenarioOptions options;
      options.seed = 100 + trial;
      const Scenario s = Simulate(options);
      std::mt19937 rng(200 + trial);
      std::normal_distribution<double> normal;
      FilterRunOptions run;
      run.kind = run.initial_error_kind = p.kind;
      run.measurement = p.measurement;
      run.initial_covariance = p0;
      run.initial_error = sqrt_p0.matrixL() * Vector6::NullaryExpr([&] { return normal(rng); });
      const FilterRun result = RunFilter(s, run);
      mean.resize(result.nees.size(), 0.0);
      for (size_t k = 0; k < mean.size(); ++k) mean[k] += result.nees[k] / kTrials;
    }
    int inside = 0, checked = 0;
    for (size_t k = 10; k < mean.size(); k += 10, ++checked) {
      if (mean[k] >= lower && mean[k] <= upper) ++inside;
    }
    SCOPED_TRACE(FilterKindName(p.kind));
    // A consistent filter's averaged NEES leaves the 99% band at about 1% of
    // the correction times; 90% inside allows for the correlation between
    // neighbouring times.
    EXPECT_GE(inside, 0.9 * checked) << inside << " of " << checked;
  }
}

}  // namespace
}  // namespace lieslam::filter
