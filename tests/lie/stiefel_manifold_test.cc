// The Stiefel manifold St(d, r) of the pose-graph certificate: Ceres's
// manifold invariants (Plus, Minus and their Jacobians, by Ridders'
// differentiation), the retraction's properties (orthonormal columns,
// tangent first-order step), and refusal of bad sizes.
#include "lieslam/lie/stiefel_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>
#include <stdexcept>

namespace lieslam {
namespace {

// Ceres's matchers differentiate Plus and Minus with Ridders' method, about
// 1e-12 accurate here; 1e-9 is Ceres's tolerance in its own manifold tests.
constexpr double kManifoldTolerance = 1e-9;

// A random r x d matrix with orthonormal columns (Q of a Gaussian matrix).
Eigen::VectorXd RandomStiefel(std::mt19937& rng, int rank, int dim) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(rank, dim);
  for (int k = 0; k < a.size(); ++k) a.data()[k] = normal(rng);
  const Eigen::MatrixXd q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ() *
      Eigen::MatrixXd::Identity(rank, dim);
  return Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
}

Eigen::VectorXd RandomVector(std::mt19937& rng, int size, double scale) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(size);
  for (int k = 0; k < size; ++k) v(k) = scale * normal(rng);
  return v;
}

void CheckInvariantsAt(const ceres::Manifold& manifold, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& delta, const Eigen::VectorXd& y) {
  using namespace ceres;  // NOLINT(build/namespaces): the macro's names
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y,
                                       kManifoldTolerance);
}

class StiefelManifoldTest : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(StiefelManifoldTest, CeresManifoldInvariantsHold) {
  const auto [rank, dim] = GetParam();
  const StiefelManifold manifold(rank, dim);
  std::mt19937 rng(31 + rank * 10 + dim);
  EXPECT_EQ(manifold.TangentSize(), rank * dim - dim * (dim + 1) / 2);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd x = RandomStiefel(rng, rank, dim);
    // Steps of 0.1 to 1.5 (the matchers' errors are relative to |delta|, so
    // a tiny delta would measure rounding; Minus needs y near x, so y is a
    // moderate step away).
    const double scale = trial == 0 ? 0.1 : 0.5 * trial;
    const Eigen::VectorXd delta = RandomVector(rng, manifold.TangentSize(), scale);
    Eigen::VectorXd y(rank * dim);
    const Eigen::VectorXd step = RandomVector(rng, manifold.TangentSize(), 0.3);
    ASSERT_TRUE(manifold.Plus(x.data(), step.data(), y.data()));
    SCOPED_TRACE(::testing::Message() << "r " << rank << ", d " << dim
                                      << ", step scale " << scale);
    CheckInvariantsAt(manifold, x, delta, y);
  }
}

TEST_P(StiefelManifoldTest, PlusStaysOnTheManifoldAndMinusInvertsIt) {
  const auto [rank, dim] = GetParam();
  const StiefelManifold manifold(rank, dim);
  std::mt19937 rng(7 + rank + dim);
  const Eigen::VectorXd x = RandomStiefel(rng, rank, dim);
  for (double scale : {1e-6, 0.1, 1.0, 3.0}) {
    const Eigen::VectorXd delta = RandomVector(rng, manifold.TangentSize(), scale);
    Eigen::VectorXd y(rank * dim);
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), y.data()));
    const Eigen::Map<const Eigen::MatrixXd> ym(y.data(), rank, dim);
    // Rounding of a d x d eigen-decomposition: 1e-14; 1e-12 leaves margin.
    EXPECT_LT((ym.transpose() * ym - Eigen::MatrixXd::Identity(dim, dim))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    if (scale <= 1.0) {
      Eigen::VectorXd back(manifold.TangentSize());
      ASSERT_TRUE(manifold.Minus(y.data(), x.data(), back.data()));
      // Exact inverse up to the Lyapunov solve's rounding.
      EXPECT_LT((back - delta).cwiseAbs().maxCoeff(), 1e-10 * (1 + scale));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, StiefelManifoldTest,
                         ::testing::Values(std::make_pair(2, 2),
                                           std::make_pair(3, 2),
                                           std::make_pair(5, 2),
                                           std::make_pair(3, 3),
                                           std::make_pair(5, 3),
                                           std::make_pair(8, 3)));

TEST(StiefelManifold, RefusesBadSizes) {
  EXPECT_THROW(StiefelManifold(2, 3), std::invalid_argument);
  EXPECT_THROW(StiefelManifold(5, 1), std::invalid_argument);
  EXPECT_THROW(StiefelManifold(kMaxStiefelRank + 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace lieslam
