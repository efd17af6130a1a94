// The translation term of SE-Sync's relaxed objective (docs/THEORY.md
// section 8) for an edge i -> j with measured translation t_ij (d) and
// isotropic weight tau, over lifted translations t_i, t_j in R^r and the
// lifted rotation Y_i in St(d, r) (r x d, column-major):
//
//   e = sqrt(tau) (t_j - t_i - Y_i t_ij)      (r residuals),
//
// so that |e|^2 is the edge's tau ||t_j - t_i - Y_i t_ij||^2. Linear, with
// constant ambient Jacobians:
//   de/dt_j = sqrt(tau) I,  de/dt_i = -sqrt(tau) I,
//   de_a / dY_i(a, c) = -sqrt(tau) t_ij(c)   (column-major vec(Y_i)).
// Sizes are run-time; Evaluate does not allocate.
#ifndef LIESLAM_FACTORS_LIFTED_TRANSLATION_FACTOR_H_
#define LIESLAM_FACTORS_LIFTED_TRANSLATION_FACTOR_H_

#include <ceres/cost_function.h>

#include <Eigen/Core>

namespace lieslam {

class LiftedTranslationFactor final : public ceres::CostFunction {
 public:
  // translation: t_ij, its first d entries used (d = 2 or 3); tau > 0.
  // Parameter blocks: t_i, t_j, Y_i.
  LiftedTranslationFactor(const Eigen::Vector3d& translation, int dim,
                          double tau, int rank);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d translation_;
  int dim_;
  int rank_;
  double sqrt_tau_;
};

}  // namespace lieslam

#endif  // LIESLAM_FACTORS_LIFTED_TRANSLATION_FACTOR_H_
