#include "lieslam/lie/stiefel_manifold.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lieslam {
namespace {

constexpr int kMaxDim = 3;
// r x d, r x r, d x d and d^2 x d^2 work matrices of fixed maximum size.
using Tall = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                           Eigen::ColMajor, kMaxStiefelRank, kMaxDim>;
using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                             Eigen::ColMajor, kMaxStiefelRank, kMaxStiefelRank>;
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                            Eigen::ColMajor, kMaxDim, kMaxDim>;
using Lyapunov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                               Eigen::ColMajor, kMaxDim * kMaxDim,
                               kMaxDim * kMaxDim>;
using LyapunovVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor,
                                     kMaxDim * kMaxDim, 1>;

Eigen::Map<const Eigen::MatrixXd> View(const double* x, int rows, int cols) {
  return Eigen::Map<const Eigen::MatrixXd>(x, rows, cols);
}

// Y_perp: the last r - d columns of the Householder QR factor of Y.
Square Complement(const Tall& y) {
  const int r = static_cast<int>(y.rows()), d = static_cast<int>(y.cols());
  const Eigen::HouseholderQR<Tall> qr(y);
  Square q = Square::Identity(r, r);
  q.applyOnTheLeft(qr.householderQ());
  return q.rightCols(r - d);
}

// xi = Y Omega + Y_perp K for the coordinates `delta` (header comment).
Tall TangentVector(const Tall& y, const double* delta) {
  const int r = static_cast<int>(y.rows()), d = static_cast<int>(y.cols());
  Small omega = Small::Zero(d, d);
  int k = 0;
  for (int a = 0; a < d; ++a) {
    for (int b = a + 1; b < d; ++b, ++k) {
      omega(a, b) = delta[k] / std::sqrt(2.0);
      omega(b, a) = -omega(a, b);
    }
  }
  Tall xi = y * omega;
  if (r > d) {
    const Square perp = Complement(y);
    for (int l = 0; l < d; ++l) {
      for (int p = 0; p < r - d; ++p, ++k) xi.col(l) += delta[k] * perp.col(p);
    }
  }
  return xi;
}

// Z (Z^T Z)^{-1/2}, the closest matrix with orthonormal columns; false when
// Z^T Z is not positive definite.
bool PolarFactor(const Tall& z, double* out) {
  const Small gram = z.transpose() * z;
  const Eigen::SelfAdjointEigenSolver<Small> eigen(gram);
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 0)) {
    return false;
  }
  const Small inverse_sqrt =
      eigen.eigenvectors() *
      eigen.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
      eigen.eigenvectors().transpose();
  Eigen::Map<Eigen::MatrixXd>(out, z.rows(), z.cols()) = z * inverse_sqrt;
  return true;
}

}  // namespace

StiefelManifold::StiefelManifold(int rank, int dim) : rank_(rank), dim_(dim) {
  if (dim < 2 || dim > kMaxDim || rank < dim || rank > kMaxStiefelRank) {
    throw std::invalid_argument(
        "StiefelManifold: need 2 <= d <= 3 and d <= r <= " +
        std::to_string(kMaxStiefelRank) + ", got r = " + std::to_string(rank) +
        ", d = " + std::to_string(dim));
  }
}

bool StiefelManifold::Plus(const double* x, const double* delta,
                           double* x_plus_delta) const {
  const Tall y = View(x, rank_, dim_);
  return PolarFactor(y + TangentVector(y, delta), x_plus_delta);
}

bool StiefelManifold::PlusJacobian(const double* x, double* jacobian) const {
  const int r = rank_, d = dim_, tangent = TangentSize();
  const Tall y = View(x, r, d);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                           Eigen::RowMajor>>
      b(jacobian, r * d, tangent);
  b.setZero();
  // Column k of B is vec of the k-th basis tangent vector; entry (row i,
  // column c) of Y sits at i + r c.
  int k = 0;
  for (int a = 0; a < d; ++a) {
    for (int c = a + 1; c < d; ++c, ++k) {
      // Y (E_ac - E_ca) / sqrt(2): column c is Y_a, column a is -Y_c.
      b.block(r * c, k, r, 1) = y.col(a) / std::sqrt(2.0);
      b.block(r * a, k, r, 1) = -y.col(c) / std::sqrt(2.0);
    }
  }
  if (r > d) {
    const Square perp = Complement(y);
    for (int l = 0; l < d; ++l) {
      for (int p = 0; p < r - d; ++p, ++k) b.block(r * l, k, r, 1) = perp.col(p);
    }
  }
  return true;
}

bool StiefelManifold::Minus(const double* y, const double* x,
                            double* y_minus_x) const {
  const int r = rank_, d = dim_;
  const Tall base = View(x, r, d);
  const Tall target = View(y, r, d);
  const Small a = base.transpose() * target;
  // vec(A M + M A^T) = 2 vec(I) over the column-major vec(M): entry (i, j)
  // of A M is sum_k A(i, k) M(k, j), of M A^T sum_k M(i, k) A(j, k).
  Lyapunov system = Lyapunov::Zero(d * d, d * d);
  LyapunovVector rhs = LyapunovVector::Zero(d * d);
  for (int j = 0; j < d; ++j) {
    for (int i = 0; i < d; ++i) {
      const int equation = i + d * j;
      for (int k = 0; k < d; ++k) {
        system(equation, k + d * j) += a(i, k);
        system(equation, i + d * k) += a(j, k);
      }
      if (i == j) rhs(equation) = 2.0;
    }
  }
  const Eigen::FullPivLU<Lyapunov> lu(system);
  if (!lu.isInvertible()) return false;
  const LyapunovVector m_vec = lu.solve(rhs);
  Small m = Eigen::Map<const Small>(m_vec.data(), d, d);
  m = 0.5 * (m + m.transpose()).eval();
  if (Eigen::LLT<Small>(m).info() != Eigen::Success) return false;
  const Tall xi = target * m - base;
  const Small omega = base.transpose() * xi;
  int k = 0;
  for (int i = 0; i < d; ++i) {
    for (int j = i + 1; j < d; ++j, ++k) {
      // Omega is skew up to rounding; its skew part's (i, j) entry times
      // sqrt(2) is the coordinate.
      y_minus_x[k] = (omega(i, j) - omega(j, i)) / std::sqrt(2.0);
    }
  }
  if (r > d) {
    const Square perp = Complement(base);
    const Square coefficients = perp.transpose() * xi;
    for (int l = 0; l < d; ++l) {
      for (int p = 0; p < r - d; ++p, ++k) y_minus_x[k] = coefficients(p, l);
    }
  }
  return true;
}

bool StiefelManifold::MinusJacobian(const double* x, double* jacobian) const {
  using Basis = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                              Eigen::RowMajor, kMaxStiefelRank * kMaxDim,
                              kMaxStiefelRank * kMaxDim>;
  Basis b(AmbientSize(), TangentSize());
  PlusJacobian(x, b.data());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                           Eigen::RowMajor>>(jacobian, TangentSize(),
                                             AmbientSize()) = b.transpose();
  return true;
}

}  // namespace lieslam
