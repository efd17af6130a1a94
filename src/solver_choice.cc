#include "lieslam/solver_choice.h"

#include <stdexcept>

namespace lieslam {

SolverKind ParseSolverKind(const std::string& name) {
  if (name == "gauss_newton") return SolverKind::kGaussNewton;
  if (name == "lm") return SolverKind::kLevenbergMarquardt;
  if (name == "dogleg") return SolverKind::kDogleg;
  throw std::invalid_argument(
      "--solver must be gauss_newton, lm or dogleg, got '" + name + "'");
}

void SetTrustRegionStrategy(SolverKind kind, ceres::Solver::Options* options) {
  switch (kind) {
    case SolverKind::kGaussNewton:
      options->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      options->initial_trust_region_radius = 1e16;
      options->max_trust_region_radius = 1e32;
      options->min_relative_decrease = 1e-12;
      break;
    case SolverKind::kLevenbergMarquardt:
      options->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      break;
    case SolverKind::kDogleg:
      options->trust_region_strategy_type = ceres::DOGLEG;
      break;
  }
}

}  // namespace lieslam
