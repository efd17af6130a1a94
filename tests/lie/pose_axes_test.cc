// TangentToPoseAxes (lieslam/lie/pose_axes.h) against central differences of
// PoseAxesError of Plus(X, d) from X: attitude Log(C^T C(d)) about the body
// axes, vectors and biases as differences in the world, for SE(2),
// SE(3) and the 15-DOF state, both perturbations, at estimates in the three
// angle regimes and metres from the origin (where the left tangent's lever
// arm matters).
#include "lieslam/lie/pose_axes.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;

template <class Group>
Group Plus(const Group& x, const typename Group::Tangent& d, Perturbation side) {
  return side == Perturbation::kRight ? Group(x * Group::Exp(d))
                                      : Group(Group::Exp(d) * x);
}

template <class Group>
void ExpectFirstOrderMap() {
  std::mt19937 rng(5);
  for (AngleRegime regime : testing::kAllRegimes) {
    for (Perturbation side : {Perturbation::kLeft, Perturbation::kRight}) {
      // Translations of a few metres: the left lever arm is then of order 1.
      const Group x = testing::RandomElement<Group>(rng, regime, 3.0);
      const auto a = TangentToPoseAxes(x, side);
      // Step 1e-6: truncation error ~ h^2 |f'''| ~ 1e-12 with |x| ~ 3;
      // rounding ~ 1e-16 * 3 / h ~ 1e-9, which sets the tolerance.
      const double h = 1e-6;
      for (int k = 0; k < Group::kDof; ++k) {
        typename Group::Tangent plus = Group::Tangent::Zero();
        plus(k) = h;
        const typename Group::Tangent minus = -plus;
        const Group x_plus = Plus(x, plus, side);
        const Group x_minus = Plus(x, minus, side);
        const Eigen::VectorXd column =
            (PoseAxesError(x, x_plus) - PoseAxesError(x, x_minus)) / (2 * h);
        EXPECT_LT((column - a.col(k)).cwiseAbs().maxCoeff(), 1e-8)
            << testing::AngleRegimeName(regime) << " "
            << PerturbationName(side) << " column " << k;
      }
    }
  }
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheSE2Tangent) {
  ExpectFirstOrderMap<SE2d>();
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheSE3Tangent) {
  ExpectFirstOrderMap<SE3d>();
}

TEST(TangentToPoseAxes, IsTheFirstOrderMapOfTheExtendedPoseBiasTangent) {
  ExpectFirstOrderMap<ExtendedPoseBiasd>();
}

}  // namespace
}  // namespace lieslam
