#include "lieslam/imu/preintegration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace lieslam::imu {
namespace {

using rotation::Skew;

// s_k(t) = sum_n (-1)^n t^(2n) / (2n + k)! and g_k(t) = s_k'(t) / t for
// k = 2, 3, 4: J_l(theta) = I + s_2 theta^ + s_3 theta^2 and
// H(theta) = I/2 + s_3 theta^ + s_4 theta^2 (t = |theta|). Closed forms use
// t s_k' = s_{k-1} - k s_k; below t = 1 the series (terms below 1e-20 after
// n = 10) avoid their cancellation, which costs at most about 4e-14
// relative at t = 1.
struct Coefficients {
  double s2, s3, s4, g2, g3, g4;
};

// 1 / m! for m up to 2 * 10 + 4.
constexpr double kInverseFactorial[25] = {
    1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720,
    1.0 / 5040, 1.0 / 40320, 1.0 / 362880, 1.0 / 3628800,
    1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800.0,
    1.0 / 87178291200.0, 1.0 / 1307674368000.0, 1.0 / 20922789888000.0,
    1.0 / 355687428096000.0, 1.0 / 6402373705728000.0,
    1.0 / 121645100408832000.0, 1.0 / 2432902008176640000.0,
    1.0 / 51090942171709440000.0, 1.0 / 1124000727777607680000.0,
    1.0 / 25852016738884976640000.0, 1.0 / 620448401733239439360000.0};

Coefficients CoefficientsAt(double t2) {
  Coefficients c{};
  if (t2 < 1.0) {
    // Iteration n adds the t^(2n) terms of s_k and the t^(2n - 2) terms of
    // g_k; once t^(2n) < 1e-18 every later term is below 1e-19 of the
    // leading 1/k! terms.
    double power = 1.0;           // t^(2n)
    double previous_power = 0.0;  // t^(2n - 2)
    double sign = 1.0;
    for (int n = 0; n <= 10; ++n) {
      c.s2 += sign * power * kInverseFactorial[2 * n + 2];
      c.s3 += sign * power * kInverseFactorial[2 * n + 3];
      c.s4 += sign * power * kInverseFactorial[2 * n + 4];
      if (n >= 1) {
        const double weight = sign * 2 * n * previous_power;
        c.g2 += weight * kInverseFactorial[2 * n + 2];
        c.g3 += weight * kInverseFactorial[2 * n + 3];
        c.g4 += weight * kInverseFactorial[2 * n + 4];
      }
      if (power < 1e-18) break;
      previous_power = power;
      power *= t2;
      sign = -sign;
    }
    return c;
  }
  const double t = std::sqrt(t2);
  const double s0 = std::cos(t);
  const double s1 = std::sin(t) / t;
  c.s2 = (1.0 - s0) / t2;
  c.s3 = (1.0 - s1) / t2;
  c.s4 = (0.5 - c.s2) / t2;
  c.g2 = (s1 - 2.0 * c.s2) / t2;
  c.g3 = (c.s2 - 3.0 * c.s3) / t2;
  c.g4 = (c.s3 - 4.0 * c.s4) / t2;
  return c;
}

// For f(theta) a = alpha a + beta theta x a + gamma theta x (theta x a) with
// beta, gamma functions of t = |theta| (g_beta = beta'/t, g_gamma =
// gamma'/t): d f a / d theta.
Eigen::Matrix3d SeriesDerivative(const Eigen::Vector3d& theta,
                                 const Eigen::Vector3d& a, double beta,
                                 double g_beta, double gamma, double g_gamma) {
  const Eigen::Vector3d cross = theta.cross(a);
  const Eigen::Vector3d double_cross = theta.cross(cross);
  return g_beta * cross * theta.transpose() - beta * Skew<double>(a) +
         g_gamma * double_cross * theta.transpose() +
         gamma * (theta * a.transpose() +
                  theta.dot(a) * Eigen::Matrix3d::Identity() -
                  2.0 * a * theta.transpose());
}

// Smallest standard deviation of a 3 x 3 covariance block.
double SmallestSigma(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(
      block, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(solver.eigenvalues()(0), 0.0));
}

// The terms a first-order correction c = J_b d neglects are second order in
// the rotation it implies: the rotation block's is about |c_phi|^2 / 2 (rad);
// the velocity and position are linear in b_a at a fixed rotation, so theirs
// come from the rotation acting on their own correction and on the motion,
// about |c_phi| (|c_nu| + |c_phi| |dv| / 2) (m/s) and likewise for the
// position (m). True when one exceeds `fraction` of its block's smallest
// sigma (each in its own unit).
bool CorrectionTooLarge(const Eigen::Matrix<double, 9, 1>& correction,
                        const Eigen::Vector2d& motion_size,
                        const Eigen::Vector3d& smallest_sigma, double fraction) {
  const double phi = correction.head<3>().norm();
  const double sizes[3] = {
      0.5 * phi * phi,
      phi * (correction.segment<3>(3).norm() + 0.5 * phi * motion_size(0)),
      phi * (correction.segment<3>(6).norm() + 0.5 * phi * motion_size(1))};
  for (int block = 0; block < 3; ++block) {
    if (sizes[block] > fraction * smallest_sigma(block)) return true;
  }
  return false;
}

ExtendedPoseBiasd WithBiases(const SE23d& pose, const ExtendedPoseBiasd& x) {
  ExtendedPoseBiasd out = x;
  out.quaternion().coeffs() = pose.quaternion().coeffs();
  out.vector(epb::kVelocity) = pose.vector(se23::kVelocity);
  out.vector(epb::kPosition) = pose.vector(se23::kPosition);
  return out;
}

// Whitening of a covariance: S = L^{-1} with L L^T = covariance, so that
// S^T S is its inverse (L from the covariance itself, not its inverse, which
// keeps the small position variances of short intervals accurate).
Matrix15 SqrtInformation(const Matrix15& covariance) {
  const Eigen::LLT<Matrix15> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        "preintegration covariance is not positive definite (no samples?)");
  }
  return llt.matrixL().solve(Matrix15::Identity());
}

}  // namespace

