// The group templates compile for ceres::Jet: an autodiff twin of
// r = Log(A^{-1} B) matches the analytic tangent Jacobians
// dr/dB = J_r^{-1}(r) (right perturbation of B) and
// dr/dA = -J_l^{-1}(r) (right perturbation of A).
#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/manifold.h"
#include "lieslam/lie/se2.h"
#include "lieslam/lie/se3.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using testing::AngleRegime;
using testing::RandomElement;

template <class G>
struct RelativeLog {
  template <typename T>
  bool operator()(const T* a_data, const T* b_data, T* residual) const {
    using GT = typename G::template Rebind<T>;
    const GT a{typename GT::template ViewType<ConstMap>(a_data)};
    const GT b{typename GT::template ViewType<ConstMap>(b_data)};
    Eigen::Map<typename GT::Tangent>{residual} = (a.Inverse() * b).Log();
    return true;
  }
};

template <class G>
class JetTest : public ::testing::Test {};
using Groups = ::testing::Types<SE2d, SE3d, ExtendedPoseBiasd>;
TYPED_TEST_SUITE(JetTest, Groups);

TYPED_TEST(JetTest, AutodiffOfRelativeLogMatchesAnalytic) {
  using G = TypeParam;
  constexpr int P = G::kNumParameters;
  constexpr int D = G::kDof;
  // Autodiff is exact to rounding; the products with PlusJacobian add a few
  // flops, so 1e-12 relative to max(1, |J|).
  constexpr double kTolerance = 1e-12;
  std::mt19937 rng(31);
  for (AngleRegime regime : testing::kAllRegimes) {
    const G a = RandomElement<G>(rng, regime);
    const G b = a * RandomElement<G>(rng, AngleRegime::kRandom, 0.5);
    double a_data[P];
    double b_data[P];
    a.ToArray(a_data);
    b.ToArray(b_data);
    ceres::AutoDiffCostFunction<RelativeLog<G>, D, P, P> cost(
        new RelativeLog<G>());
    RowMajorMatrix<double, D, P> ja;
    RowMajorMatrix<double, D, P> jb;
    double* jacobians[2] = {ja.data(), jb.data()};
    const double* parameters[2] = {a_data, b_data};
    typename G::Tangent r;
    ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
    const typename G::Tangent expected_r = (a.Inverse() * b).Log();
    EXPECT_LE((r - expected_r).cwiseAbs().maxCoeff(), kTolerance);

    const Eigen::Matrix<double, D, D> ja_tangent = ja * a.RightPlusJacobian();
    const Eigen::Matrix<double, D, D> jb_tangent = jb * b.RightPlusJacobian();
    const Eigen::Matrix<double, D, D> ja_expected = -G::JlInv(r);
    const Eigen::Matrix<double, D, D> jb_expected = G::JrInv(r);
    const double scale = std::max(1.0, jb_expected.cwiseAbs().maxCoeff());
    EXPECT_LE((ja_tangent - ja_expected).cwiseAbs().maxCoeff(),
              kTolerance * scale)
        << testing::AngleRegimeName(regime);
    EXPECT_LE((jb_tangent - jb_expected).cwiseAbs().maxCoeff(),
              kTolerance * scale)
        << testing::AngleRegimeName(regime);
  }
}

}  // namespace
}  // namespace lieslam
