// The Stiefel manifold St(d, r) = {Y in R^{r x d} : Y^T Y = I_d} as a Ceres
// manifold, for the rank-r relaxation of pose-graph optimization
// (lieslam/pgo/certification.h, docs/THEORY.md section 8). Not a group: the
// lifted rotations of SE-Sync live here.
//
// Storage: Y column-major, r d doubles. Tangent space at Y:
//   T_Y = {Y Omega + Y_perp K : Omega skew d x d, K (r - d) x d},
// of dimension d (d - 1) / 2 + (r - d) d, with Y_perp the last r - d columns
// of the Householder QR factor Q of Y (a fixed function of Y, so Plus and
// Minus agree on the basis). Coordinates: first delta_ab, a < b (row-major
// over the upper triangle), for Y (E_ab - E_ba) / sqrt(2); then K
// column-major. The basis is orthonormal in the Frobenius inner product, so
// PlusJacobian is its r d x T matrix B and MinusJacobian is B^T.
//
// Plus is the polar retraction
//   Plus(Y, delta) = (Y + xi) (I + xi^T xi)^{-1/2},  xi = B delta
// ((Y + xi)^T (Y + xi) = I + xi^T xi because Y^T xi is skew). Minus(Y2, Y) is
// its exact inverse: Y + xi = Y2 M with M symmetric positive definite, and
// Y^T xi skew gives the Lyapunov equation A M + M A^T = 2 I, A = Y^T Y2,
// solved as a d^2 x d^2 linear system; then xi = Y2 M - Y. It exists while
// Y2 is near Y (A near I); Minus returns false when the system is singular
// or M is not positive definite.
//
// Sizes are run-time (d = 2 or 3; d <= r <= kMaxStiefelRank); the work
// matrices have fixed maximum sizes, so Plus and Minus do not allocate.
#ifndef LIESLAM_LIE_STIEFEL_MANIFOLD_H_
#define LIESLAM_LIE_STIEFEL_MANIFOLD_H_

#include <ceres/manifold.h>

namespace lieslam {

// The largest rank the staircase may lift to.
constexpr int kMaxStiefelRank = 16;

class StiefelManifold final : public ceres::Manifold {
 public:
  // Throws std::invalid_argument unless 2 <= dim <= 3 and
  // dim <= rank <= kMaxStiefelRank.
  StiefelManifold(int rank, int dim);

  int rank() const { return rank_; }
  int dim() const { return dim_; }

  int AmbientSize() const override { return rank_ * dim_; }
  int TangentSize() const override {
    return dim_ * (dim_ - 1) / 2 + (rank_ - dim_) * dim_;
  }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  int rank_;
  int dim_;
};

}  // namespace lieslam

#endif  // LIESLAM_LIE_STIEFEL_MANIFOLD_H_
