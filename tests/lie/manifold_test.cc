// Ceres's manifold invariants for LeftPerturbation and RightPerturbation of
// every group, and the factor-side mechanism (tangent Jacobian times
// MinusJacobian) checked with ceres::GradientChecker and with central
// differences through Plus.
#include "lieslam/lie/manifold.h"

#include <ceres/gradient_checker.h>
#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "lieslam/factors/prior_factor.h"
#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se23.h"
#include "lieslam/lie/se3.h"
#include "lieslam/lie/so2.h"
#include "lieslam/lie/so3.h"
#include "testing/jacobian_check.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;
using testing::RandomElement;
using testing::RandomTangent;

// Ceres's matchers differentiate Plus and Minus with Ridders' method, which
// is accurate to about 1e-12 here; 1e-9 is Ceres's own tolerance in its
// manifold tests.
constexpr double kManifoldTolerance = 1e-9;

template <class G>
Eigen::VectorXd Ambient(const G& x) {
  Eigen::VectorXd v(G::kNumParameters);
  x.ToArray(v.data());
  return v;
}

template <class M>
class ManifoldTest : public ::testing::Test {};

using Manifolds = ::testing::Types<
    LeftPerturbation<SO2d>, RightPerturbation<SO2d>, LeftPerturbation<SE2d>,
    RightPerturbation<SE2d>, LeftPerturbation<SO3d>, RightPerturbation<SO3d>,
    LeftPerturbation<SE3d>, RightPerturbation<SE3d>, LeftPerturbation<SE23d>,
    RightPerturbation<SE23d>, LeftPerturbation<ExtendedPoseBiasd>,
    RightPerturbation<ExtendedPoseBiasd>>;
TYPED_TEST_SUITE(ManifoldTest, Manifolds);

// Through the ceres::Manifold interface, so that Ceres's matchers (Ridders'
// differentiation of Plus and Minus, heavy templates) are compiled once, not
// once per manifold type.
void CheckInvariantsAt(const ceres::Manifold& manifold, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& delta, const Eigen::VectorXd& y) {
  // The macro names its matchers and ceres::Vector unqualified.
  using namespace ceres;  // NOLINT(build/namespaces)
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y,
                                       kManifoldTolerance);
}

template <class M>
void CheckInvariantsAt(const Eigen::VectorXd& x, std::mt19937& rng) {
  using G = typename M::GroupType;
  const M manifold;
  const Eigen::VectorXd delta =
      RandomTangent<G>(rng, AngleRegime::kRandom, 0.5);
  // y = Plus(x, small step), so that Plus(x, Minus(y, x)) returns y with the
  // same quaternion sign.
  Eigen::VectorXd y(M::kAmbient);
  const Eigen::VectorXd step =
      RandomTangent<G>(rng, AngleRegime::kRandom, 0.3) * 0.3;
  manifold.Plus(x.data(), step.data(), y.data());
  CheckInvariantsAt(manifold, x, delta, y);
}

TYPED_TEST(ManifoldTest, InvariantsHoldAtIdentityTinyNearPiAndRandom) {
  using M = TypeParam;
  using G = typename M::GroupType;
  std::mt19937 rng(21);
  const std::vector<Eigen::VectorXd> points = {
      Ambient(G::Identity()),
      Ambient(RandomElement<G>(rng, AngleRegime::kNearZero, 1e-9)),
      Ambient(RandomElement<G>(rng, AngleRegime::kNearPi)),
      Ambient(RandomElement<G>(rng, AngleRegime::kRandom)),
      Ambient(RandomElement<G>(rng, AngleRegime::kRandom, 5.0))};
  for (const Eigen::VectorXd& x : points) {
    SCOPED_TRACE(::testing::Message() << "x = " << x.transpose());
    CheckInvariantsAt<M>(x, rng);
  }
}

// The prior factor is the smallest cost function that hands Ceres a tangent
// Jacobian through TangentToAmbient; GradientChecker multiplies its ambient
// block by PlusJacobian and compares with numeric differentiation.
TYPED_TEST(ManifoldTest, TangentJacobiansReachCeresExactly) {
  using M = TypeParam;
  using G = typename M::GroupType;
  std::mt19937 rng(22);
  for (AngleRegime regime : testing::kAllRegimes) {
    const G prior = RandomElement<G>(rng, regime);
    // A state 0.3 away from the prior: non-zero residual.
    const G x = M::PlusOf(
        prior, RandomTangent<G>(rng, AngleRegime::kRandom, 0.3) * 0.3);
    const Eigen::Matrix<double, G::kDof, G::kDof> sqrt_information =
        testing::RandomInformation<G::kDof>(rng).llt().matrixU();
    const PriorFactor<G, M::kPerturbation> factor(prior, sqrt_information);
    Eigen::VectorXd state = Ambient(x);
    const M manifold;

    std::vector<double*> parameters = {state.data()};
    EXPECT_TRUE(
        testing::TangentJacobiansMatchNumeric(factor, parameters, {&manifold}));

    ceres::NumericDiffOptions numeric_options;
    numeric_options.relative_step_size = 1e-7;
    const std::vector<const ceres::Manifold*> manifolds = {&manifold};
    ceres::GradientChecker checker(&factor, &manifolds, numeric_options);
    ceres::GradientChecker::ProbeResults results;
    // Forward differences in the ambient space (GradientChecker's default)
    // are accurate to about 1e-7 relative at this step.
    EXPECT_TRUE(checker.Probe(parameters.data(), 1e-6, &results))
        << testing::AngleRegimeName(regime) << results.error_log;
  }
}

// TangentToAmbient's block product against J_tan times the whole Minus
// Jacobian, for a single row and several, in every angle regime. Both sum the
// same few products in a different order: equal to rounding (1e-15 relative
// per term; 1e-13 of the operands' scale leaves a wide margin).
template <class M, int kRows>
void CheckBlockProduct(const typename M::GroupType& x, std::mt19937& rng) {
  using G = typename M::GroupType;
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, kRows, G::kDof> tangent;
  for (int i = 0; i < tangent.size(); ++i) tangent(i) = normal(rng);
  RowMajorMatrix<double, kRows, G::kNumParameters> ambient;
  M::template TangentToAmbient<kRows>(x, tangent, ambient.data());
  const Eigen::Matrix<double, kRows, G::kNumParameters> dense =
      tangent * M::MinusJacobianAt(x);
  const double scale = tangent.norm() * M::MinusJacobianAt(x).norm();
  EXPECT_LE((ambient - dense).norm(), 1e-13 * scale);
}

TYPED_TEST(ManifoldTest, BlockProductEqualsTheDenseProduct) {
  using M = TypeParam;
  using G = typename M::GroupType;
  std::mt19937 rng(23);
  for (AngleRegime regime : testing::kAllRegimes) {
    SCOPED_TRACE(testing::AngleRegimeName(regime));
    const G x = RandomElement<G>(rng, regime, 5.0);
    CheckBlockProduct<M, 1>(x, rng);
    CheckBlockProduct<M, 7>(x, rng);
  }
}

}  // namespace
}  // namespace lieslam
