// SE_K(3) x R^{3B}: one template for SO(3) (K=0), SE(3) (K=1), SE_2(3)
// (K=2) and the 15-DOF extended pose with biases (K=2, B=2). The K vectors
// t_1..t_K are rotated by the attitude (translations of the matrix group);
// the B bias vectors form an abelian R^3 factor each.
//
// Storage (docs/CONVENTIONS.md "Storage"): [qx qy qz qw, t_1, ..., t_K,
// b_1, ..., b_B], Eigen's quaternion coefficient order, unit quaternion.
// Tangent: [phi, rho_1, ..., rho_K, beta_1, ..., beta_B], rotation first.
//
// Formulas (docs/THEORY.md Section 1):
//   Exp(xi)  = (Exp(phi), J rho_1, ..., J rho_K, beta_1, ..., beta_B),
//              J = J_l(phi) of SO(3)
//   Log(X)   = (phi, J^{-1} t_1, ..., J^{-1} t_K, b_1, ..., b_B)
//   Ad(X)    = [[C, 0], [t_i^ C, C]] per vector block, identity on biases
//   ad(xi)   = [[phi^, 0], [rho_i^, phi^]], zero on biases
//   J_l(xi)  = [[J, 0], [Q(phi, rho_i), J]], identity on biases
//   J_l^{-1} = [[J^{-1}, 0], [-J^{-1} Q J^{-1}, J^{-1}]]
//   J_r(xi)  = J_l(-xi), J_r^{-1}(xi) = J_l^{-1}(-xi)
// defined by Exp(xi + d) ~ Exp(J_l(xi) d) Exp(xi) = Exp(xi) Exp(J_r(xi) d).
#ifndef LIESLAM_LIE_SEK3_H_
#define LIESLAM_LIE_SEK3_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

#include "lieslam/lie/rotation_math.h"
#include "lieslam/lie/storage.h"

namespace lieslam {

template <typename Scalar_, int K, int B, typename Access = Owned>
class SEK3 {
 public:
  using Scalar = Scalar_;
  static constexpr int kNumVectors = K;
  // Size of the rotation part of the tangent (3 in 3D, 1 in 2D).
  static constexpr int kRotDof = 3;
  static constexpr int kNumBiases = B;
  static constexpr int kDof = 3 + 3 * K + 3 * B;
  static constexpr int kNumParameters = 4 + 3 * K + 3 * B;
  // Side of the square matrix representation (docs/THEORY.md Section 1): a
  // (3+K)-square block for SE_K(3) and a 4-square block per bias.
  static constexpr int kMatrixSize = 3 + K + 4 * B;
  // Tangent offsets: rotation first, then vectors, then biases.
  static constexpr int kRot = 0;
  static constexpr int VectorOffset(int i) { return 3 + 3 * i; }
  static constexpr int BiasOffset(int j) { return 3 + 3 * K + 3 * j; }

  using Plain = SEK3<Scalar, K, B, Owned>;
  template <class A>
  using ViewType = SEK3<Scalar, K, B, A>;
  using Tangent = Eigen::Matrix<Scalar, kDof, 1>;
  using Jacobian = Eigen::Matrix<Scalar, kDof, kDof>;
  using MatrixType = Eigen::Matrix<Scalar, kMatrixSize, kMatrixSize>;
  using Quaternion = Eigen::Quaternion<Scalar>;
  using Vector3Type = Vector3<Scalar>;
  using Matrix3Type = Matrix3<Scalar>;
  using Vectors = Eigen::Matrix<Scalar, 3 * (K + B), 1>;
  // Jacobians of Plus with respect to the tangent at zero (ambient x tangent)
  // and of Minus with respect to its first argument (tangent x ambient).
  using PlusJacobianType =
      Eigen::Matrix<Scalar, kNumParameters, kDof, Eigen::RowMajor>;
  using MinusJacobianType =
      Eigen::Matrix<Scalar, kDof, kNumParameters, Eigen::RowMajor>;

  // Identity (owned storage only).
  template <class A = Access,
            std::enable_if_t<std::is_same<A, Owned>::value, int> = 0>
  SEK3() : quaternion_(Quaternion::Identity()), vectors_(Vectors::Zero()) {}

