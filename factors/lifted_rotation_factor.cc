#include "lieslam/factors/lifted_rotation_factor.h"

#include <cmath>

namespace lieslam {

LiftedRotationFactor::LiftedRotationFactor(const Eigen::Matrix3d& rotation,
                                           int dim, double kappa, int rank)
    : rotation_(rotation), dim_(dim), rank_(rank), sqrt_kappa_(std::sqrt(kappa)) {
  set_num_residuals(rank * dim);
  mutable_parameter_block_sizes()->assign({rank * dim, rank * dim});
}

bool LiftedRotationFactor::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  const int r = rank_, d = dim_, n = r * d;
  const double* yi = parameters[0];
  const double* yj = parameters[1];
  for (int c = 0; c < d; ++c) {
    for (int a = 0; a < r; ++a) {
      double yi_r = 0.0;
      for (int k = 0; k < d; ++k) yi_r += yi[a + r * k] * rotation_(k, c);
      residuals[a + r * c] = sqrt_kappa_ * (yj[a + r * c] - yi_r);
    }
  }
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    double* j = jacobians[0];  // row-major n x n
    for (int i = 0; i < n * n; ++i) j[i] = 0.0;
    for (int c = 0; c < d; ++c) {
      for (int a = 0; a < r; ++a) {
        for (int k = 0; k < d; ++k) {
          j[(a + r * c) * n + a + r * k] = -sqrt_kappa_ * rotation_(k, c);
        }
      }
    }
  }
  if (jacobians[1] != nullptr) {
    double* j = jacobians[1];
    for (int i = 0; i < n * n; ++i) j[i] = 0.0;
    for (int i = 0; i < n; ++i) j[i * n + i] = sqrt_kappa_;
  }
  return true;
}

}  // namespace lieslam
