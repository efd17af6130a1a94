// SE_K(2) for K = 0 (SO(2)) and K = 1 (SE(2)), the groups of 2D pose graphs.
//
// Storage (docs/CONVENTIONS.md): [cos theta, sin theta, tx, ty] (a unit
// complex number, then the translation); tangent [phi, rho_x, rho_y],
// rotation first as in 3D. With S = [[0, -1], [1, 0]] (so R = cI + sS):
//   Exp(xi)  = (R(phi), V rho),  V = (sin/phi) I + ((1 - cos)/phi) S
//   Log(X)   = (atan2(s, c), V^{-1} t)
//   Ad(X)    = [[1, 0], [-S t, R]],   ad(xi) = [[0, 0], [-S rho, phi S]]
//   J_l(xi)  = [[1, 0], [-W S rho, V]],
//              W = ((1 - cos)/phi^2) I + ((phi - sin)/phi^2) S
//   J_l^{-1} = [[1, 0], [V^{-1} W S rho, V^{-1}]],  J_r(xi) = J_l(-xi)
// (J_l = sum_n ad^n / (n+1)! summed in closed form: the rotation block of
// ad^n is (phi S)^n, and S^2 = -I.)
#ifndef LIESLAM_LIE_SEK2_H_
#define LIESLAM_LIE_SEK2_H_

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "lieslam/lie/rotation_math.h"
#include "lieslam/lie/storage.h"

namespace lieslam {

template <typename Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;

template <typename Scalar_, int K, typename Access = Owned>
class SEK2 {
  static_assert(K == 0 || K == 1, "SEK2 supports SO(2) and SE(2)");

 public:
  using Scalar = Scalar_;
  static constexpr int kNumVectors = K;
  // Size of the rotation part of the tangent (3 in 3D, 1 in 2D).
  static constexpr int kRotDof = 1;
  static constexpr int kDof = 1 + 2 * K;
  static constexpr int kNumParameters = 2 + 2 * K;
  static constexpr int kMatrixSize = 2 + K;
  static constexpr int kRot = 0;
  static constexpr int kTrans = 1;

  using Plain = SEK2<Scalar, K, Owned>;
  template <class A>
  using ViewType = SEK2<Scalar, K, A>;
  using Tangent = Eigen::Matrix<Scalar, kDof, 1>;
  using Jacobian = Eigen::Matrix<Scalar, kDof, kDof>;
  using MatrixType = Eigen::Matrix<Scalar, kMatrixSize, kMatrixSize>;
  using Complex = Vector2<Scalar>;
  using Vectors = Eigen::Matrix<Scalar, 2 * K, 1>;
  using Vector2Type = Vector2<Scalar>;
  using Matrix2Type = Matrix2<Scalar>;
  // Row-major, as Ceres wants.
  using PlusJacobianType = RowMajorMatrix<Scalar, kNumParameters, kDof>;
  using MinusJacobianType =
      Eigen::Matrix<Scalar, kDof, kNumParameters, Eigen::RowMajor>;

  template <class A = Access,
            std::enable_if_t<std::is_same<A, Owned>::value, int> = 0>
  SEK2() : complex_(Scalar(1), Scalar(0)), vectors_(Vectors::Zero()) {}

  // From an angle (and a translation for SE(2)).
  template <class... Vs, class A = Access,
            std::enable_if_t<
                std::is_same<A, Owned>::value && sizeof...(Vs) == K, int> = 0>
  explicit SEK2(const Scalar& theta, const Vs&... translation) {
    using std::cos;
    using std::sin;
    complex_ << cos(theta), sin(theta);
    ((vectors_ = translation), ...);
  }

  template <class A = Access,
            std::enable_if_t<!std::is_same<A, Owned>::value, int> = 0>
  explicit SEK2(internal::PointerOf<Scalar, Access> data)
      : complex_(data), vectors_(data + 2) {}

  template <class A2, class A = Access,
            std::enable_if_t<std::is_same<A, Owned>::value &&
                                 !std::is_same<A2, Owned>::value,
                             int> = 0>
  SEK2(const SEK2<Scalar, K, A2>& other)  // NOLINT: implicit, like Eigen
  : complex_(other.complex()), vectors_(other.vectors()) {}

  SEK2(const SEK2& other) = default;
  SEK2& operator=(const SEK2& other) {
    complex_ = other.complex();
    vectors_ = other.vectors();
    return *this;
  }
  template <class A2>
  SEK2& operator=(const SEK2<Scalar, K, A2>& other) {
    complex_ = other.complex();
    vectors_ = other.vectors();
    return *this;
  }

  // From outside data: the unit complex number is renormalized.
  static Plain FromComplexAndVectors(const Complex& z, const Vectors& t) {
    Plain x;
    x.complex() = z.normalized();
    x.vectors() = t;
    return x;
  }