  // From outside data: the quaternion is renormalized. Takes the attitude and
  // then exactly K + B 3-vectors, in storage order.
  template <
      class... Vs, class A = Access,
      std::enable_if_t<std::is_same<A, Owned>::value && sizeof...(Vs) == K + B,
                       int> = 0>
  explicit SEK3(const Quaternion& q, const Vs&... vectors)
      : quaternion_(q.normalized()) {
    int i = 0;
    ((vectors_.template segment<3>(3 * i++) = vectors), ...);
  }

  // A view over kNumParameters scalars at `data`.
  template <class A = Access,
            std::enable_if_t<!std::is_same<A, Owned>::value, int> = 0>
  explicit SEK3(internal::PointerOf<Scalar, Access> data)
      : quaternion_(data), vectors_(data + 4) {}

  // A copy of a view (or of another owned group).
  template <class A2, class A = Access,
            std::enable_if_t<std::is_same<A, Owned>::value &&
                                 !std::is_same<A2, Owned>::value,
                             int> = 0>
  SEK3(const SEK3<Scalar, K, B, A2>& other)  // NOLINT: implicit, like Eigen
  : quaternion_(other.quaternion()), vectors_(other.vectors()) {}

  SEK3(const SEK3& other) = default;

  SEK3& operator=(const SEK3& other) {
    quaternion_.coeffs() = other.quaternion().coeffs();
    vectors_ = other.vectors();
    return *this;
  }
  template <class A2>
  SEK3& operator=(const SEK3<Scalar, K, B, A2>& other) {
    quaternion_.coeffs() = other.quaternion().coeffs();
    vectors_ = other.vectors();
    return *this;
  }

  // Unit quaternion taken as is (no renormalization): for results of group
  // operations, which are unit to rounding.
  static Plain FromUnitQuaternionAndVectors(const Quaternion& q,
                                            const Vectors& vectors) {
    Plain x;
    x.quaternion().coeffs() = q.coeffs();
    x.vectors() = vectors;
    return x;
  }

  static Plain Identity() { return Plain(); }

  // The same group over another scalar type (double -> ceres::Jet).
  template <class T>
  using Rebind = SEK3<T, K, B, Owned>;
  template <class T>
  Rebind<T> Cast() const {
    Rebind<T> x;
    x.quaternion().coeffs() = quaternion_.coeffs().template cast<T>();
    x.vectors() = vectors_.template cast<T>();
    return x;
  }

  // Restores unit norm after rounding (Ceres's Plus calls this).
  void Normalize() { quaternion_.normalize(); }

  const auto& quaternion() const { return quaternion_; }
  auto& quaternion() { return quaternion_; }
  const auto& vectors() const { return vectors_; }
  auto& vectors() { return vectors_; }
  Matrix3Type rotation() const { return quaternion_.toRotationMatrix(); }
  // t_i, i in [0, K).
  auto vector(int i) const { return vectors_.template segment<3>(3 * i); }
  auto vector(int i) { return vectors_.template segment<3>(3 * i); }
  // b_j, j in [0, B).
  auto bias(int j) const { return vectors_.template segment<3>(3 * (K + j)); }
  auto bias(int j) { return vectors_.template segment<3>(3 * (K + j)); }

  void ToArray(Scalar* out) const {
    Eigen::Map<Eigen::Matrix<Scalar, 4, 1>>{out} = quaternion_.coeffs();
    Eigen::Map<Vectors>{out + 4} = vectors_;
  }

  Plain Inverse() const {
    const Quaternion q_inv = quaternion_.conjugate();
    const Matrix3Type Ct = q_inv.toRotationMatrix();
    Vectors v;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        v.template segment<3>(3 * i) = -(Ct * vector(i));
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        v.template segment<3>(3 * (K + j)) = -bias(j);
      }
    return FromUnitQuaternionAndVectors(q_inv, v);
  }

