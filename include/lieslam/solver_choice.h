// The trust-region strategy behind the shared --solver flag, one definition for
// every solve command (pose graphs and IMU SLAM).
#ifndef LIESLAM_SOLVER_CHOICE_H_
#define LIESLAM_SOLVER_CHOICE_H_

#include <ceres/solver.h>

#include <string>

namespace lieslam {

enum class SolverKind { kLevenbergMarquardt, kDogleg, kGaussNewton };

// "lm" | "dogleg" | "gauss_newton"; throws std::invalid_argument otherwise.
SolverKind ParseSolverKind(const std::string& name);

// Sets the trust-region strategy. kGaussNewton is Levenberg-Marquardt with an
// effectively unbounded trust region (the damping diag(J^T J) / radius is
// negligible) that accepts any decrease: plain Gauss-Newton steps, as in the
// thesis.
void SetTrustRegionStrategy(SolverKind kind, ceres::Solver::Options* options);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_CHOICE_H_
