// IMU preintegration (lieslam/imu/preintegration.h): the per-sample increment
// and its derivatives, exactness for inputs constant over a sample, the
// composition of intervals, the bias Jacobians against re-integration at
// perturbed biases (near-zero rates, several radians per keyframe, intervals
// of 1 s and more, irregular sampling), the propagated covariance against a
// Monte Carlo of the noise, re-integration, and bad samples.
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "lieslam/imu/preintegration.h"
#include "testing/central_difference.h"
#include "testing/imu_samples.h"

namespace lieslam::imu {
namespace {

using testing::RandomSamples;
using testing::SampleStreamOptions;
using Vector9 = Eigen::Matrix<double, 9, 1>;

const ImuNoiseDensity kNoise{2e-3, 2e-2, 2e-4, 3e-3};

template <class Preintegration>
Preintegration Integrated(const std::vector<ImuInput>& samples,
                          const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                          const ImuNoiseDensity& noise = kNoise) {
  Preintegration p(bg, ba, noise);
  for (const ImuInput& u : samples) p.Integrate(u);
  return p;
}

TEST(SampleIncrement, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Below, at and above the series threshold t = 1, and near pi.
  for (double angle : {1e-9, 0.3, 0.999, 1.001, 2.5, M_PI - 1e-6}) {
    Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d theta = angle * axis.normalized();
    const Eigen::Vector3d a(normal(rng), normal(rng), normal(rng));
    const SampleIncrement inc = IncrementOf(theta, a);
    EXPECT_LT((inc.jl - rotation::LeftJacobian<double>(theta)).norm(), 1e-14);
    const auto jl_a = [&](const Eigen::Vector3d& d) {
      return Eigen::Vector3d(IncrementOf(theta + d, a).jl_a);
    };
    const auto h_a = [&](const Eigen::Vector3d& d) {
      return Eigen::Vector3d(IncrementOf(theta + d, a).h_a);
    };
    EXPECT_LT((testing::CentralDifference<3, 3>(jl_a) - inc.d_jl_a).norm(),
              testing::kCentralDifferenceTolerance)
        << "angle " << angle;
    EXPECT_LT((testing::CentralDifference<3, 3>(h_a) - inc.d_h_a).norm(),
              testing::kCentralDifferenceTolerance)
        << "angle " << angle;
    // H(theta) = int_0^1 u J_l(u theta) du (Simpson, 2000 panels: error
    // ~ 1e-14 for these smooth integrands).
    const int n = 2000;
    Eigen::Matrix3d integral = Eigen::Matrix3d::Zero();
    for (int k = 0; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      integral += weight * u *
                  rotation::LeftJacobian<double>(Eigen::Vector3d(u * theta));
    }
    integral /= 3.0 * n;
    EXPECT_LT((integral - inc.h).norm(), 1e-12) << "angle " << angle;
  }
}

// The model's ODE C' = C w^, v' = C a, r' = v (no gravity: Upsilon) by
// classical Runge-Kutta on the rotation matrix with 20000 steps.
SE23d RungeKutta(const std::vector<ImuInput>& samples) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const ImuInput& u : samples) {
    const int steps = 20000;
    const double h = u.dt / steps;
    const Eigen::Matrix3d w = rotation::Skew<double>(u.gyro);
    for (int s = 0; s < steps; ++s) {
      const Eigen::Matrix3d k1c = c * w;
      const Eigen::Vector3d k1v = c * u.accel, k1r = v;
      const Eigen::Matrix3d c2 = c + 0.5 * h * k1c;
      const Eigen::Matrix3d k2c = c2 * w;
      const Eigen::Vector3d k2v = c2 * u.accel, k2r = v + 0.5 * h * k1v;
      const Eigen::Matrix3d c3 = c + 0.5 * h * k2c;
      const Eigen::Matrix3d k3c = c3 * w;
      const Eigen::Vector3d k3v = c3 * u.accel, k3r = v + 0.5 * h * k2v;
      const Eigen::Matrix3d c4 = c + h * k3c;
      const Eigen::Matrix3d k4c = c4 * w;
      const Eigen::Vector3d k4v = c4 * u.accel, k4r = v + h * k3v;
      c += h / 6 * (k1c + 2 * k2c + 2 * k3c + k4c);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    }
  }
  SE23d::Vectors vectors;
  vectors << v, r;
  return SE23d::FromUnitQuaternionAndVectors(
      Eigen::Quaterniond(c).normalized(), vectors);
}