namespace {

// lower += c a a^T on the lower triangle, for the 3 columns of `a` from
// column `column` on, rows `first` to 8 (the accelerometer columns of M have
// zero rotation rows). Half the products of a full update, and no GEMM
// packing, which at these sizes costs more than the arithmetic.
void AddLowerRankThree(const Matrix96& a, int column, int first, double c,
                       Matrix9& lower) {
  for (int j = first; j < 9; ++j) {
    const double a0 = c * a(j, column);
    const double a1 = c * a(j, column + 1);
    const double a2 = c * a(j, column + 2);
    for (int i = j; i < 9; ++i) {
      lower(i, j) += a(i, column) * a0 + a(i, column + 1) * a1 +
                     a(i, column + 2) * a2;
    }
  }
}

}  // namespace

void PreintegrationSums::Add(const Matrix96& m, double gyro_variance,
                             double accel_variance, double gyro_step_variance,
                             double accel_step_variance) {
  AddLowerRankThree(m, 0, 0, gyro_variance, noise_);
  AddLowerRankThree(m, 3, 3, accel_variance, noise_);
  sum_ += m;
  drift_cross_.leftCols<3>() += gyro_step_variance * sum_.leftCols<3>();
  drift_cross_.rightCols<3>() += accel_step_variance * sum_.rightCols<3>();
  AddLowerRankThree(sum_, 0, 0, gyro_step_variance, drift_);
  AddLowerRankThree(sum_, 3, 3, accel_step_variance, drift_);
  step_variance_.head<3>().array() += gyro_step_variance;
  step_variance_.tail<3>().array() += accel_step_variance;
}

