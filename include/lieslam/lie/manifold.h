// Ceres manifolds for left and right perturbation of any lieslam group, and
// the one mechanism by which analytic factors hand Ceres tangent Jacobians.
//
//   RightPerturbation<G>: Plus(X, d) = X Exp(d),  Minus(Y, X) = Log(X^{-1} Y)
//   LeftPerturbation<G>:  Plus(X, d) = Exp(d) X,  Minus(Y, X) = Log(Y X^{-1})
//
// PlusJacobian is the true D_2 Plus(X, 0) (ambient x tangent, row-major) and
// MinusJacobian the true D_1 Minus(X, X) (tangent x ambient). Their product
// MinusJacobian * PlusJacobian is the identity.
//
// Tangent Jacobians (docs/CONVENTIONS.md, "How factors hand Jacobians to
// Ceres"): a factor computes J_tan = d r(Plus(X, d)) / d d at d = 0 and
// writes the ambient block J_amb = J_tan * MinusJacobian(X). Ceres multiplies
// by PlusJacobian(X), so the product it uses is exactly J_tan, and
// ceres::GradientChecker and autodiff costs on the same block stay valid.
#ifndef LIESLAM_LIE_MANIFOLD_H_
#define LIESLAM_LIE_MANIFOLD_H_

#include <ceres/manifold.h>

#include <Eigen/Core>

#include "lieslam/lie/storage.h"

namespace lieslam {

enum class Perturbation { kLeft, kRight };

inline const char* PerturbationName(Perturbation p) {
  return p == Perturbation::kLeft ? "left" : "right";
}

// Group is an owned double-valued lieslam group (SE3d, SE23d, SE2d, ...).
template <class Group, Perturbation kSide>
class PerturbationManifold final : public ceres::Manifold {
 public:
  static constexpr int kAmbient = Group::kNumParameters;
  static constexpr int kTangent = Group::kDof;
  static constexpr Perturbation kPerturbation = kSide;
  using GroupType = Group;
  using ConstView = typename Group::template ViewType<ConstMap>;
  using Tangent = typename Group::Tangent;

  int AmbientSize() const override { return kAmbient; }
  int TangentSize() const override { return kTangent; }

  static Group PlusOf(const Group& x, const Tangent& delta) {
    Group result = kSide == Perturbation::kRight ? x * Group::Exp(delta)
                                                 : Group::Exp(delta) * x;
    result.Normalize();
    return result;
  }

  static Tangent MinusOf(const Group& y, const Group& x) {
    return kSide == Perturbation::kRight ? (x.Inverse() * y).Log()
                                         : (y * x.Inverse()).Log();
  }

  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override {
    PlusOf(Group(ConstView(x)), Eigen::Map<const Tangent>(delta))
        .ToArray(x_plus_delta);
    return true;
  }

  bool PlusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<typename Group::PlusJacobianType>{jacobian} =
        PlusJacobianAt(Group(ConstView(x)));
    return true;
  }

  // y's quaternion is normalized first, so that Minus does not depend on its
  // norm; MinusJacobian (whose radial column is zero) assumes exactly that.
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override {
    Group y_unit{ConstView(y)};
    y_unit.Normalize();
    Eigen::Map<Tangent>{y_minus_x} = MinusOf(y_unit, Group(ConstView(x)));
    return true;
  }

  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<typename Group::MinusJacobianType>{jacobian} =
        MinusJacobianAt(Group(ConstView(x)));
    return true;
  }

  static typename Group::PlusJacobianType PlusJacobianAt(const Group& x) {
    return kSide == Perturbation::kRight ? x.RightPlusJacobian()
                                         : x.LeftPlusJacobian();
  }

  static typename Group::MinusJacobianType MinusJacobianAt(const Group& x) {
    return kSide == Perturbation::kRight ? x.RightMinusJacobian()
                                         : x.LeftMinusJacobian();
  }

  // Writes J_amb = J_tan * MinusJacobian(x) to `ambient` (row-major,
  // kRows x kAmbient), the block a cost function returns to Ceres, through
  // the group's Times{Right,Left}MinusJacobian (SEK3 skips the Minus
  // Jacobian's zero blocks). `tangent` is evaluated once first: the group
  // reads it block by block, and each block of a product expression would
  // compute the whole product again.
  template <int kRows, class Derived>
  static void TangentToAmbient(const Group& x,
                               const Eigen::MatrixBase<Derived>& tangent,
                               double* ambient) {
    const Eigen::Matrix<double, kRows, kTangent> evaluated = tangent;
    Eigen::Map<RowMajorMatrix<double, kRows, kAmbient>> out(ambient);
    if constexpr (kSide == Perturbation::kRight) {
      x.TimesRightMinusJacobian(evaluated, out);
    } else {
      x.TimesLeftMinusJacobian(evaluated, out);
    }
  }
};

template <class Group>
using LeftPerturbation = PerturbationManifold<Group, Perturbation::kLeft>;
template <class Group>
using RightPerturbation = PerturbationManifold<Group, Perturbation::kRight>;

}  // namespace lieslam

#endif  // LIESLAM_LIE_MANIFOLD_H_