TEST(ImuPreintegration, ExactForInputsConstantOverEachSample) {
  std::mt19937 rng(7);
  SampleStreamOptions options;
  options.count = 4;
  options.dt = 0.1;  // long samples: 0.3 rad each, where Euler is far off
  options.rate_scale = 2.0;
  const std::vector<ImuInput> samples = RandomSamples(rng, options);
  const auto p = Integrated<ImuPreintegration>(samples, Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero());
  // RK4's error with h = 5e-6 is ~h^4 |w|^5 ~ 1e-19 per step; 1e-10 leaves
  // room for the rounding of 80000 steps.
  EXPECT_LT((p.delta().Inverse() * RungeKutta(samples)).Log().norm(), 1e-10);

  // Splitting a sample into pieces with the same input changes nothing.
  std::vector<ImuInput> split;
  for (const ImuInput& u : samples) {
    ImuInput piece = u;
    piece.dt = u.dt / 250;
    split.insert(split.end(), 250, piece);
  }
  const auto q = Integrated<ImuPreintegration>(split, Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero());
  EXPECT_LT((p.delta().Inverse() * q.delta()).Log().norm(), 1e-11);
  // Forster's sums hold the rotation at each sample's start, so they are
  // first order: far from the exact motion on samples this long.
  const auto f = Integrated<ForsterPreintegration>(
      samples, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_GT((f.delta_velocity() - p.delta().vector(se23::kVelocity)).norm(),
            1e-3);
}

TEST(ImuPreintegration, IntervalsCompose) {
  std::mt19937 rng(11);
  const std::vector<ImuInput> samples = RandomSamples(rng, {});
  const std::vector<ImuInput> first(samples.begin(), samples.begin() + 8);
  const std::vector<ImuInput> second(samples.begin() + 8, samples.end());
  const Eigen::Vector3d bg(0.01, -0.02, 0.03), ba(0.1, 0.0, -0.1);
  const auto whole = Integrated<ImuPreintegration>(samples, bg, ba);
  const auto a = Integrated<ImuPreintegration>(first, bg, ba);
  const auto b = Integrated<ImuPreintegration>(second, bg, ba);
  // Upsilon_ik = Phi_{T_jk}(Upsilon_ij) Upsilon_jk.
  const SE23d composed =
      GravityAndDrift(a.delta(), b.elapsed(), Eigen::Vector3d::Zero()) *
      b.delta();
  EXPECT_LT((whole.delta().Inverse() * composed).Log().norm(), 1e-13);
  EXPECT_NEAR(whole.elapsed(), a.elapsed() + b.elapsed(), 1e-15);
}

// The bias Jacobian against central differences of re-integration at
// perturbed biases, in the tangent each form defines.
template <class Preintegration>
Vector9 DeltaDifference(const Preintegration& base, const Preintegration& p);

template <>
Vector9 DeltaDifference(const ImuPreintegration& base,
                        const ImuPreintegration& p) {
  return (base.delta().Inverse() * p.delta()).Log();
}

template <>
Vector9 DeltaDifference(const ForsterPreintegration& base,
                        const ForsterPreintegration& p) {
  Vector9 d;
  d << rotation::LogQuaternion<double>(Eigen::Quaterniond(
           base.delta_rotation().transpose() * p.delta_rotation())),
      p.delta_velocity() - base.delta_velocity(),
      p.delta_position() - base.delta_position();
  return d;
}

struct BiasCase {
  const char* name;
  SampleStreamOptions samples;
};

std::vector<BiasCase> BiasCases() {
  std::vector<BiasCase> cases;
  SampleStreamOptions still;
  still.rate_scale = 1e-7;
  cases.push_back({"near-zero rates", still});
  SampleStreamOptions fast;
  fast.count = 200;  // 1 s at 200 Hz, 6 rad about z
  fast.spin = Eigen::Vector3d(0.0, 0.0, 6.0);
  cases.push_back({"fast rotation", fast});
  SampleStreamOptions long_interval;
  long_interval.count = 250;
  long_interval.dt = 0.01;  // 2.5 s
  long_interval.rate_scale = 0.5;
  cases.push_back({"long interval", long_interval});
  SampleStreamOptions irregular;
  irregular.jitter = 0.4;
  cases.push_back({"irregular sampling", irregular});
  return cases;
}

template <class Preintegration>
void ExpectBiasJacobianMatchesReintegration() {
  for (const BiasCase& c : BiasCases()) {
    std::mt19937 rng(17);
    const std::vector<ImuInput> samples = RandomSamples(rng, c.samples);
    const Eigen::Vector3d bg(0.01, -0.02, 0.015), ba(0.05, -0.1, 0.08);
    const auto base = Integrated<Preintegration>(samples, bg, ba);
    const auto f = [&](const Vector6& d) -> Vector9 {
      Preintegration p = base;
      p.Reintegrate(bg + d.head<3>(), ba + d.tail<3>());
      return DeltaDifference(base, p);
    };
    const Matrix96 numeric = testing::CentralDifference<9, 6>(f);
    // Entries reach T^2 |a| ~ 60 on the long interval: relative to that,
    // central differences are accurate to ~1e-9.
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LT((numeric - base.bias_jacobian()).cwiseAbs().maxCoeff(),
              testing::kCentralDifferenceTolerance * scale)
        << c.name << "\nanalytic\n" << base.bias_jacobian() << "\nnumeric\n"
        << numeric;
  }
}

TEST(ImuPreintegration, BiasJacobianMatchesReintegration) {
  ExpectBiasJacobianMatchesReintegration<ImuPreintegration>();
}

TEST(ForsterPreintegration, BiasJacobianMatchesReintegration) {
  ExpectBiasJacobianMatchesReintegration<ForsterPreintegration>();
}

// Monte Carlo of the noise model: the estimator integrates the measured
// samples at b_i; the truth integrates them without the white noise and with
// the drifting bias. The empirical covariance of [error; b_j - b_i],
// whitened by the propagated one, must be the identity: each entry of a
// whitened sample covariance of N draws has standard deviation <= sqrt(2/N),
// so 6 sqrt(2/N) bounds all 120 distinct entries with a wide margin.
template <class Preintegration>
void ExpectCovarianceMatchesMonteCarlo() {
  std::mt19937 rng(23);
  SampleStreamOptions options;
  options.count = 40;
  options.dt = 0.01;
  options.spin = Eigen::Vector3d(0.5, -1.0, 2.0);
  const std::vector<ImuInput> measured = RandomSamples(rng, options);
  // Large enough to matter, small enough that first order holds.
  const ImuNoiseDensity noise{5e-3, 5e-2, 5e-3, 5e-2};
  const Eigen::Vector3d bg(0.01, 0.0, -0.01), ba(0.0, 0.05, 0.0);
  const auto estimate = Integrated<Preintegration>(measured, bg, ba, noise);
  const int trials = 4000;
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vector15> draws;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::Vector3d drift_g = Eigen::Vector3d::Zero();
    Eigen::Vector3d drift_a = Eigen::Vector3d::Zero();
    Preintegration truth(bg, ba, noise);
    for (const ImuInput& u : measured) {
      ImuInput t = u;
      for (int i = 0; i < 3; ++i) {
        t.gyro(i) += drift_g(i) -
                     std::sqrt(noise.GyroSampleVariance(u.dt)) * normal(rng);
        t.accel(i) += drift_a(i) -
                      std::sqrt(noise.AccelSampleVariance(u.dt)) * normal(rng);
      }
      truth.Integrate(t);
      for (int i = 0; i < 3; ++i) {
        drift_g(i) += std::sqrt(noise.GyroBiasStepVariance(u.dt)) * normal(rng);
        drift_a(i) += std::sqrt(noise.AccelBiasStepVariance(u.dt)) * normal(rng);
      }
    }
    Vector15 draw;
    draw << DeltaDifference(estimate, truth), drift_g, drift_a;
    draws.push_back(draw);
  }
  Matrix15 sample = Matrix15::Zero();
  for (const Vector15& d : draws) sample += d * d.transpose();
  sample /= trials;
  const Eigen::LLT<Matrix15> llt(estimate.covariance());
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Matrix15 l_inv = llt.matrixL().solve(Matrix15::Identity());
  const Matrix15 whitened = l_inv * sample * l_inv.transpose();
  EXPECT_LT((whitened - Matrix15::Identity()).cwiseAbs().maxCoeff(),
            6.0 * std::sqrt(2.0 / trials))
      << whitened;
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  ExpectCovarianceMatchesMonteCarlo<ImuPreintegration>();
}