// The drift term: the bias step w_m of sample m reaches the error through
// the samples after it, (S - S_{m+1}) w_m, so its covariance is
// S W S^T - S C^T - C S^T + D with W = sum W_m, C = sum S_{m+1} W_m,
// D = sum S_{m+1} W_m S_{m+1}^T, and its covariance with the total drift
// sum w_m is S W - C.
PreintegrationResult PreintegrationSums::Result(const Matrix9& l) const {
  const Matrix96 s_w = sum_ * step_variance_.asDiagonal();
  const Matrix9 lower = noise_ + drift_;
  const Matrix9 inner = Matrix9(lower.selfadjointView<Eigen::Lower>()) +
                        s_w.lazyProduct(sum_.transpose()) -
                        sum_.lazyProduct(drift_cross_.transpose()) -
                        drift_cross_.lazyProduct(sum_.transpose());
  PreintegrationResult result;
  Matrix15& p = result.covariance;
  const Matrix9 l_inner = l.lazyProduct(inner);
  p.topLeftCorner<9, 9>() = l_inner.lazyProduct(l.transpose());
  p.topRightCorner<9, 6>() = l.lazyProduct(s_w - drift_cross_);
  p.bottomLeftCorner<6, 9>() = p.topRightCorner<9, 6>().transpose();
  p.bottomRightCorner<6, 6>().setZero();
  p.bottomRightCorner<6, 6>().diagonal() = step_variance_;
  p = 0.5 * (p + p.transpose()).eval();
  result.bias_jacobian = l.lazyProduct(sum_);
  for (int block = 0; block < 3; ++block) {
    result.smallest_sigma(block) =
        SmallestSigma(p.block<3, 3>(3 * block, 3 * block));
  }
  return result;
}

void ValidateSample(const ImuInput& sample) {
  if (!(sample.dt > 0.0) || !std::isfinite(sample.dt)) {
    throw std::invalid_argument("sample dt must be positive and finite, got " +
                                std::to_string(sample.dt));
  }
  if (!sample.gyro.allFinite() || !sample.accel.allFinite()) {
    throw std::invalid_argument("sample values must be finite");
  }
}

SampleIncrement IncrementOf(const Eigen::Vector3d& theta,
                            const Eigen::Vector3d& a) {
  const Coefficients c = CoefficientsAt(theta.squaredNorm());
  const Eigen::Matrix3d hat = Skew<double>(theta);
  const Eigen::Matrix3d hat2 = hat * hat;
  SampleIncrement out;
  out.jl = Eigen::Matrix3d::Identity() + c.s2 * hat + c.s3 * hat2;
  out.h = 0.5 * Eigen::Matrix3d::Identity() + c.s3 * hat + c.s4 * hat2;
  out.jl_a = out.jl * a;
  out.h_a = out.h * a;
  out.d_jl_a = SeriesDerivative(theta, a, c.s2, c.g2, c.s3, c.g3);
  out.d_h_a = SeriesDerivative(theta, a, c.s3, c.g3, c.s4, c.g4);
  return out;
}

Preintegration::Preintegration(const Eigen::Vector3d& gyro_bias,
                               const Eigen::Vector3d& accel_bias,
                               const ImuNoiseDensity& noise)
    : gyro_bias_(gyro_bias), accel_bias_(accel_bias), noise_(noise) {
  ValidateNoiseDensity(noise);
}

void Preintegration::Reset() {
  elapsed_ = 0.0;
  sums_ = PreintegrationSums();
  result_.reset();
  ResetMotion();
}

void Preintegration::Advance(const ImuInput& sample) {
  result_.reset();
  Step(sample);
  elapsed_ += sample.dt;
}

void Preintegration::Integrate(const ImuInput& sample) {
  ValidateSample(sample);
  samples_.push_back(sample);
  Advance(sample);
}

void Preintegration::Reintegrate(const Eigen::Vector3d& gyro_bias,
                                 const Eigen::Vector3d& accel_bias) {
  gyro_bias_ = gyro_bias;
  accel_bias_ = accel_bias;
  Reset();
  for (const ImuInput& sample : samples_) Advance(sample);
}

