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

Coefficients CoefficientsAt(double t2) {
  Coefficients c{};
  if (t2 < 1.0) {
    double power = 1.0;  // t^(2n)
    double sign = 1.0;
    // factorial[m] = m!, m up to 2 * 10 + 4.
    double factorial[25];
    factorial[0] = 1.0;
    for (int m = 1; m < 25; ++m) factorial[m] = factorial[m - 1] * m;
    double previous_power = 0.0;  // t^(2n - 2)
    for (int n = 0; n <= 10; ++n) {
      c.s2 += sign * power / factorial[2 * n + 2];
      c.s3 += sign * power / factorial[2 * n + 3];
      c.s4 += sign * power / factorial[2 * n + 4];
      if (n >= 1) {
        c.g2 += sign * 2 * n * previous_power / factorial[2 * n + 2];
        c.g3 += sign * 2 * n * previous_power / factorial[2 * n + 3];
        c.g4 += sign * 2 * n * previous_power / factorial[2 * n + 4];
      }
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

// The per-sample noise: white input noise of variance density^2 / dt on the
// 6 inputs and the bias step of variance walk^2 dt on the 6 biases.
Vector6 InputVariance(const ImuNoiseDensity& noise, double dt) {
  Vector6 v;
  v << Eigen::Vector3d::Constant(noise.GyroSampleVariance(dt)),
      Eigen::Vector3d::Constant(noise.AccelSampleVariance(dt));
  return v;
}
Vector6 BiasStepVariance(const ImuNoiseDensity& noise, double dt) {
  Vector6 v;
  v << Eigen::Vector3d::Constant(noise.GyroBiasStepVariance(dt)),
      Eigen::Vector3d::Constant(noise.AccelBiasStepVariance(dt));
  return v;
}

// One step of the shared recursion: zeta = [xi; db], F = [[A, G], [0, I]],
//   P <- F P F^T + blkdiag(G N G^T, W),  J <- A J + G
// (the bias adds to the input, so its drift enters as the input noise does).
void PropagateCovarianceAndBiasJacobian(const Matrix9& a, const Matrix96& g,
                                        const Vector6& input_variance,
                                        const Vector6& bias_step_variance,
                                        Matrix15& covariance,
                                        Matrix96& bias_jacobian) {
  Matrix15 f = Matrix15::Identity();
  f.topLeftCorner<9, 9>() = a;
  f.topRightCorner<9, 6>() = g;
  Matrix15 next = f * covariance * f.transpose();
  next.topLeftCorner<9, 9>().noalias() +=
      g * input_variance.asDiagonal() * g.transpose();
  next.bottomRightCorner<6, 6>().diagonal() += bias_step_variance;
  covariance = 0.5 * (next + next.transpose());
  bias_jacobian = a * bias_jacobian + g;
}

// Smallest standard deviation of a 3 x 3 covariance block.
double SmallestSigma(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(
      block, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(solver.eigenvalues()(0), 0.0));
}

// The second-order term a first-order correction c neglects is of the size
// |c_b|^2 / 2 in each block b of the tangent (rotation, velocity, position);
// true when that exceeds `fraction` of the block's smallest sigma.
bool CorrectionTooLarge(const Eigen::Matrix<double, 9, 1>& correction,
                        const Matrix15& covariance, double fraction) {
  for (int block = 0; block < 3; ++block) {
    const double size = 0.5 * correction.segment<3>(3 * block).squaredNorm();
    const double sigma =
        SmallestSigma(covariance.block<3, 3>(3 * block, 3 * block));
    if (size > fraction * sigma) return true;
  }
  return false;
}

Vector6 BiasDifference(const Eigen::Vector3d& gyro_bias,
                       const Eigen::Vector3d& accel_bias,
                       const Eigen::Vector3d& gyro_reference,
                       const Eigen::Vector3d& accel_reference) {
  Vector6 d;
  d << gyro_bias - gyro_reference, accel_bias - accel_reference;
  return d;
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

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias,
                                     const Eigen::Vector3d& accel_bias,
                                     const ImuNoiseDensity& noise)
    : gyro_bias_(gyro_bias), accel_bias_(accel_bias), noise_(noise) {
  ValidateNoiseDensity(noise);
  Reset();
}

void ImuPreintegration::Reset() {
  elapsed_ = 0.0;
  delta_ = SE23d::Identity();
  bias_jacobian_.setZero();
  covariance_.setZero();
}

void ImuPreintegration::Integrate(const ImuInput& sample) {
  ValidateSample(sample);
  samples_.push_back(sample);
  Step(sample);
}

void ImuPreintegration::Reintegrate(const Eigen::Vector3d& gyro_bias,
                                    const Eigen::Vector3d& accel_bias) {
  gyro_bias_ = gyro_bias;
  accel_bias_ = accel_bias;
  Reset();
  for (const ImuInput& sample : samples_) Step(sample);
}

void ImuPreintegration::Step(const ImuInput& sample) {
  const double tau = sample.dt;
  const Eigen::Vector3d theta = tau * (sample.gyro + gyro_bias_);
  const Eigen::Vector3d a = sample.accel + accel_bias_;
  const SampleIncrement inc = IncrementOf(theta, a);
  SE23d::Vectors vectors;
  vectors << tau * inc.jl_a, tau * tau * inc.h_a;
  const SE23d step = SE23d::FromUnitQuaternionAndVectors(
      rotation::ExpQuaternion<double>(theta), vectors);

  // G = d step / d(u1, u2) in step's right tangent: the rotation row is
  // tau J_r(theta); the vector rows are dR^T times the derivatives of
  // tau J_l a and tau^2 H a.
  const Eigen::Matrix3d step_rt = step.rotation().transpose();
  Matrix96 g = Matrix96::Zero();
  g.block<3, 3>(se23::kRot, 0) =
      tau * rotation::LeftJacobian<double>(Eigen::Vector3d(-theta));
  g.block<3, 3>(se23::kVel, 0) = tau * tau * step_rt * inc.d_jl_a;
  g.block<3, 3>(se23::kVel, 3) = tau * step_rt * inc.jl;
  g.block<3, 3>(se23::kPos, 0) = tau * tau * tau * step_rt * inc.d_h_a;
  g.block<3, 3>(se23::kPos, 3) = tau * tau * step_rt * inc.h;

  // A = Ad(step^{-1}) B_tau.
  Matrix9 a_matrix = step.Inverse().Adjoint();
  a_matrix.middleCols<3>(se23::kVel) +=
      tau * a_matrix.middleCols<3>(se23::kPos);

  PropagateCovarianceAndBiasJacobian(a_matrix, g, InputVariance(noise_, tau),
                                     BiasStepVariance(noise_, tau), covariance_,
                                     bias_jacobian_);
  delta_ = GravityAndDrift(delta_, tau, Eigen::Vector3d::Zero()) * step;
  elapsed_ += tau;
}

SE23d ImuPreintegration::CorrectedDelta(const Eigen::Vector3d& gyro_bias,
                                        const Eigen::Vector3d& accel_bias) const {
  const Vector6 d =
      BiasDifference(gyro_bias, accel_bias, gyro_bias_, accel_bias_);
  return delta_ * SE23d::Exp(bias_jacobian_ * d);
}

Matrix15 ImuPreintegration::LeftTangentCovariance() const {
  Matrix15 t = Matrix15::Identity();
  t.topLeftCorner<9, 9>() = delta_.Adjoint();
  return t * covariance_ * t.transpose();
}

bool ImuPreintegration::NeedsReintegration(const Eigen::Vector3d& gyro_bias,
                                           const Eigen::Vector3d& accel_bias,
                                           double fraction) const {
  const Vector6 d =
      BiasDifference(gyro_bias, accel_bias, gyro_bias_, accel_bias_);
  return CorrectionTooLarge(bias_jacobian_ * d, covariance_, fraction);
}

ExtendedPoseBiasd ImuPreintegration::Predict(
    const ExtendedPoseBiasd& x_i, const Eigen::Vector3d& gravity) const {
  const SE23d pose =
      GravityAndDrift(PoseOf(x_i), elapsed_, gravity) *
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
  PreintegratedMotion motion;
  motion.elapsed = elapsed_;
  motion.delta = delta_;
  motion.bias_jacobian = bias_jacobian_;
  motion.gyro_bias = gyro_bias_;
  motion.accel_bias = accel_bias_;
  motion.sqrt_information = SqrtInformation(t * covariance_ * t.transpose());
  return motion;
}

ForsterPreintegration::ForsterPreintegration(const Eigen::Vector3d& gyro_bias,
                                             const Eigen::Vector3d& accel_bias,
                                             const ImuNoiseDensity& noise)
    : gyro_bias_(gyro_bias), accel_bias_(accel_bias), noise_(noise) {
  ValidateNoiseDensity(noise);
  Reset();
}

void ForsterPreintegration::Reset() {
  elapsed_ = 0.0;
  delta_rotation_.setIdentity();
  delta_velocity_.setZero();
  delta_position_.setZero();
  bias_jacobian_.setZero();
  covariance_.setZero();
}

void ForsterPreintegration::Integrate(const ImuInput& sample) {
  ValidateSample(sample);
  samples_.push_back(sample);
  Step(sample);
}

void ForsterPreintegration::Reintegrate(const Eigen::Vector3d& gyro_bias,
                                        const Eigen::Vector3d& accel_bias) {
  gyro_bias_ = gyro_bias;
  accel_bias_ = accel_bias;
  Reset();
  for (const ImuInput& sample : samples_) Step(sample);
}

void ForsterPreintegration::Step(const ImuInput& sample) {
  const double tau = sample.dt;
  const Eigen::Vector3d theta = tau * (sample.gyro + gyro_bias_);
  const Eigen::Vector3d a = sample.accel + accel_bias_;
  const Eigen::Matrix3d step_rotation =
      rotation::ExpQuaternion<double>(theta).toRotationMatrix();
  const Eigen::Matrix3d& dr = delta_rotation_;
  const Eigen::Matrix3d dr_a_hat = dr * Skew<double>(a);

  // Forster's A and G (his Appendix, GTSAM's CombinedImuFactor), on
  // [dphi; ddv; ddp] and inputs (u1, u2).
  Matrix9 a_matrix = Matrix9::Identity();
  a_matrix.block<3, 3>(0, 0) = step_rotation.transpose();
  a_matrix.block<3, 3>(3, 0) = -tau * dr_a_hat;
  a_matrix.block<3, 3>(6, 0) = -0.5 * tau * tau * dr_a_hat;
  a_matrix.block<3, 3>(6, 3) = tau * Eigen::Matrix3d::Identity();
  Matrix96 g = Matrix96::Zero();
  g.block<3, 3>(0, 0) =
      tau * rotation::LeftJacobian<double>(Eigen::Vector3d(-theta));
  g.block<3, 3>(3, 3) = tau * dr;
  g.block<3, 3>(6, 3) = 0.5 * tau * tau * dr;

  PropagateCovarianceAndBiasJacobian(a_matrix, g, InputVariance(noise_, tau),
                                     BiasStepVariance(noise_, tau), covariance_,
                                     bias_jacobian_);
  delta_position_ += tau * delta_velocity_ + 0.5 * tau * tau * dr * a;
  delta_velocity_ += tau * dr * a;
  delta_rotation_ = dr * step_rotation;
  elapsed_ += tau;
}

bool ForsterPreintegration::NeedsReintegration(
    const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
    double fraction) const {
  const Vector6 d =
      BiasDifference(gyro_bias, accel_bias, gyro_bias_, accel_bias_);
  return CorrectionTooLarge(bias_jacobian_ * d, covariance_, fraction);
}

ExtendedPoseBiasd ForsterPreintegration::Predict(
    const ExtendedPoseBiasd& x_i, const Eigen::Vector3d& gravity) const {
  const Vector6 d = BiasDifference(x_i.bias(epb::kGyro), x_i.bias(epb::kAccel),
                                   gyro_bias_, accel_bias_);
  const Eigen::Matrix<double, 9, 1> c = bias_jacobian_ * d;
  const Eigen::Matrix3d dr =
      delta_rotation_ *
      rotation::ExpQuaternion<double>(Eigen::Vector3d(c.head<3>()))
          .toRotationMatrix();
  const Eigen::Vector3d dv = delta_velocity_ + c.segment<3>(3);
  const Eigen::Vector3d dp = delta_position_ + c.segment<3>(6);
  const Eigen::Matrix3d ci = x_i.rotation();
  const double t = elapsed_;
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
  PreintegratedMotion motion;
  motion.elapsed = elapsed_;
  SE23d::Vectors vectors;
  vectors << delta_velocity_, delta_position_;
  motion.delta = SE23d::FromUnitQuaternionAndVectors(
      Eigen::Quaterniond(delta_rotation_).normalized(), vectors);
  motion.bias_jacobian = bias_jacobian_;
  motion.gyro_bias = gyro_bias_;
  motion.accel_bias = accel_bias_;
  motion.sqrt_information = SqrtInformation(covariance_);
  return motion;
}

ImuNoiseDensity NoiseDensityOf(const Dataset& data) {
  if (data.noise_density) return *data.noise_density;
  std::vector<double> periods;
  periods.reserve(data.inputs.size());
  for (const ImuInput& input : data.inputs) periods.push_back(input.dt);
  if (periods.empty()) {
    throw std::invalid_argument("the data has no IMU samples");
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2,
                   periods.end());
  return ImuNoiseDensity::FromPerSample(data.noise,
                                        periods[periods.size() / 2]);
}

}  // namespace lieslam::imu
