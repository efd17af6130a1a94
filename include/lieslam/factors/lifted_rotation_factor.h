// The rotation term of SE-Sync's relaxed objective (docs/THEORY.md section 8)
// for an edge i -> j with measured rotation R_ij (d x d) and isotropic weight
// kappa, over lifted rotations Y_i, Y_j in St(d, r) (r x d, column-major;
// lieslam/lie/stiefel_manifold.h):
//
//   e = sqrt(kappa) vec(Y_j - Y_i R_ij)       (r d residuals),
//
// so that |e|^2 is the edge's kappa ||Y_j - Y_i R_ij||_F^2. Linear in Y, so
// the ambient Jacobians are constant (entry (a + r c) of vec is row a,
// column c):
//   de/dvec(Y_j) = sqrt(kappa) I,
//   de/dvec(Y_i) = -sqrt(kappa) (R_ij^T (x) I_r): d e_(a + r c) / d Y_i(a, c')
//                  = -sqrt(kappa) R_ij(c', c).
// Ceres multiplies them by the Stiefel manifold's PlusJacobian. Sizes are
// run-time (the staircase changes r); Evaluate does not allocate.
#ifndef LIESLAM_FACTORS_LIFTED_ROTATION_FACTOR_H_
#define LIESLAM_FACTORS_LIFTED_ROTATION_FACTOR_H_

#include <ceres/cost_function.h>

#include <Eigen/Core>

namespace lieslam {

class LiftedRotationFactor final : public ceres::CostFunction {
 public:
  // rotation: R_ij, d x d (d = 2 or 3); kappa > 0.
  LiftedRotationFactor(const Eigen::Matrix3d& rotation, int dim, double kappa,
                       int rank);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix3d rotation_;
  int dim_;
  int rank_;
  double sqrt_kappa_;
};

}  // namespace lieslam

#endif  // LIESLAM_FACTORS_LIFTED_ROTATION_FACTOR_H_
