// IMU preintegration between two keyframes i and j (docs/THEORY.md section 11).
//
// Model: C' = C (u1 + b_g)^, v' = C (u2 + b_a) + g, r' = v, lieslam's input
// convention (the input plus the bias is the true rate and specific force;
// lieslam/models/imu_process_model.h), with each sample's input held constant
// over its own dt.
//
// Invariant form (ImuPreintegration): on SE_2(3) the motion factors exactly as
//   X_j = Gamma_ij Phi_T(X_i) Upsilon_ij,   T = t_j - t_i,
//   Gamma_ij = (I, g T, g T^2 / 2),   Phi_T(C, v, r) = (C, v, r + T v),
// with Upsilon_ij = (dR, dv, dp) from the samples and the biases alone:
//   Upsilon_{k+1} = Phi_tau(Upsilon_k) delta_k,
//   delta_k = (Exp(theta), tau J_l(theta) a, tau^2 H(theta) a),
//   theta = tau (u1 + b_g), a = u2 + b_a,  H(theta) = sum_n theta^n / (n+2)!,
// exact for inputs constant over each sample. Phi is a group automorphism, so
// the right-tangent error xi of Upsilon (Upsilon_true = Upsilon Exp(xi))
// propagates linearly and exactly in xi:
//   xi_{k+1} = A_k xi_k + G_k (db_k + n_k),  A_k = Ad(delta_k^{-1}) B_tau,
// B_tau = dPhi_tau (rho += tau nu), G_k = d delta_k / d(u1, u2) in the right
// tangent of delta_k, n_k the sample's white noise and db_k the bias's drift
// since keyframe i. The same recursion without noise gives the bias Jacobian
//   Upsilon(b + d) = Upsilon(b) Exp(J_b d) + O(d^2),  J_{k+1} = A_k J_k + G_k,
// and the 15 x 15 covariance of [xi; b(t_k) - b_i] propagates with
//   F_k = [[A_k, G_k], [0, I]] and the noise of ImuNoiseDensity (white noise
//   n_k of variance density^2 / dt on the inputs, bias steps of walk^2 dt).
// The left-tangent covariance (Upsilon_true = Exp(xi_L) Upsilon) is
// Ad(Upsilon) P Ad(Upsilon)^T.
//
// Forster form (ForsterPreintegration; Forster, Carlone, Dellaert,
// Scaramuzza, T-RO 2017, and GTSAM's PreintegratedCombinedMeasurements): the
// deltas dR, dv, dp summed with the sample's rotation held at its start,
//   dR' = dR Exp(theta), dv' = dv + dR a tau, dp' = dp + dv tau + dR a tau^2/2,
// errors dR_true = dR Exp(dphi), dv_true = dv + ddv, dp_true = dp + ddp,
// propagated with Forster's first-order A and G (the same recursion shape).
//
// Both keep their samples, so that Reintegrate() can recompute everything at a
// new linearization bias when the first-order correction is no longer
// accurate (NeedsReintegration).
#ifndef LIESLAM_IMU_PREINTEGRATION_H_
#define LIESLAM_IMU_PREINTEGRATION_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "lieslam/factors/preintegrated_imu_factor.h"
#include "lieslam/imu/dataset.h"
#include "lieslam/lie/extended_pose_bias.h"
#include "lieslam/lie/se23.h"
#include "lieslam/models/imu_noise_density.h"
#include "lieslam/models/imu_process_model.h"

