// The keyframe factor (lieslam/factors/preintegrated_imu_factor.h): every
// tangent Jacobian of the left-invariant, right-invariant and Forster errors,
// for both perturbations, against central differences through the manifold's
// Plus at non-zero residuals with a non-zero bias correction, at states with
// rotation angles random, near zero and near pi, on intervals with slow
// rates, several radians per keyframe and more than a second; zero residual
// at the prediction; and the exact equality of the left- and right-invariant
// costs at the linearization bias.
#include <random>

#include <gtest/gtest.h>

#include "lieslam/factors/preintegrated_imu_factor.h"
#include "lieslam/imu/preintegration.h"
#include "testing/imu_samples.h"
#include "testing/jacobian_check.h"
#include "testing/random_states.h"

namespace lieslam {
namespace {

using Group = ExtendedPoseBiasd;
using imu::ImuInput;
using testing::AngleRegime;
using Matrix15 = Eigen::Matrix<double, 15, 15>;
using Vector15 = Eigen::Matrix<double, 15, 1>;

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
const imu::ImuNoiseDensity kNoise{2e-3, 2e-2, 2e-4, 3e-3};
constexpr PreintegratedError kErrors[] = {PreintegratedError::kLeftInvariant,
                                          PreintegratedError::kRightInvariant,
                                          PreintegratedError::kForster};

PreintegratedMotion MotionFor(PreintegratedError error,
                              const std::vector<ImuInput>& samples,
                              const Eigen::Vector3d& bg,
                              const Eigen::Vector3d& ba) {
  if (error == PreintegratedError::kForster) {
    imu::ForsterPreintegration p(bg, ba, kNoise);
    for (const ImuInput& u : samples) p.Integrate(u);
    return p.Motion();
  }
  imu::ImuPreintegration p(bg, ba, kNoise);
  for (const ImuInput& u : samples) p.Integrate(u);
  return p.Motion(error);
}

std::vector<testing::SampleStreamOptions> Intervals() {
  testing::SampleStreamOptions slow;
  slow.rate_scale = 1e-7;
  testing::SampleStreamOptions fast;
  fast.count = 200;
  fast.spin = Eigen::Vector3d(4.0, 0.0, -3.0);  // 5 rad in 1 s
  testing::SampleStreamOptions long_interval;
  long_interval.count = 150;
  long_interval.dt = 0.01;  // 1.5 s
  return {slow, fast, long_interval};
}

template <Perturbation kSide>
void ExpectJacobiansMatch(PreintegratedError error) {
  using Manifold = PerturbationManifold<Group, kSide>;
  const Manifold manifold;
  std::mt19937 rng(41);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const testing::SampleStreamOptions& interval : Intervals()) {
    const std::vector<ImuInput> samples = testing::RandomSamples(rng, interval);
    const Eigen::Vector3d bg(0.01, -0.02, 0.015), ba(0.05, -0.1, 0.08);
    PreintegratedMotion motion = MotionFor(error, samples, bg, ba);
    imu::ImuPreintegration prediction(bg, ba, kNoise);
    for (const ImuInput& u : samples) prediction.Integrate(u);
    // An order-one whitening (cond <= 100): the check then measures the
    // Jacobians on the error's own scale rather than on 1/sigma ~ 1e4.
    motion.sqrt_information =
        Matrix15(testing::RandomInformation<15>(rng).llt().matrixU()) / 10.0;
    const PreintegratedImuFactor<kSide> factor(&motion, error, kGravity);
    for (AngleRegime regime : testing::kAllRegimes) {
      Group x_i = testing::RandomElement<Group>(rng, regime, 2.0);
      // A bias correction of a few hundredths, and an error of ~0.1 in
      // every component of X_j.
      x_i.bias(epb::kGyro) = bg + 0.02 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      x_i.bias(epb::kAccel) = ba + 0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      Group::Tangent offset;
      for (int k = 0; k < 15; ++k) offset(k) = 0.06 * normal(rng);
      const Group x_j = prediction.Predict(x_i, kGravity) * Group::Exp(offset);
      double xi_data[16], xj_data[16];
      x_i.ToArray(xi_data);
      x_j.ToArray(xj_data);
      EXPECT_TRUE(testing::TangentJacobiansMatchNumeric(
          factor, {xi_data, xj_data}, {&manifold, &manifold}))
          << PreintegratedErrorName(error) << " " << PerturbationName(kSide)
          << " " << testing::AngleRegimeName(regime) << " interval of "
          << samples.size() << " samples";
    }
  }
}

TEST(PreintegratedImuFactor, JacobiansMatchCentralDifferences) {
  for (PreintegratedError error : kErrors) {
    ExpectJacobiansMatch<Perturbation::kRight>(error);
    ExpectJacobiansMatch<Perturbation::kLeft>(error);
  }
}

TEST(PreintegratedImuFactor, ZeroAtTheNoiseFreePrediction) {
  std::mt19937 rng(43);
  const std::vector<ImuInput> samples = testing::RandomSamples(rng, {});
  const Eigen::Vector3d bg(0.01, 0.0, 0.0), ba(0.0, 0.1, 0.0);
  imu::ImuPreintegration invariant(bg, ba, kNoise);
  imu::ForsterPreintegration forster(bg, ba, kNoise);
  for (const ImuInput& u : samples) {
    invariant.Integrate(u);
    forster.Integrate(u);
  }
  Group x_i = testing::RandomElement<Group>(rng, AngleRegime::kRandom, 2.0);
  x_i.bias(epb::kGyro) = bg;
  x_i.bias(epb::kAccel) = ba;
  for (PreintegratedError error : kErrors) {
    const bool is_forster = error == PreintegratedError::kForster;
    const PreintegratedMotion motion =
        is_forster ? forster.Motion() : invariant.Motion(error);
    const Group x_j = is_forster ? forster.Predict(x_i, kGravity)
                                 : invariant.Predict(x_i, kGravity);
    const PreintegratedImuFactor<Perturbation::kRight> factor(&motion, error,
                                                              kGravity);
    const Vector15 e = factor.Error(x_i, x_j, nullptr, nullptr);
    EXPECT_LT(e.norm(), 1e-12) << PreintegratedErrorName(error);
  }
}

// The two invariant errors are e_R = Ad(U) e_L with covariances
// Ad(Upsilon) P Ad(Upsilon)^T and P: at the linearization bias (U = Upsilon)
// the whitened costs are equal at any states, the keyframe form of the
// collapse of the six approaches; a bias correction breaks it at second order.
TEST(PreintegratedImuFactor, InvariantCostsAgreeAtTheLinearizationBias) {
  std::mt19937 rng(47);
  const std::vector<ImuInput> samples = testing::RandomSamples(rng, {});
  const Eigen::Vector3d bg(0.01, -0.01, 0.0), ba(0.0, 0.1, -0.1);
  imu::ImuPreintegration p(bg, ba, kNoise);
  for (const ImuInput& u : samples) p.Integrate(u);
  const PreintegratedMotion left = p.Motion(PreintegratedError::kLeftInvariant);
  const PreintegratedMotion right =
      p.Motion(PreintegratedError::kRightInvariant);
  const PreintegratedImuFactor<Perturbation::kRight> left_factor(
      &left, PreintegratedError::kLeftInvariant, kGravity);
  const PreintegratedImuFactor<Perturbation::kLeft> right_factor(
      &right, PreintegratedError::kRightInvariant, kGravity);
  const auto cost = [](const ceres::CostFunction& f, const Group& a,
                       const Group& b) {
    double da[16], db[16];
    a.ToArray(da);
    b.ToArray(db);
    const double* parameters[] = {da, db};
    Vector15 r;
    f.Evaluate(parameters, r.data(), nullptr);
    return r.squaredNorm();
  };
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Group x_i = testing::RandomElement<Group>(rng, AngleRegime::kRandom, 2.0);
    x_i.bias(epb::kGyro) = bg;
    x_i.bias(epb::kAccel) = ba;
    Group::Tangent offset;
    for (int k = 0; k < 15; ++k) offset(k) = 0.01 * normal(rng);
    const Group x_j = p.Predict(x_i, kGravity) * Group::Exp(offset);
    const double l = cost(left_factor, x_i, x_j);
    EXPECT_GT(l, 1.0);
    EXPECT_NEAR(cost(right_factor, x_i, x_j), l, 1e-9 * l);
  }
}

}  // namespace
}  // namespace lieslam
