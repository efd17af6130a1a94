// Group identities for every lieslam group (docs/THEORY.md Section 1), at random
// points, near zero angle and near pi.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "testing/groups.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;
using testing::kAllRegimes;
using testing::RandomElement;
using testing::RandomTangent;

// Tolerances. Closed-form identities (round trips, adjoint, inverse
// products) involve a few dozen flops on entries of order 1-10, so rounding
// stays below 1e-13; 1e-11 is a margin of 100. The central-difference
// Jacobian checks (step 1e-5) have truncation and rounding errors of about
// 1e-10 each, so they use 1e-9 relative to max(1, |J|).
constexpr double kExactTolerance = 1e-11;
constexpr double kNumericStep = 1e-5;
constexpr double kNumericTolerance = 1e-9;
constexpr int kSamplesPerRegime = 20;

template <class A, class B>
double MaxAbsDiff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

template <class A>
double Scale(const A& a) {
  return std::max(1.0, a.cwiseAbs().maxCoeff());
}

// Eigen's matrix exponential (Pade with scaling and squaring), on dynamic
// sizes: one instantiation for all groups instead of one per matrix size.
Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& a) { return a.exp(); }

template <class G>
class GroupTest : public ::testing::Test {};

TYPED_TEST_SUITE(GroupTest, testing::AllGroups);

TYPED_TEST(GroupTest, LogOfExpIsIdentity) {
  using G = TypeParam;
  std::mt19937 rng(1);
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const typename G::Tangent xi = RandomTangent<G>(rng, regime);
      EXPECT_LE(MaxAbsDiff(G::Exp(xi).Log(), xi), kExactTolerance * Scale(xi))
          << testing::AngleRegimeName(regime) << " xi " << xi.transpose();
    }
  }
}

TYPED_TEST(GroupTest, ExpOfLogIsIdentity) {
  using G = TypeParam;
  std::mt19937 rng(2);
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const G x = RandomElement<G>(rng, regime);
      EXPECT_LE(MaxAbsDiff(G::Exp(x.Log()).Matrix(), x.Matrix()),
                kExactTolerance * Scale(x.Matrix()))
          << testing::AngleRegimeName(regime);
    }
  }
}

TYPED_TEST(GroupTest, ExpMatchesMatrixExponentialOfHat) {
  using G = TypeParam;
  std::mt19937 rng(3);
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const typename G::Tangent xi = RandomTangent<G>(rng, regime);
      const typename G::MatrixType expected = MatrixExponential(G::Hat(xi));
      EXPECT_LE(MaxAbsDiff(G::Exp(xi).Matrix(), expected),
                kExactTolerance * Scale(expected));
      EXPECT_LE(MaxAbsDiff(G::Vee(G::Hat(xi)), xi), 0.0);
    }
  }
}

TYPED_TEST(GroupTest, InverseAndComposeMatchMatrices) {
  using G = TypeParam;
  std::mt19937 rng(4);
  for (AngleRegime regime : kAllRegimes) {
    const G a = RandomElement<G>(rng, regime);
    const G b = RandomElement<G>(rng, AngleRegime::kRandom);
    EXPECT_LE(MaxAbsDiff((a * b).Matrix(), a.Matrix() * b.Matrix()),
              kExactTolerance * Scale(a.Matrix()) * Scale(b.Matrix()));
    EXPECT_LE(MaxAbsDiff((a * a.Inverse()).Matrix(), G::MatrixType::Identity()),
              kExactTolerance * Scale(a.Matrix()));
  }
}

// X Exp(xi) X^{-1} = Exp(Ad(X) xi), and X xi^ X^{-1} = (Ad(X) xi)^.
TYPED_TEST(GroupTest, AdjointConjugates) {
  using G = TypeParam;
  std::mt19937 rng(5);
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const G x = RandomElement<G>(rng, regime);
      const typename G::Tangent xi = RandomTangent<G>(rng, regime, 0.5);
      const typename G::MatrixType lhs =
          (x * G::Exp(xi) * x.Inverse()).Matrix();
      const typename G::MatrixType rhs = G::Exp(x.Adjoint() * xi).Matrix();
      EXPECT_LE(MaxAbsDiff(lhs, rhs), kExactTolerance * Scale(rhs) * 10)
          << testing::AngleRegimeName(regime);
      EXPECT_LE(MaxAbsDiff(x.Matrix() * G::Hat(xi) * x.Inverse().Matrix(),
                           G::Hat(x.Adjoint() * xi)),
                kExactTolerance * Scale(x.Matrix()) * Scale(xi));
    }
  }
}

// ad(a) b = vee(a^ b^ - b^ a^).
TYPED_TEST(GroupTest, SmallAdjointIsTheLieBracket) {
  using G = TypeParam;
  std::mt19937 rng(6);
  for (int n = 0; n < kSamplesPerRegime; ++n) {
    const typename G::Tangent a = RandomTangent<G>(rng, AngleRegime::kRandom);
    const typename G::Tangent b = RandomTangent<G>(rng, AngleRegime::kRandom);
    const typename G::Tangent bracket =
        G::Vee(G::Hat(a) * G::Hat(b) - G::Hat(b) * G::Hat(a));
    EXPECT_LE(MaxAbsDiff(G::ad(a) * b, bracket), kExactTolerance * 10);
  }
}