const PreintegrationResult& Preintegration::Result() const {
  if (!result_) result_ = sums_.Result(EndTransform());
  return *result_;
}

Vector6 Preintegration::BiasOffset(const Eigen::Vector3d& gyro_bias,
                                   const Eigen::Vector3d& accel_bias) const {
  Vector6 d;
  d << gyro_bias - gyro_bias_, accel_bias - accel_bias_;
  return d;
}

bool Preintegration::NeedsReintegration(const Eigen::Vector3d& gyro_bias,
                                        const Eigen::Vector3d& accel_bias,
                                        double fraction) const {
  return CorrectionTooLarge(bias_jacobian() * BiasOffset(gyro_bias, accel_bias),
                            MotionSize(), Result().smallest_sigma, fraction);
}

PreintegratedMotion Preintegration::MotionOf(
    const SE23d& delta, const Matrix15& residual_covariance) const {
  PreintegratedMotion motion;
  motion.elapsed = elapsed_;
  motion.delta = delta;
  motion.bias_jacobian = bias_jacobian();
  motion.gyro_bias = gyro_bias_;
  motion.accel_bias = accel_bias_;
  motion.sqrt_information = SqrtInformation(residual_covariance);
  return motion;
}

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias,
                                     const Eigen::Vector3d& accel_bias,
                                     const ImuNoiseDensity& noise)
    : Preintegration(gyro_bias, accel_bias, noise) {
  ResetMotion();
}

void ImuPreintegration::ResetMotion() { delta_ = SE23d::Identity(); }

void ImuPreintegration::Step(const ImuInput& sample) {
  const double tau = sample.dt;
  const Eigen::Vector3d theta = tau * (sample.gyro + gyro_bias());
  const Eigen::Vector3d a = sample.accel + accel_bias();
  const SampleIncrement inc = IncrementOf(theta, a);
  const Eigen::Matrix3d r = delta_.rotation();  // R_k, before the sample
  const Eigen::Vector3d v = delta_.vector(se23::kVelocity);
  const Eigen::Vector3d next_v = v + tau * (r * inc.jl_a);
  const Eigen::Vector3d next_p =
      delta_.vector(se23::kPosition) + tau * v + tau * tau * (r * inc.h_a);
  const double next_t = elapsed() + tau;

  // M_k = B_{-t_{k+1}} Ad(Upsilon_{k+1}) G_k, using R_{k+1} G's rows =
  // R_k (tau J_l, tau^2 d(J_l a), tau^3 d(H a), tau J_l, tau^2 H) since
  // R_{k+1} = R_k Exp(theta) and Exp(theta) J_r(theta) = J_l(theta).
  const Eigen::Matrix3d x1 = tau * (r * inc.jl);
  Matrix96 m;
  m.block<3, 3>(se23::kRot, 0) = x1;
  m.block<3, 3>(se23::kRot, 3).setZero();
  m.block<3, 3>(se23::kVel, 0) =
      Skew<double>(next_v) * x1 + tau * tau * (r * inc.d_jl_a);
  m.block<3, 3>(se23::kVel, 3) = x1;
  m.block<3, 3>(se23::kPos, 0) =
      Skew<double>(next_p) * x1 + tau * tau * tau * (r * inc.d_h_a);
  m.block<3, 3>(se23::kPos, 3) = tau * tau * (r * inc.h);
  m.middleRows<3>(se23::kPos) -= next_t * m.middleRows<3>(se23::kVel);
  sums().Add(m, noise().GyroSampleVariance(tau),
             noise().AccelSampleVariance(tau),
             noise().GyroBiasStepVariance(tau),
             noise().AccelBiasStepVariance(tau));

  SE23d::Vectors vectors;
  vectors << next_v, next_p;
  delta_ = SE23d::FromUnitQuaternionAndVectors(
      (delta_.quaternion() * rotation::ExpQuaternion<double>(theta)).normalized(),
      vectors);
}

