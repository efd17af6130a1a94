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

// The Ceres options of the batch SLAM solves (IMU and gyro-velocity):
// trust region of `kind`, sparse normal Cholesky with Eigen's simplicial
// factorization, convergence tolerances tight enough that solves reaching
// the same minimum agree on its cost to far better than 1e-6 relative.
ceres::Solver::Options BatchSlamSolverOptions(SolverKind kind,
                                              int max_iterations, int threads);

// "converged: yes|no (TERMINATION)": the status line every solve command
// prints and writes as the first comment of its output files.
std::string ConvergenceStatus(bool converged, const std::string& termination);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_CHOICE_H_