// Column k of J_l(xi) is the central difference of
// Log(Exp(xi + h e_k) Exp(xi)^{-1}) / h; J_r the right-side twin
// Log(Exp(xi)^{-1} Exp(xi + h e_k)).
TYPED_TEST(GroupTest, JacobiansMatchCentralDifferences) {
  using G = TypeParam;
  std::mt19937 rng(7);
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const typename G::Tangent xi = RandomTangent<G>(rng, regime);
      const G x_inv = G::Exp(xi).Inverse();
      typename G::Jacobian left_numeric;
      typename G::Jacobian right_numeric;
      for (int k = 0; k < G::kDof; ++k) {
        typename G::Tangent h = G::Tangent::Zero();
        h(k) = kNumericStep;
        const G plus = G::Exp(xi + h);
        const G minus = G::Exp(xi - h);
        left_numeric.col(k) =
            ((plus * x_inv).Log() - (minus * x_inv).Log()) / (2 * kNumericStep);
        right_numeric.col(k) =
            ((x_inv * plus).Log() - (x_inv * minus).Log()) / (2 * kNumericStep);
      }
      EXPECT_LE(MaxAbsDiff(G::Jl(xi), left_numeric),
                kNumericTolerance * Scale(left_numeric))
          << testing::AngleRegimeName(regime) << "\n"
          << G::Jl(xi) << "\n"
          << left_numeric;
      EXPECT_LE(MaxAbsDiff(G::Jr(xi), right_numeric),
                kNumericTolerance * Scale(right_numeric))
          << testing::AngleRegimeName(regime);
    }
  }
}

// J_l = sum_n ad(xi)^n / (n+1)!, an independent check of the Q blocks.
TYPED_TEST(GroupTest, LeftJacobianMatchesSeries) {
  using G = TypeParam;
  std::mt19937 rng(8);
  for (AngleRegime regime : kAllRegimes) {
    const typename G::Tangent xi = RandomTangent<G>(rng, regime);
    const typename G::Jacobian ad = G::ad(xi);
    typename G::Jacobian term = G::Jacobian::Identity();
    typename G::Jacobian series = term;
    for (int n = 1; n < 60; ++n) {
      term = term * ad / static_cast<double>(n + 1);
      series += term;
    }
    EXPECT_LE(MaxAbsDiff(G::Jl(xi), series), kExactTolerance * Scale(series))
        << testing::AngleRegimeName(regime);
  }
}

TYPED_TEST(GroupTest, JacobianIdentities) {
  using G = TypeParam;
  std::mt19937 rng(9);
  const typename G::Jacobian identity = G::Jacobian::Identity();
  for (AngleRegime regime : kAllRegimes) {
    for (int n = 0; n < kSamplesPerRegime; ++n) {
      const typename G::Tangent xi = RandomTangent<G>(rng, regime);
      const typename G::Jacobian jl = G::Jl(xi);
      const typename G::Jacobian jr = G::Jr(xi);
      EXPECT_LE(MaxAbsDiff(jl, G::Exp(xi).Adjoint() * jr),
                kExactTolerance * Scale(jl));
      EXPECT_LE(MaxAbsDiff(jl * G::JlInv(xi), identity), kExactTolerance);
      EXPECT_LE(MaxAbsDiff(jr * G::JrInv(xi), identity), kExactTolerance);
      EXPECT_LE(MaxAbsDiff(G::JlInv(xi) * G::Exp(xi).Adjoint(), G::JrInv(xi)),
                kExactTolerance * Scale(jl));
    }
  }
}

TEST(SE3Test, ActIsTheHomogeneousProduct) {
  std::mt19937 rng(10);
  const SE3d x = RandomElement<SE3d>(rng, AngleRegime::kRandom);
  const Eigen::Vector3d p(0.3, -1.2, 2.5);
  const Eigen::Vector4d expected = x.Matrix() * p.homogeneous();
  EXPECT_LE(MaxAbsDiff(x.Act(p), expected.head<3>()), kExactTolerance);
}

TEST(SE23Test, ActUsesThePosition) {
  std::mt19937 rng(11);
  const SE23d x = RandomElement<SE23d>(rng, AngleRegime::kRandom);
  const Eigen::Vector3d p(0.3, -1.2, 2.5);
  Eigen::Matrix<double, 5, 1> homogeneous;
  homogeneous << p, 0.0, 1.0;
  const Eigen::Matrix<double, 5, 1> expected = x.Matrix() * homogeneous;
  EXPECT_LE(MaxAbsDiff(x.Act(p), expected.head<3>()), kExactTolerance);
}

TEST(SE2Test, ActIsTheHomogeneousProduct) {
  std::mt19937 rng(12);
  const SE2d x = RandomElement<SE2d>(rng, AngleRegime::kRandom);
  const Eigen::Vector2d p(0.3, -1.2);
  const Eigen::Vector3d expected = x.Matrix() * p.homogeneous();
  EXPECT_LE(MaxAbsDiff(x.Act(p), expected.head<2>()), kExactTolerance);
}

TEST(ConstructionTest, QuaternionFromOutsideDataIsRenormalized) {
  const SE3d x(Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0),
               Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(x.quaternion().norm(), 1.0);
  const SE2d y = SE2d::FromComplexAndVectors(Eigen::Vector2d(0.0, 3.0),
                                             Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(y.complex().norm(), 1.0);
}

TEST(ConstructionTest, MapViewsShareStorage) {
  double data[16] = {0, 0, 0, 1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  ExtendedPoseBias<double, MutableMap> view(data);
  EXPECT_EQ(view.vector(epb::kPosition)(0), 4.0);
  EXPECT_EQ(view.bias(epb::kAccel)(2), 12.0);
  view.bias(epb::kGyro)(0) = -1.0;
  EXPECT_EQ(data[10], -1.0);
  const ExtendedPoseBiasd copy = ExtendedPoseBias<double, ConstMap>(data);
  EXPECT_EQ(copy.bias(epb::kGyro)(0), -1.0);
  view = ExtendedPoseBiasd::Identity();
  EXPECT_EQ(data[4], 0.0);
  EXPECT_EQ(data[3], 1.0);
}

}  // namespace
}  // namespace lieslam