namespace lieslam::imu {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix96 = Eigen::Matrix<double, 9, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Throws std::invalid_argument "sample dt must be positive and finite" or
// "sample values must be finite" for a sample the integrators cannot take.
void ValidateSample(const ImuInput& sample);

// J_l(theta) a and H(theta) a with their derivatives in theta (the per-sample
// increments of the invariant form; exposed for the tests).
struct SampleIncrement {
  Eigen::Vector3d jl_a;   // J_l(theta) a
  Eigen::Vector3d h_a;    // H(theta) a
  Eigen::Matrix3d jl;     // J_l(theta)
  Eigen::Matrix3d h;      // H(theta)
  Eigen::Matrix3d d_jl_a; // d (J_l(theta) a) / d theta
  Eigen::Matrix3d d_h_a;  // d (H(theta) a) / d theta
};
SampleIncrement IncrementOf(const Eigen::Vector3d& theta, const Eigen::Vector3d& a);

// What a preintegration derives from its sums at the end of its samples.
struct PreintegrationResult {
  Matrix96 bias_jacobian = Matrix96::Zero();
  Matrix15 covariance = Matrix15::Zero();
  // Smallest standard deviation of the rotation, velocity and position
  // blocks of the covariance (the re-integration threshold's scale).
  Eigen::Vector3d smallest_sigma = Eigen::Vector3d::Zero();
};

// The sums over an interval's samples from which its covariance and bias
// Jacobian follow in closed form (docs/THEORY.md 11.2): with the products of
// the per-sample transitions written as L_N M_k, the error at the end is
// zeta_N = L_N sum_k M_k u_k, u_k the sample's white noise plus the bias
// drift, so the bias Jacobian is L_N S with S = sum_k M_k, and the covariance
// needs S, sum_k M_k N_k M_k^T and the drift's sums below. Each sample costs a
// few 9 x 6 products instead of a 15 x 15 congruence.
class PreintegrationSums {
 public:
  // Adds M_k (9 x 6, columns gyro then accelerometer) with the sample's
  // input variances and bias step variances (per axis).
  void Add(const Matrix96& m, double gyro_variance, double accel_variance,
           double gyro_step_variance, double accel_step_variance);
  // The bias Jacobian L_N S and the covariance of [error; b_j - b_i] with
  // the error L_N sum_k M_k u_k.
  PreintegrationResult Result(const Matrix9& l) const;

 private:
  Matrix96 sum_ = Matrix96::Zero();            // S
  // Lower triangles of sum M N M^T and of sum S_{k+1} W_k S_{k+1}^T.
  Matrix9 noise_ = Matrix9::Zero();
  Matrix96 drift_cross_ = Matrix96::Zero();    // sum S_{k+1} W_k
  Matrix9 drift_ = Matrix9::Zero();
  Vector6 step_variance_ = Vector6::Zero();    // sum W_k
};

// What both forms share: the interval's samples, the linearization biases,
// the noise, the elapsed time and the sums, and what follows from them. A
// form supplies its own motion (ResetMotion, the per-sample Step that adds
// M_k to the sums and advances the motion) and L_N (EndTransform).
class Preintegration {
 public:
  virtual ~Preintegration() = default;

  // Adds one sample (throws std::invalid_argument, see ValidateSample;
  // nothing changes then).
  void Integrate(const ImuInput& sample);
  // Recomputes from the stored samples at new linearization biases.
  void Reintegrate(const Eigen::Vector3d& gyro_bias,
                   const Eigen::Vector3d& accel_bias);

  double elapsed() const { return elapsed_; }
  int num_samples() const { return static_cast<int>(samples_.size()); }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const std::vector<ImuInput>& samples() const { return samples_; }
  const ImuNoiseDensity& noise() const { return noise_; }
  // The bias Jacobian (rows in the form's error coordinates, columns
  // [b_g, b_a]) and the covariance of [error; b_j - b_i].
  const Matrix96& bias_jacobian() const { return Result().bias_jacobian; }
  const Matrix15& covariance() const { return Result().covariance; }
  // Whether the first-order bias correction at (b_g, b_a) neglects a term
  // larger than `fraction` of a preintegration sigma (docs/THEORY.md 11.4).
  bool NeedsReintegration(const Eigen::Vector3d& gyro_bias,
                          const Eigen::Vector3d& accel_bias,
                          double fraction = 0.1) const;
  // Thread safety: the const accessors fill a cache on first use after a
  // sample, so one object must not be read from two threads before it has
  // been read once (the keyframe problem reads each on the thread that
  // integrates it).

 protected:
  // Linearization biases (b_g, b_a) and the noise, which must be valid
  // (throws std::invalid_argument otherwise).
  Preintegration(const Eigen::Vector3d& gyro_bias,
                 const Eigen::Vector3d& accel_bias,
                 const ImuNoiseDensity& noise);
  Preintegration(const Preintegration&) = default;
  Preintegration& operator=(const Preintegration&) = default;

  // The motion at zero samples.
  virtual void ResetMotion() = 0;
  // Adds M_k of `sample` to sums() and advances the motion; elapsed() is
  // still the time before the sample.
  virtual void Step(const ImuInput& sample) = 0;
  // L_N at the current motion and elapsed().
  virtual Matrix9 EndTransform() const = 0;
  // |dv| and |dp| of the motion, the scale of the second-order terms the
  // re-integration rule bounds.
  virtual Eigen::Vector2d MotionSize() const = 0;

