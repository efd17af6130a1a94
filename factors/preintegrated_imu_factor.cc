#include "lieslam/factors/preintegrated_imu_factor.h"

#include "lieslam/lie/rotation_math.h"

namespace lieslam {
namespace {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix96 = Eigen::Matrix<double, 9, 6>;
using Vector9 = Eigen::Matrix<double, 9, 1>;
using rotation::Skew;

// Tangent Jacobian blocks of the 9-vector motion error with respect to each
// state's pose (9 columns) and the biases of X_i (6 columns).
struct MotionJacobians {
  Matrix9 pose_i;
  Matrix96 bias_i;
  Matrix9 pose_j;
};

// J_r^{-1} of SO(3) (the Forster rows need it apart from SE_2(3)'s).
Eigen::Matrix3d RotationJrInv(const Eigen::Vector3d& phi) {
  return rotation::LeftJacobianInverse<double>(Eigen::Vector3d(-phi));
}

// B_T applied on the right: B_T adds T times the rho columns to the nu
// columns.
Matrix9 TimesDrift(const Matrix9& m, double elapsed) {
  Matrix9 out = m;
  out.middleCols<3>(se23::kVel) += elapsed * m.middleCols<3>(se23::kPos);
  return out;
}

template <Perturbation kSide>
Vector9 InvariantError(const PreintegratedMotion& motion, bool left_invariant,
                       const Eigen::Vector3d& gravity,
                       const ExtendedPoseBiasd& x_i,
                       const ExtendedPoseBiasd& x_j, const Vector9& correction,
                       MotionJacobians* jac) {
  const SE23d pose_i = PoseOf(x_i);
  const SE23d pose_j = PoseOf(x_j);
  const SE23d w = GravityAndDrift(pose_i, motion.elapsed, gravity);
  const SE23d z = w.Inverse() * pose_j;
  const SE23d u = motion.delta * SE23d::Exp(correction);
  const Vector9 e = left_invariant ? (z.Inverse() * u).Log()
                                   : (u * z.Inverse()).Log();
  if (jac == nullptr) return e;

  const Matrix9 jr_inv = SE23d::JrInv(e);
  const Matrix9 jl_inv = SE23d::JlInv(e);
  // Coefficient-based products throughout: at 9 x 9 Eigen's GEMM path
  // spends more on packing than on arithmetic.
  const Matrix96 j_c = SE23d::Jr(correction).lazyProduct(motion.bias_jacobian);
  // Phi_T(P_i) without gravity: the automorphism whose differential is B_T.
  const SE23d phi_i = GravityAndDrift(pose_i, motion.elapsed,
                                      Eigen::Vector3d::Zero());
  Matrix9 side_i = Matrix9::Identity();  // maps d_i into Phi's frame
  Matrix9 side_j = Matrix9::Identity();
  if constexpr (kSide == Perturbation::kLeft) {
    side_i = phi_i.Inverse().Adjoint();
    side_j = pose_j.Inverse().Adjoint();
  }
  if (left_invariant) {
    const Matrix9 jr_inv_ad = jr_inv.lazyProduct(u.Inverse().Adjoint());
    jac->pose_i = TimesDrift(jr_inv_ad.lazyProduct(side_i), motion.elapsed);
    jac->bias_i = jr_inv.lazyProduct(j_c);
    jac->pose_j = -jl_inv.lazyProduct(side_j);
  } else {
    const Matrix9 jl_inv_ad = jl_inv.lazyProduct(u.Adjoint());
    jac->pose_i = TimesDrift(jr_inv.lazyProduct(side_i), motion.elapsed);
    jac->bias_i = jl_inv_ad.lazyProduct(j_c);
    jac->pose_j = -jl_inv_ad.lazyProduct(side_j);
  }
  return e;
}

// Forster's error. Its derivatives are taken in the physical perturbations
// (C <- C Exp(dtheta), v <- v + dv, r <- r + dr, world frame) and mapped to
// the side's tangent: right d = (dphi, dnu, drho) gives dtheta = dphi,
// dv = C dnu, dr = C drho; left gives dtheta = C^T dphi, dv = dnu - v^ dphi,
// dr = drho - r^ dphi.
template <Perturbation kSide>
Vector9 ForsterError(const PreintegratedMotion& motion,
                     const Eigen::Vector3d& gravity,
                     const ExtendedPoseBiasd& x_i, const ExtendedPoseBiasd& x_j,
                     const Vector9& correction, MotionJacobians* jac) {
  const double t = motion.elapsed;
  const Eigen::Matrix3d ci = x_i.rotation();
  const Eigen::Matrix3d cj = x_j.rotation();
  const Eigen::Matrix3d ci_t = ci.transpose();
  const Eigen::Vector3d vi = x_i.vector(epb::kVelocity);
  const Eigen::Vector3d vj = x_j.vector(epb::kVelocity);
  const Eigen::Vector3d ri = x_i.vector(epb::kPosition);
  const Eigen::Vector3d rj = x_j.vector(epb::kPosition);
  const Eigen::Vector3d c_phi = correction.segment<3>(se23::kRot);
  const Eigen::Matrix3d dr_c =
      motion.delta.rotation() *
      rotation::ExpQuaternion<double>(c_phi).toRotationMatrix();
  const Eigen::Vector3d w_v = vj - vi - gravity * t;
  const Eigen::Vector3d w_p = rj - ri - vi * t - 0.5 * gravity * t * t;
  Vector9 e;
  const Eigen::Vector3d e_phi = rotation::LogQuaternion<double>(
      Eigen::Quaterniond(dr_c.transpose() * ci_t * cj));
  e.segment<3>(se23::kRot) = e_phi;
  e.segment<3>(se23::kVel) = ci_t * w_v - motion.delta.vector(se23::kVelocity) -
                             correction.segment<3>(se23::kVel);
  e.segment<3>(se23::kPos) = ci_t * w_p - motion.delta.vector(se23::kPosition) -
                             correction.segment<3>(se23::kPos);
  if (jac == nullptr) return e;

  const Eigen::Matrix3d jl_inv =
      rotation::LeftJacobianInverse<double>(e_phi);
  const Eigen::Matrix3d jr_inv = RotationJrInv(e_phi);
  // Physical derivatives, columns [dtheta, dv, dr].
  Matrix9 phys_i = Matrix9::Zero();
  phys_i.block<3, 3>(0, 0) = -jl_inv * dr_c.transpose();
  phys_i.block<3, 3>(3, 0) = Skew<double>(ci_t * w_v);
  phys_i.block<3, 3>(3, 3) = -ci_t;
  phys_i.block<3, 3>(6, 0) = Skew<double>(ci_t * w_p);
  phys_i.block<3, 3>(6, 3) = -t * ci_t;
  phys_i.block<3, 3>(6, 6) = -ci_t;
  Matrix9 phys_j = Matrix9::Zero();
  phys_j.block<3, 3>(0, 0) = jr_inv;
  phys_j.block<3, 3>(3, 3) = ci_t;
  phys_j.block<3, 3>(6, 6) = ci_t;

  const auto to_tangent = [](const ExtendedPoseBiasd& x) {
    Matrix9 m = Matrix9::Zero();
    const Eigen::Matrix3d c = x.rotation();
    if constexpr (kSide == Perturbation::kRight) {
      m.block<3, 3>(0, 0).setIdentity();
      m.block<3, 3>(3, 3) = c;
      m.block<3, 3>(6, 6) = c;
    } else {
      m.block<3, 3>(0, 0) = c.transpose();
      m.block<3, 3>(3, 0) = -Skew<double>(x.vector(epb::kVelocity));
      m.block<3, 3>(3, 3).setIdentity();
      m.block<3, 3>(6, 0) = -Skew<double>(x.vector(epb::kPosition));
      m.block<3, 3>(6, 6).setIdentity();
    }
    return m;
  };
  jac->pose_i = phys_i.lazyProduct(to_tangent(x_i));
  jac->pose_j = phys_j.lazyProduct(to_tangent(x_j));
  // dR_c(b + d) = dR_c Exp(J_r(c_phi) J_phi d): the rotation row as the
  // dtheta_i one with dR_c^T's frame; the vector rows are -J_nu, -J_rho.
  jac->bias_i.topRows<3>() =
      -jl_inv * rotation::LeftJacobian<double>(Eigen::Vector3d(-c_phi)) *
      motion.bias_jacobian.topRows<3>();
  jac->bias_i.bottomRows<6>() = -motion.bias_jacobian.bottomRows<6>();
  return e;
}

}  // namespace

template <Perturbation kSide>
typename PreintegratedImuFactor<kSide>::Vector15
PreintegratedImuFactor<kSide>::Error(const ExtendedPoseBiasd& x_i,
                                     const ExtendedPoseBiasd& x_j,
                                     Matrix15* jacobian_i,
                                     Matrix15* jacobian_j) const {
  const PreintegratedMotion& motion = *motion_;
  Eigen::Matrix<double, 6, 1> bias_offset;
  bias_offset << x_i.bias(epb::kGyro) - motion.gyro_bias,
      x_i.bias(epb::kAccel) - motion.accel_bias;
  const Vector9 correction = motion.bias_jacobian * bias_offset;
  MotionJacobians jac;
  MotionJacobians* jac_ptr =
      jacobian_i != nullptr || jacobian_j != nullptr ? &jac : nullptr;
  Vector15 error;
  if (error_ == PreintegratedError::kForster) {
    error.head<9>() =
        ForsterError<kSide>(motion, gravity_, x_i, x_j, correction, jac_ptr);
  } else {
    error.head<9>() = InvariantError<kSide>(
        motion, error_ == PreintegratedError::kLeftInvariant, gravity_, x_i,
        x_j, correction, jac_ptr);
  }
  error.segment<3>(9) = x_j.bias(epb::kGyro) - x_i.bias(epb::kGyro);
  error.segment<3>(12) = x_j.bias(epb::kAccel) - x_i.bias(epb::kAccel);
  if (jacobian_i != nullptr) {
    jacobian_i->setZero();
    jacobian_i->topLeftCorner<9, 9>() = jac.pose_i;
    jacobian_i->topRightCorner<9, 6>() = jac.bias_i;
    jacobian_i->bottomRightCorner<6, 6>() = -Eigen::Matrix<double, 6, 6>::Identity();
  }
  if (jacobian_j != nullptr) {
    jacobian_j->setZero();
    jacobian_j->topLeftCorner<9, 9>() = jac.pose_j;
    jacobian_j->bottomRightCorner<6, 6>().setIdentity();
  }
  return error;
}

template <Perturbation kSide>
bool PreintegratedImuFactor<kSide>::Evaluate(double const* const* parameters,
                                             double* residuals,
                                             double** jacobians) const {
  using Group = ExtendedPoseBiasd;
  const Group x_i{Group::ViewType<ConstMap>(parameters[0])};
  const Group x_j{Group::ViewType<ConstMap>(parameters[1])};
  const bool want_i = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_j = jacobians != nullptr && jacobians[1] != nullptr;
  Matrix15 jacobian_i;
  Matrix15 jacobian_j;
  const Vector15 error = Error(x_i, x_j, want_i ? &jacobian_i : nullptr,
                               want_j ? &jacobian_j : nullptr);
  const Matrix15& s = motion_->sqrt_information;
  Eigen::Map<Vector15>{residuals} = s * error;
  if (want_i) {
    Manifold::template TangentToAmbient<15>(
        x_i, Matrix15(s.lazyProduct(jacobian_i)), jacobians[0]);
  }
  if (want_j) {
    Manifold::template TangentToAmbient<15>(
        x_j, Matrix15(s.lazyProduct(jacobian_j)), jacobians[1]);
  }
  return true;
}

template class PreintegratedImuFactor<Perturbation::kLeft>;
template class PreintegratedImuFactor<Perturbation::kRight>;

}  // namespace lieslam
