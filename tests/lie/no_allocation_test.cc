// Exp, Log, Ad, Jl, Jr and the manifold Jacobians allocate nothing on the
// heap (fixed-size Eigen types only): this binary counts calls to the global
// operator new while they run (testing/allocation_counter.h).
#include <gtest/gtest.h>

#include <random>

#include "lieslam/lie/manifold.h"
#include "lieslam/lie/stiefel_manifold.h"
#include "testing/allocation_counter.h"
#include "testing/groups.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

template <class G>
class NoAllocationTest : public ::testing::Test {};
TYPED_TEST_SUITE(NoAllocationTest, testing::AllGroups);

TYPED_TEST(NoAllocationTest, GroupOperationsDoNotAllocate) {
  using G = TypeParam;
  std::mt19937 rng(41);
  const typename G::Tangent xi =
      testing::RandomTangent<G>(rng, testing::AngleRegime::kRandom);
  double ambient[G::kNumParameters];
  double tangent_jacobian[G::kDof * G::kDof];
  double ambient_jacobian[G::kDof * G::kNumParameters];
  const RightPerturbation<G> right;
  const LeftPerturbation<G> left;

  const long before = testing::AllocationCount();
  const G x = G::Exp(xi);
  typename G::Tangent sum = x.Log();
  typename G::Jacobian product = x.Adjoint() * G::Jl(xi) * G::Jr(xi) *
                                 G::JlInv(xi) * G::JrInv(xi) * G::ad(xi);
  x.ToArray(ambient);
  right.Plus(ambient, xi.data(), ambient);
  left.Plus(ambient, xi.data(), ambient);
  right.PlusJacobian(ambient, ambient_jacobian);
  left.MinusJacobian(ambient, ambient_jacobian);
  right.Minus(ambient, ambient, tangent_jacobian);
  RightPerturbation<G>::template TangentToAmbient<G::kDof>(x, product,
                                                           ambient_jacobian);
  const long after = testing::AllocationCount();

  EXPECT_EQ(after - before, 0);
  // Keep the results observable so that nothing is optimized away.
  EXPECT_TRUE(std::isfinite(sum.sum() + product.sum() + ambient_jacobian[0]));
}

TEST(NoAllocationTest, StiefelManifoldDoesNotAllocate) {
  // The staircase's largest rank and d = 3: the largest work matrices.
  const StiefelManifold manifold(kMaxStiefelRank, 3);
  double x[kMaxStiefelRank * 3] = {};
  for (int c = 0; c < 3; ++c) x[c + kMaxStiefelRank * c] = 1.0;
  double delta[kMaxStiefelRank * 3] = {};
  for (int k = 0; k < manifold.TangentSize(); ++k) delta[k] = 0.01 * (k % 5);
  double y[kMaxStiefelRank * 3], back[kMaxStiefelRank * 3];
  static double jacobian[kMaxStiefelRank * 3 * kMaxStiefelRank * 3];
  const long before = testing::AllocationCount();
  const bool plus = manifold.Plus(x, delta, y);
  const bool minus = manifold.Minus(y, x, back);
  manifold.PlusJacobian(y, jacobian);
  manifold.MinusJacobian(y, jacobian);
  const long after = testing::AllocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(plus && minus && std::isfinite(back[0] + jacobian[0]));
}

}  // namespace
}  // namespace lieslam