  PreintegrationSums& sums() { return sums_; }
  // The bias offset (b_g, b_a) - the linearization biases.
  Vector6 BiasOffset(const Eigen::Vector3d& gyro_bias,
                     const Eigen::Vector3d& accel_bias) const;
  // A factor's PreintegratedMotion with this motion `delta` and the
  // covariance of its residual at the truth.
  PreintegratedMotion MotionOf(const SE23d& delta,
                               const Matrix15& residual_covariance) const;

 private:
  void Reset();
  void Advance(const ImuInput& sample);
  // The result at the current samples, derived when first asked for (a
  // sample clears it): the keyframe problem asks several times per
  // interval, a sample loop never.
  const PreintegrationResult& Result() const;

  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  ImuNoiseDensity noise_;
  std::vector<ImuInput> samples_;
  double elapsed_ = 0.0;
  PreintegrationSums sums_;
  mutable std::optional<PreintegrationResult> result_;
};

class ImuPreintegration final : public Preintegration {
 public:
  ImuPreintegration(const Eigen::Vector3d& gyro_bias,
                    const Eigen::Vector3d& accel_bias,
                    const ImuNoiseDensity& noise);
  ImuPreintegration(const ImuPreintegration&) = default;
  ImuPreintegration& operator=(const ImuPreintegration&) = default;

  // Upsilon_ij at the linearization biases. bias_jacobian() is in its right
  // tangent: Upsilon(b + d) ~ Upsilon Exp(J d); covariance() has xi in the
  // right tangent of Upsilon.
  const SE23d& delta() const { return delta_; }
  // Upsilon at other biases through the first-order correction.
  SE23d CorrectedDelta(const Eigen::Vector3d& gyro_bias,
                       const Eigen::Vector3d& accel_bias) const;
  // covariance() with xi in the left tangent: Ad(Upsilon) applied to xi's
  // rows and columns.
  Matrix15 LeftTangentCovariance() const;
  // X_j predicted from X_i: Gamma Phi_T(X_i) Upsilon(b_i), biases of X_i.
  ExtendedPoseBiasd Predict(const ExtendedPoseBiasd& x_i,
                            const Eigen::Vector3d& gravity) const;
  // What PreintegratedImuFactor needs for the left- or right-invariant error
  // (throws std::invalid_argument for kForster).
  PreintegratedMotion Motion(PreintegratedError error) const;

 private:
  void ResetMotion() override;
  void Step(const ImuInput& sample) override;
  Matrix9 EndTransform() const override;
  Eigen::Vector2d MotionSize() const override;

  SE23d delta_;
};

class ForsterPreintegration final : public Preintegration {
 public:
  ForsterPreintegration(const Eigen::Vector3d& gyro_bias,
                        const Eigen::Vector3d& accel_bias,
                        const ImuNoiseDensity& noise);
  ForsterPreintegration(const ForsterPreintegration&) = default;
  ForsterPreintegration& operator=(const ForsterPreintegration&) = default;

  // Forster's deltas. bias_jacobian() has rows [dphi; ddv; ddp]:
  // dR(b + d) ~ dR Exp(J_phi d), dv(b + d) ~ dv + J_v d, dp(b + d) ~ dp + J_p d;
  // covariance() is that of [dphi; ddv; ddp; b_j - b_i].
  const Eigen::Matrix3d& delta_rotation() const { return delta_rotation_; }
  const Eigen::Vector3d& delta_velocity() const { return delta_velocity_; }
  const Eigen::Vector3d& delta_position() const { return delta_position_; }
  ExtendedPoseBiasd Predict(const ExtendedPoseBiasd& x_i,
                            const Eigen::Vector3d& gravity) const;
  // What PreintegratedImuFactor needs for Forster's error.
  PreintegratedMotion Motion() const;

 private:
  void ResetMotion() override;
  void Step(const ImuInput& sample) override;
  Matrix9 EndTransform() const override;
  Eigen::Vector2d MotionSize() const override;

  Eigen::Matrix3d delta_rotation_;
  Eigen::Vector3d delta_velocity_;
  Eigen::Vector3d delta_position_;
};

// The median of the data's sample periods (throws std::invalid_argument for
// data without samples).
double MedianSamplePeriod(const Dataset& data);
// The data's datasheet noise, or its per-sample noise at the median sample
// period as densities (ImuNoiseDensity::FromPerSample).
ImuNoiseDensity NoiseDensityOf(const Dataset& data);

}  // namespace lieslam::imu

#endif  // LIESLAM_IMU_PREINTEGRATION_H_