  template <class A2>
  Plain operator*(const SEK3<Scalar, K, B, A2>& other) const {
    const Matrix3Type C = rotation();
    Vectors v;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        v.template segment<3>(3 * i) = vector(i) + C * other.vector(i);
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        v.template segment<3>(3 * (K + j)) = bias(j) + other.bias(j);
      }
    return FromUnitQuaternionAndVectors(quaternion_ * other.quaternion(), v);
  }

  // Action on a point: C p + t_K (the last vector, the position; SO(3): C p).
  Vector3Type Act(const Vector3Type& p) const {
    if constexpr (K == 0) {
      return quaternion_ * p;
    } else {
      return quaternion_ * p + vector(K - 1);
    }
  }

  static Plain Exp(const Tangent& xi) {
    const Vector3Type phi = xi.template head<3>();
    const Matrix3Type J = rotation::LeftJacobian(phi);
    Vectors v;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        v.template segment<3>(3 * i) = J * xi.template segment<3>(3 + 3 * i);
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        v.template segment<3>(3 * (K + j)) =
            xi.template segment<3>(BiasOffset(j));
      }
    return FromUnitQuaternionAndVectors(rotation::ExpQuaternion(phi), v);
  }

  Tangent Log() const {
    Tangent xi;
    const Vector3Type phi = rotation::LogQuaternion(Quaternion(quaternion_));
    xi.template head<3>() = phi;
    if constexpr (K > 0) {
      const Matrix3Type J_inv = rotation::LeftJacobianInverse(phi);
      if constexpr (K > 0)
        for (int i = 0; i < K; ++i) {
          xi.template segment<3>(VectorOffset(i)) = J_inv * vector(i);
        }
    }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        xi.template segment<3>(BiasOffset(j)) = bias(j);
      }
    return xi;
  }

  static MatrixType Hat(const Tangent& xi) {
    MatrixType m = MatrixType::Zero();
    m.template block<3, 3>(0, 0) =
        rotation::Skew<Scalar>(xi.template head<3>());
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        m.template block<3, 1>(0, 3 + i) =
            xi.template segment<3>(VectorOffset(i));
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        const int o = 3 + K + 4 * j;
        m.template block<3, 1>(o, o + 3) =
            xi.template segment<3>(BiasOffset(j));
      }
    return m;
  }

  static Tangent Vee(const MatrixType& m) {
    Tangent xi;
    xi.template head<3>() =
        rotation::Unskew<Scalar>(m.template block<3, 3>(0, 0));
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        xi.template segment<3>(VectorOffset(i)) =
            m.template block<3, 1>(0, 3 + i);
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        const int o = 3 + K + 4 * j;
        xi.template segment<3>(BiasOffset(j)) =
            m.template block<3, 1>(o, o + 3);
      }
    return xi;
  }

  MatrixType Matrix() const {
    MatrixType m = MatrixType::Identity();
    m.template block<3, 3>(0, 0) = rotation();
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        m.template block<3, 1>(0, 3 + i) = vector(i);
      }
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        const int o = 3 + K + 4 * j;
        m.template block<3, 1>(o, o + 3) = bias(j);
      }
    return m;
  }

  Jacobian Adjoint() const {
    Jacobian ad = Jacobian::Identity();
    const Matrix3Type C = rotation();
    ad.template block<3, 3>(0, 0) = C;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        const int o = VectorOffset(i);
        ad.template block<3, 3>(o, o) = C;
        ad.template block<3, 3>(o, 0) = rotation::Skew<Scalar>(vector(i)) * C;
      }
    return ad;
  }

  static Jacobian ad(const Tangent& xi) {
    Jacobian m = Jacobian::Zero();
    const Matrix3Type phi_hat = rotation::Skew<Scalar>(xi.template head<3>());
    m.template block<3, 3>(0, 0) = phi_hat;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        const int o = VectorOffset(i);
        m.template block<3, 3>(o, o) = phi_hat;
        m.template block<3, 3>(o, 0) =
            rotation::Skew<Scalar>(xi.template segment<3>(o));
      }
    return m;
  }

  static Jacobian Jl(const Tangent& xi) {
    const Vector3Type phi = xi.template head<3>();
    const Matrix3Type J = rotation::LeftJacobian(phi);
    Jacobian m = Jacobian::Identity();
    m.template block<3, 3>(0, 0) = J;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        const int o = VectorOffset(i);
        m.template block<3, 3>(o, o) = J;
        m.template block<3, 3>(o, 0) =
            rotation::QBlock<Scalar>(phi, xi.template segment<3>(o));
      }
    return m;
  }

  static Jacobian JlInv(const Tangent& xi) {
    const Vector3Type phi = xi.template head<3>();
    const Matrix3Type J_inv = rotation::LeftJacobianInverse(phi);
    Jacobian m = Jacobian::Identity();
    m.template block<3, 3>(0, 0) = J_inv;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        const int o = VectorOffset(i);
        m.template block<3, 3>(o, o) = J_inv;
        m.template block<3, 3>(o, 0) =
            -J_inv * rotation::QBlock<Scalar>(phi, xi.template segment<3>(o)) *
            J_inv;
      }
    return m;
  }

  static Jacobian Jr(const Tangent& xi) { return Jl(-xi); }
  static Jacobian JrInv(const Tangent& xi) { return JlInv(-xi); }

  // d Plus(X, d) / d d at d = 0 for Plus(X, d) = X Exp(d) (ambient x tangent).
  // Quaternion rows: q (x) [d_phi/2, 1] gives (1/2)[[w I + v^], [-v^T]];
  // vector rows: t_i + C rho_i gives C; biases: I.
  PlusJacobianType RightPlusJacobian() const {
    PlusJacobianType jac = PlusJacobianType::Zero();
    jac.template block<4, 3>(0, 0) = QuaternionPlusJacobian(Scalar(1));
    const Matrix3Type C = rotation();
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        jac.template block<3, 3>(4 + 3 * i, VectorOffset(i)) = C;
      }
    SetBiasIdentity(jac);
    return jac;
  }

  // Same for Plus(X, d) = Exp(d) X: quaternion rows (1/2)[[w I - v^], [-v^T]];
  // vector rows: Exp(phi) t_i + J rho_i gives -t_i^ for phi and I for rho_i.
  PlusJacobianType LeftPlusJacobian() const {
    PlusJacobianType jac = PlusJacobianType::Zero();
    jac.template block<4, 3>(0, 0) = QuaternionPlusJacobian(Scalar(-1));
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        jac.template block<3, 3>(4 + 3 * i, 0) =
            -rotation::Skew<Scalar>(vector(i));
        jac.template block<3, 3>(4 + 3 * i, VectorOffset(i)).setIdentity();
      }
    SetBiasIdentity(jac);
    return jac;
  }

  // d Minus(Y, X) / d Y at Y = X for Minus(Y, X) = Log(X^{-1} Y) (tangent x
  // ambient): phi ~ 2 vec(q_x^* (x) q_y) gives 2 [w I - v^, -v]; rho_i =
  // J^{-1} C^T (t_y - t_x) gives C^T.
  MinusJacobianType RightMinusJacobian() const {
    MinusJacobianType jac = MinusJacobianType::Zero();
    jac.template block<3, 4>(0, 0) = QuaternionMinusJacobian(Scalar(-1));
    const Matrix3Type Ct = rotation().transpose();
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        jac.template block<3, 3>(VectorOffset(i), 4 + 3 * i) = Ct;
      }
    SetBiasIdentity(jac);
    return jac;
  }

  // Same for Minus(Y, X) = Log(Y X^{-1}): phi rows 2 [w I + v^, -v] =: M;
  // rho_i = J^{-1} (t_y - C_y C_x^T t_x) gives t_i^ M for q_y and I for t_y.
  MinusJacobianType LeftMinusJacobian() const {
    MinusJacobianType jac = MinusJacobianType::Zero();
    const Eigen::Matrix<Scalar, 3, 4> M = QuaternionMinusJacobian(Scalar(1));
    jac.template block<3, 4>(0, 0) = M;
    if constexpr (K > 0)
      for (int i = 0; i < K; ++i) {
        jac.template block<3, 4>(VectorOffset(i), 0) =
            rotation::Skew<Scalar>(vector(i)) * M;
        jac.template block<3, 3>(VectorOffset(i), 4 + 3 * i).setIdentity();
      }
    SetBiasIdentity(jac);
    return jac;
  }

  // out = tangent * RightMinusJacobian() (rows x kNumParameters) from the
  // Minus Jacobian's blocks, without its zeros: the quaternion columns are the
  // rotation columns times its 3 x 4 block, vector i's are its own times C^T,
  // the biases' are copied. Every factor on the group hands Ceres its
  // Jacobians through this product (PerturbationManifold::TangentToAmbient),
  // at 15 rows about 450 multiply-adds against the whole product's 3600.
  template <int kRows>
  void TimesRightMinusJacobian(
      const Eigen::Matrix<Scalar, kRows, kDof>& tangent,
      Eigen::Map<RowMajorMatrix<Scalar, kRows, kNumParameters>> out) const {
    out.template leftCols<4>() = tangent.template leftCols<3>().lazyProduct(
        QuaternionMinusJacobian(Scalar(-1)));
    if constexpr (K > 0) {
      const Matrix3Type Ct = rotation().transpose();
      for (int i = 0; i < K; ++i) {
        out.template middleCols<3>(4 + 3 * i) =
            tangent.template middleCols<3>(VectorOffset(i)).lazyProduct(Ct);
      }
    }
    if constexpr (B > 0) {
      out.template rightCols<3 * B>() = tangent.template rightCols<3 * B>();
    }
  }

  // Same for LeftMinusJacobian(): vector i's rows add t_i^ M to the
  // quaternion columns, so those are (rotation columns + sum_i vector i's
  // columns t_i^) M; vector i's and the biases' columns are copied.
  template <int kRows>
  void TimesLeftMinusJacobian(
      const Eigen::Matrix<Scalar, kRows, kDof>& tangent,
      Eigen::Map<RowMajorMatrix<Scalar, kRows, kNumParameters>> out) const {
    Eigen::Matrix<Scalar, kRows, 3> rotation_columns =
        tangent.template leftCols<3>();
    if constexpr (K > 0) {
      for (int i = 0; i < K; ++i) {
        rotation_columns += tangent.template middleCols<3>(VectorOffset(i))
                                .lazyProduct(rotation::Skew<Scalar>(vector(i)));
        out.template middleCols<3>(4 + 3 * i) =
            tangent.template middleCols<3>(VectorOffset(i));
      }
    }
    out.template leftCols<4>() =
        rotation_columns.lazyProduct(QuaternionMinusJacobian(Scalar(1)));
    if constexpr (B > 0) {
      out.template rightCols<3 * B>() = tangent.template rightCols<3 * B>();
    }
  }

 private:
  // (1/2) [[w I + sign v^], [-v^T]]: sign +1 for q (x) dq, -1 for dq (x) q.
  Eigen::Matrix<Scalar, 4, 3> QuaternionPlusJacobian(const Scalar& sign) const {
    Eigen::Matrix<Scalar, 4, 3> j;
    const Vector3Type v = quaternion_.vec();
    j.template topRows<3>() =
        Scalar(0.5) *
        (quaternion_.w() * Matrix3Type::Identity() + sign * rotation::Skew(v));
    j.template bottomRows<1>() = Scalar(-0.5) * v.transpose();
    return j;
  }

  // 2 [w I + sign v^, -v]: sign -1 for vec(q_x^* (x) q_y), +1 for
  // vec(q_y (x) q_x^*).
  Eigen::Matrix<Scalar, 3, 4> QuaternionMinusJacobian(
      const Scalar& sign) const {
    Eigen::Matrix<Scalar, 3, 4> j;
    const Vector3Type v = quaternion_.vec();
    j.template leftCols<3>() =
        Scalar(2.0) *
        (quaternion_.w() * Matrix3Type::Identity() + sign * rotation::Skew(v));
    j.template rightCols<1>() = Scalar(-2.0) * v;
    return j;
  }

  template <class M>
  static void SetBiasIdentity(M& jac) {
    if constexpr (B > 0)
      for (int j = 0; j < B; ++j) {
        const int ambient = 4 + 3 * (K + j);
        const int tangent = BiasOffset(j);
        if constexpr (M::RowsAtCompileTime == kNumParameters) {
          jac.template block<3, 3>(ambient, tangent).setIdentity();
        } else {
          jac.template block<3, 3>(tangent, ambient).setIdentity();
        }
      }
  }

  typename internal::StorageOf<Quaternion, Access>::type quaternion_;
  typename internal::StorageOf<Vectors, Access>::type vectors_;
};

}  // namespace lieslam

#endif  // LIESLAM_LIE_SEK3_H_