  static Plain Identity() { return Plain(); }

  // The same group over another scalar type (double -> ceres::Jet).
  template <class T>
  using Rebind = SEK2<T, K, Owned>;
  template <class T>
  Rebind<T> Cast() const {
    Rebind<T> x;
    x.complex() = complex_.template cast<T>();
    x.vectors() = vectors_.template cast<T>();
    return x;
  }

  // Restores unit norm after rounding (Ceres's Plus calls this).
  void Normalize() { complex_.normalize(); }

  const auto& complex() const { return complex_; }
  auto& complex() { return complex_; }
  const auto& vectors() const { return vectors_; }
  auto& vectors() { return vectors_; }
  Scalar angle() const {
    using std::atan2;
    return atan2(complex_.y(), complex_.x());
  }
  Matrix2Type rotation() const {
    Matrix2Type r;
    r << complex_.x(), -complex_.y(), complex_.y(), complex_.x();
    return r;
  }
  auto translation() const { return vectors_.template head<2>(); }

  void ToArray(Scalar* out) const {
    Eigen::Map<Complex>{out} = complex_;
    Eigen::Map<Vectors>{out + 2} = vectors_;
  }

  Plain Inverse() const {
    Plain x;
    x.complex() << complex_.x(), -complex_.y();
    if constexpr (K == 1) {
      x.vectors() = -(rotation().transpose() * vectors_);
    }
    return x;
  }

  template <class A2>
  Plain operator*(const SEK2<Scalar, K, A2>& other) const {
    Plain x;
    x.complex() = Multiply(complex_, other.complex());
    if constexpr (K == 1) {
      x.vectors() = vectors_ + rotation() * other.vectors();
    }
    return x;
  }

  Vector2Type Act(const Vector2Type& p) const {
    if constexpr (K == 1) {
      return rotation() * p + vectors_;
    } else {
      return rotation() * p;
    }
  }

  static Plain Exp(const Tangent& xi) {
    using std::cos;
    using std::sin;
    const Scalar phi = xi(0);
    Plain x;
    x.complex() << cos(phi), sin(phi);
    if constexpr (K == 1) {
      x.vectors() = V(phi) * xi.template tail<2>();
    }
    return x;
  }

  Tangent Log() const {
    Tangent xi;
    xi(0) = angle();
    if constexpr (K == 1) {
      xi.template tail<2>() = VInverse(xi(0)) * vectors_;
    }
    return xi;
  }

  static MatrixType Hat(const Tangent& xi) {
    MatrixType m = MatrixType::Zero();
    m.template block<2, 2>(0, 0) = xi(0) * S();
    if constexpr (K == 1) {
      m.template block<2, 1>(0, 2) = xi.template tail<2>();
    }
    return m;
  }

  static Tangent Vee(const MatrixType& m) {
    Tangent xi;
    xi(0) = m(1, 0);
    if constexpr (K == 1) {
      xi.template tail<2>() = m.template block<2, 1>(0, 2);
    }
    return xi;
  }

  MatrixType Matrix() const {
    MatrixType m = MatrixType::Identity();
    m.template block<2, 2>(0, 0) = rotation();
    if constexpr (K == 1) {
      m.template block<2, 1>(0, 2) = vectors_;
    }
    return m;
  }

  Jacobian Adjoint() const {
    Jacobian m = Jacobian::Identity();
    if constexpr (K == 1) {
      m.template block<2, 1>(1, 0) = -S() * vectors_;
      m.template block<2, 2>(1, 1) = rotation();
    }
    return m;
  }

  static Jacobian ad(const Tangent& xi) {
    Jacobian m = Jacobian::Zero();
    if constexpr (K == 1) {
      m.template block<2, 1>(1, 0) = -S() * xi.template tail<2>();
      m.template block<2, 2>(1, 1) = xi(0) * S();
    }
    return m;
  }

  static Jacobian Jl(const Tangent& xi) {
    Jacobian m = Jacobian::Identity();
    if constexpr (K == 1) {
      const Scalar phi = xi(0);
      m.template block<2, 1>(1, 0) = -W(phi) * S() * xi.template tail<2>();
      m.template block<2, 2>(1, 1) = V(phi);
    }
    return m;
  }

  static Jacobian JlInv(const Tangent& xi) {
    Jacobian m = Jacobian::Identity();
    if constexpr (K == 1) {
      const Scalar phi = xi(0);
      const Matrix2Type v_inv = VInverse(phi);
      m.template block<2, 1>(1, 0) =
          v_inv * W(phi) * S() * xi.template tail<2>();
      m.template block<2, 2>(1, 1) = v_inv;
    }
    return m;
  }

  static Jacobian Jr(const Tangent& xi) { return Jl(-xi); }
  static Jacobian JrInv(const Tangent& xi) { return JlInv(-xi); }