TEST(ForsterPreintegration, CovarianceMatchesMonteCarlo) {
  ExpectCovarianceMatchesMonteCarlo<ForsterPreintegration>();
}

TEST(ImuPreintegration, LeftTangentCovarianceIsTheAdjointImage) {
  std::mt19937 rng(29);
  const auto p = Integrated<ImuPreintegration>(
      RandomSamples(rng, {}), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Matrix15 left = p.LeftTangentCovariance();
  const Matrix9 ad = p.delta().Adjoint();
  EXPECT_LT((left.topLeftCorner<9, 9>() -
             ad * p.covariance().topLeftCorner<9, 9>() * ad.transpose())
                .norm(),
            1e-15);
  EXPECT_TRUE((left.bottomRightCorner<6, 6>().array() ==
               p.covariance().bottomRightCorner<6, 6>().array())
                  .all());
}

TEST(ImuPreintegration, ReintegrationRuleAndResult) {
  std::mt19937 rng(31);
  SampleStreamOptions options;
  options.count = 100;  // 0.5 s
  const std::vector<ImuInput> samples = RandomSamples(rng, options);
  const Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  auto p = Integrated<ImuPreintegration>(samples, bg, ba);
  EXPECT_FALSE(p.NeedsReintegration(bg + Eigen::Vector3d::Constant(1e-5), ba));
  const Eigen::Vector3d far_bg(0.05, -0.05, 0.05), far_ba(0.3, 0.3, -0.3);
  EXPECT_TRUE(p.NeedsReintegration(far_bg, far_ba));
  p.Reintegrate(far_bg, far_ba);
  const auto fresh = Integrated<ImuPreintegration>(samples, far_bg, far_ba);
  EXPECT_EQ(p.delta().vectors(), fresh.delta().vectors());
  EXPECT_EQ(p.covariance(), fresh.covariance());
  EXPECT_FALSE(p.NeedsReintegration(far_bg, far_ba));
}

TEST(ImuPreintegration, PredictIsNoiseFreeMotion) {
  // Predict equals the per-sample model integrated exactly: here against
  // RK4 with gravity folded into the state's own integration.
  std::mt19937 rng(37);
  const std::vector<ImuInput> samples = RandomSamples(rng, {});
  const auto p = Integrated<ImuPreintegration>(samples, Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero());
  ExtendedPoseBiasd x_i = ExtendedPoseBiasd::Exp(
      (Vector15() << 0.3, -0.2, 1.0, 1.0, 0.5, -0.2, 3.0, 2.0, 1.0,
       Eigen::Matrix<double, 6, 1>::Zero())
          .finished());
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const ExtendedPoseBiasd x_j = p.Predict(x_i, g);
  const SE23d upsilon = RungeKutta(samples);
  const double t = p.elapsed();
  const Eigen::Matrix3d c = x_i.rotation();
  EXPECT_LT((x_j.vector(epb::kVelocity) -
             (x_i.vector(epb::kVelocity) + g * t +
              c * upsilon.vector(se23::kVelocity)))
                .norm(),
            1e-10);
  EXPECT_LT((x_j.vector(epb::kPosition) -
             (x_i.vector(epb::kPosition) + x_i.vector(epb::kVelocity) * t +
              0.5 * g * t * t + c * upsilon.vector(se23::kPosition)))
                .norm(),
            1e-10);
}

TEST(ImuPreintegration, RefusesBadSamplesAndNoise) {
  ImuPreintegration p(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kNoise);
  ImuInput u;
  u.dt = 0.0;
  EXPECT_THROW(p.Integrate(u), std::invalid_argument);
  u.dt = -0.01;
  EXPECT_THROW(p.Integrate(u), std::invalid_argument);
  u.dt = std::nan("");
  EXPECT_THROW(p.Integrate(u), std::invalid_argument);
  u.dt = 0.01;
  u.gyro.x() = std::nan("");
  EXPECT_THROW(p.Integrate(u), std::invalid_argument);
  EXPECT_EQ(p.num_samples(), 0);
  ImuNoiseDensity bad = kNoise;
  bad.accel_random_walk = 0.0;
  EXPECT_THROW(ImuPreintegration(Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Zero(), bad),
               std::invalid_argument);
  bad.accel_random_walk = -1.0;
  EXPECT_THROW(ForsterPreintegration(Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero(), bad),
               std::invalid_argument);
}

TEST(NoiseDensity, PerSampleModelAtItsRate) {
  Dataset data;
  data.inputs.assign(5, ImuInput{0.01, {}, {}});
  data.noise.gyro = 0.05;
  data.noise.accel_bias = 0.005;
  const ImuNoiseDensity d = NoiseDensityOf(data);
  EXPECT_NEAR(d.gyro_density, 0.005, 1e-15);
  EXPECT_NEAR(d.accel_random_walk, 0.0005, 1e-15);
  // Discretized back at the same dt: the thesis's per-sample variances.
  EXPECT_NEAR(d.GyroSampleVariance(0.01), 0.05 * 0.05, 1e-15);
  data.noise_density = ImuNoiseDensity{1, 2, 3, 4};
  EXPECT_EQ(NoiseDensityOf(data).accel_random_walk, 4);
}

}  // namespace
}  // namespace lieslam::imu
