#include "lieslam/factors/lifted_translation_factor.h"

#include <cmath>

namespace lieslam {

LiftedTranslationFactor::LiftedTranslationFactor(
    const Eigen::Vector3d& translation, int dim, double tau, int rank)
    : translation_(translation), dim_(dim), rank_(rank), sqrt_tau_(std::sqrt(tau)) {
  set_num_residuals(rank);
  mutable_parameter_block_sizes()->assign({rank, rank, rank * dim});
}

bool LiftedTranslationFactor::Evaluate(double const* const* parameters,
                                       double* residuals,
                                       double** jacobians) const {
  const int r = rank_, d = dim_;
  const double* ti = parameters[0];
  const double* tj = parameters[1];
  const double* yi = parameters[2];
  for (int a = 0; a < r; ++a) {
    double rotated = 0.0;
    for (int c = 0; c < d; ++c) rotated += yi[a + r * c] * translation_(c);
    residuals[a] = sqrt_tau_ * (tj[a] - ti[a] - rotated);
  }
  if (jacobians == nullptr) return true;
  for (int block = 0; block < 2; ++block) {
    double* j = jacobians[block];
    if (j == nullptr) continue;
    const double sign = block == 0 ? -sqrt_tau_ : sqrt_tau_;
    for (int i = 0; i < r * r; ++i) j[i] = 0.0;
    for (int a = 0; a < r; ++a) j[a * r + a] = sign;
  }
  if (jacobians[2] != nullptr) {
    double* j = jacobians[2];  // row-major r x r d
    for (int i = 0; i < r * r * d; ++i) j[i] = 0.0;
    for (int a = 0; a < r; ++a) {
      for (int c = 0; c < d; ++c) {
        j[a * (r * d) + a + r * c] = -sqrt_tau_ * translation_(c);
      }
    }
  }
  return true;
}

}  // namespace lieslam