// L_N = Ad(Upsilon_N^{-1}) B_{t_N}.
Matrix9 ImuPreintegration::EndTransform() const {
  Matrix9 l = delta_.Inverse().Adjoint();
  l.middleCols<3>(se23::kVel) += elapsed() * l.middleCols<3>(se23::kPos);
  return l;
}

Eigen::Vector2d ImuPreintegration::MotionSize() const {
  return {delta_.vector(se23::kVelocity).norm(),
          delta_.vector(se23::kPosition).norm()};
}

SE23d ImuPreintegration::CorrectedDelta(const Eigen::Vector3d& gyro_bias,
                                        const Eigen::Vector3d& accel_bias) const {
  return delta_ * SE23d::Exp(bias_jacobian() * BiasOffset(gyro_bias, accel_bias));
}

Matrix15 ImuPreintegration::LeftTangentCovariance() const {
  Matrix15 t = Matrix15::Identity();
  t.topLeftCorner<9, 9>() = delta_.Adjoint();
  return t * covariance() * t.transpose();
}

ExtendedPoseBiasd ImuPreintegration::Predict(
    const ExtendedPoseBiasd& x_i, const Eigen::Vector3d& gravity) const {
  const SE23d pose =
      GravityAndDrift(PoseOf(x_i), elapsed(), gravity) *
      CorrectedDelta(x_i.bias(epb::kGyro), x_i.bias(epb::kAccel));
  return WithBiases(pose, x_i);
}

PreintegratedMotion ImuPreintegration::Motion(PreintegratedError error) const {
  if (error == PreintegratedError::kForster) {
    throw std::invalid_argument(
        "ImuPreintegration: Forster's error needs ForsterPreintegration");
  }
  // Residual [e; b_j - b_i] at the truth: e_L = -xi, e_R = -Ad(Upsilon) xi.
  Matrix15 t = Matrix15::Identity();
  t.topLeftCorner<9, 9>() = error == PreintegratedError::kLeftInvariant
                                ? Matrix9(-Matrix9::Identity())
                                : Matrix9(-delta_.Adjoint());
  const Matrix15 t_covariance = t.lazyProduct(covariance());
  return MotionOf(delta_, t_covariance.lazyProduct(t.transpose()));
}

ForsterPreintegration::ForsterPreintegration(const Eigen::Vector3d& gyro_bias,
                                             const Eigen::Vector3d& accel_bias,
                                             const ImuNoiseDensity& noise)
    : Preintegration(gyro_bias, accel_bias, noise) {
  ResetMotion();
}

void ForsterPreintegration::ResetMotion() {
  delta_rotation_.setIdentity();
  delta_velocity_.setZero();
  delta_position_.setZero();
}

void ForsterPreintegration::Step(const ImuInput& sample) {
  const double tau = sample.dt;
  const Eigen::Vector3d theta = tau * (sample.gyro + gyro_bias());
  const Eigen::Vector3d a = sample.accel + accel_bias();
  const Eigen::Matrix3d r = delta_rotation_;  // dR_k, before the sample
  const Eigen::Vector3d r_a = r * a;
  const Eigen::Vector3d next_v = delta_velocity_ + tau * r_a;
  const Eigen::Vector3d next_p =
      delta_position_ + tau * delta_velocity_ + 0.5 * tau * tau * r_a;
  const double next_t = elapsed() + tau;

  // Forster's A (his Appendix) in the coordinates [dR_k dphi; ddv; ddp]
  // composes to F_N F_k^{-1}, F_k = [[I, 0, 0], [-dv_k^, I, 0],
  // [-dp_k^, t_k I, I]]; his G there is [[tau dR_k J_l(theta), 0],
  // [0, tau dR_k], [0, tau^2/2 dR_k]]. M_k = F_{k+1}^{-1} G_k with
  // F^{-1} = [[I, 0, 0], [dv^, I, 0], [dp^ - t dv^, -t I, I]].
  const Eigen::Matrix3d x1 =
      tau * (r * rotation::LeftJacobian<double>(theta));
  const Eigen::Matrix3d v_hat = Skew<double>(next_v);
  Matrix96 m;
  m.block<3, 3>(0, 0) = x1;
  m.block<3, 3>(0, 3).setZero();
  m.block<3, 3>(3, 0) = v_hat * x1;
  m.block<3, 3>(3, 3) = tau * r;
  m.block<3, 3>(6, 0) = (Skew<double>(next_p) - next_t * v_hat) * x1;
  m.block<3, 3>(6, 3) = (0.5 * tau * tau - next_t * tau) * r;
  sums().Add(m, noise().GyroSampleVariance(tau),
             noise().AccelSampleVariance(tau),
             noise().GyroBiasStepVariance(tau),
             noise().AccelBiasStepVariance(tau));

  delta_position_ = next_p;
  delta_velocity_ = next_v;
  delta_rotation_ = r * rotation::ExpQuaternion<double>(theta).toRotationMatrix();
}