  // d(X Exp(d))/dd at 0: complex rows (-s, c) for phi; translation rows R.
  PlusJacobianType RightPlusJacobian() const {
    PlusJacobianType jac = PlusJacobianType::Zero();
    jac(0, 0) = -complex_.y();
    jac(1, 0) = complex_.x();
    if constexpr (K == 1) {
      jac.template block<2, 2>(2, 1) = rotation();
    }
    return jac;
  }

  // d(Exp(d) X)/dd at 0: complex rows (-s, c); translation rows S t for phi
  // and I for rho.
  PlusJacobianType LeftPlusJacobian() const {
    PlusJacobianType jac = PlusJacobianType::Zero();
    jac(0, 0) = -complex_.y();
    jac(1, 0) = complex_.x();
    if constexpr (K == 1) {
      jac.template block<2, 1>(2, 0) = S() * vectors_;
      jac.template block<2, 2>(2, 1).setIdentity();
    }
    return jac;
  }

  // out = tangent * RightMinusJacobian() and tangent * LeftMinusJacobian()
  // (rows x kNumParameters), as SEK3 offers them; at 2D's sizes (at most
  // 3 x 4) the plain product.
  template <int kRows>
  void TimesRightMinusJacobian(
      const Eigen::Matrix<Scalar, kRows, kDof>& tangent,
      Eigen::Map<RowMajorMatrix<Scalar, kRows, kNumParameters>> out) const {
    out.noalias() = tangent.lazyProduct(RightMinusJacobian());
  }
  template <int kRows>
  void TimesLeftMinusJacobian(
      const Eigen::Matrix<Scalar, kRows, kDof>& tangent,
      Eigen::Map<RowMajorMatrix<Scalar, kRows, kNumParameters>> out) const {
    out.noalias() = tangent.lazyProduct(LeftMinusJacobian());
  }

  // d Log(X^{-1} Y)/dY at Y = X: phi row (-s, c); rho rows R^T.
  MinusJacobianType RightMinusJacobian() const {
    MinusJacobianType jac = MinusJacobianType::Zero();
    jac(0, 0) = -complex_.y();
    jac(0, 1) = complex_.x();
    if constexpr (K == 1) {
      jac.template block<2, 2>(1, 2) = rotation().transpose();
    }
    return jac;
  }

  // d Log(Y X^{-1})/dY at Y = X: phi row (-s, c); rho rows -S t (-s, c) for
  // the complex part and I for the translation.
  MinusJacobianType LeftMinusJacobian() const {
    MinusJacobianType jac = MinusJacobianType::Zero();
    jac(0, 0) = -complex_.y();
    jac(0, 1) = complex_.x();
    if constexpr (K == 1) {
      jac.template block<2, 2>(1, 0) =
          -S() * vectors_ * jac.template block<1, 2>(0, 0);
      jac.template block<2, 2>(1, 2).setIdentity();
    }
    return jac;
  }

 private:
  static Matrix2Type S() {
    Matrix2Type s;
    s << Scalar(0), Scalar(-1), Scalar(1), Scalar(0);
    return s;
  }

  static Complex Multiply(const Complex& a, const Complex& b) {
    return Complex(a.x() * b.x() - a.y() * b.y(),
                   a.y() * b.x() + a.x() * b.y());
  }

  // V = (sin phi / phi) I + ((1 - cos phi) / phi) S.
  static Matrix2Type V(const Scalar& phi) {
    const Scalar phi2 = phi * phi;
    const Scalar sinc =
        Scalar(1) - phi2 * rotation::ThetaMinusSinOverTheta3(phi2);
    const Scalar cosc = phi * rotation::OneMinusCosOverTheta2(phi2);
    return sinc * Matrix2Type::Identity() + cosc * S();
  }

  // V^{-1} = (a I - b S) / (a^2 + b^2) for V = a I + b S.
  static Matrix2Type VInverse(const Scalar& phi) {
    const Matrix2Type v = V(phi);
    const Scalar a = v(0, 0);
    const Scalar b = v(1, 0);
    return (a * Matrix2Type::Identity() - b * S()) / (a * a + b * b);
  }

  // W = ((1 - cos)/phi^2) I + ((phi - sin)/phi^2) S.
  static Matrix2Type W(const Scalar& phi) {
    const Scalar phi2 = phi * phi;
    return rotation::OneMinusCosOverTheta2(phi2) * Matrix2Type::Identity() +
           phi * rotation::ThetaMinusSinOverTheta3(phi2) * S();
  }

  typename internal::StorageOf<Complex, Access>::type complex_;
  typename internal::StorageOf<Vectors, Access>::type vectors_;
};

}  // namespace lieslam

#endif  // LIESLAM_LIE_SEK2_H_