// L_N = blkdiag(dR_N^T, I, I) F_N.
Matrix9 ForsterPreintegration::EndTransform() const {
  Matrix9 l = Matrix9::Identity();
  l.block<3, 3>(0, 0) = delta_rotation_.transpose();
  l.block<3, 3>(3, 0) = -Skew<double>(delta_velocity_);
  l.block<3, 3>(6, 0) = -Skew<double>(delta_position_);
  l.block<3, 3>(6, 3) = elapsed() * Eigen::Matrix3d::Identity();
  return l;
}

Eigen::Vector2d ForsterPreintegration::MotionSize() const {
  return {delta_velocity_.norm(), delta_position_.norm()};
}

ExtendedPoseBiasd ForsterPreintegration::Predict(
    const ExtendedPoseBiasd& x_i, const Eigen::Vector3d& gravity) const {
  const Eigen::Matrix<double, 9, 1> c =
      bias_jacobian() *
      BiasOffset(x_i.bias(epb::kGyro), x_i.bias(epb::kAccel));
  const Eigen::Matrix3d dr =
      delta_rotation_ *
      rotation::ExpQuaternion<double>(Eigen::Vector3d(c.head<3>()))
          .toRotationMatrix();
  const Eigen::Vector3d dv = delta_velocity_ + c.segment<3>(3);
  const Eigen::Vector3d dp = delta_position_ + c.segment<3>(6);
  const Eigen::Matrix3d ci = x_i.rotation();
  const double t = elapsed();
  ExtendedPoseBiasd out = x_i;
  out.quaternion() = Eigen::Quaterniond(ci * dr).normalized();
  out.vector(epb::kVelocity) = x_i.vector(epb::kVelocity) + gravity * t + ci * dv;
  out.vector(epb::kPosition) = x_i.vector(epb::kPosition) +
                               x_i.vector(epb::kVelocity) * t +
                               0.5 * gravity * t * t + ci * dp;
  return out;
}

PreintegratedMotion ForsterPreintegration::Motion() const {
  // Forster's residual at the truth is [dphi; ddv; ddp; b_j - b_i] itself.
  SE23d::Vectors vectors;
  vectors << delta_velocity_, delta_position_;
  return MotionOf(SE23d::FromUnitQuaternionAndVectors(
                      Eigen::Quaterniond(delta_rotation_).normalized(), vectors),
                  covariance());
}

double MedianSamplePeriod(const Dataset& data) {
  std::vector<double> periods;
  periods.reserve(data.inputs.size());
  for (const ImuInput& input : data.inputs) periods.push_back(input.dt);
  if (periods.empty()) {
    throw std::invalid_argument("the data has no IMU samples");
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2,
                   periods.end());
  return periods[periods.size() / 2];
}

ImuNoiseDensity NoiseDensityOf(const Dataset& data) {
  if (data.noise_density) return *data.noise_density;
  return ImuNoiseDensity::FromPerSample(data.noise, MedianSamplePeriod(data));
}

}  // namespace lieslam::imu
