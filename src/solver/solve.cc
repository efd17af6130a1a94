#include "lieslam/solver/solve.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <stdexcept>

namespace lieslam {

SolverKind ParseSolverKind(const std::string& name) {
  for (SolverKind kind : {SolverKind::kGaussNewton,
                          SolverKind::kLevenbergMarquardt, SolverKind::kDogleg}) {
    if (name == SolverKindName(kind)) return kind;
  }
  throw std::invalid_argument(
      "--solver must be gauss_newton, lm or dogleg, got '" + name + "'");
}

const char* SolverKindName(SolverKind kind) {
  switch (kind) {
    case SolverKind::kGaussNewton:
      return "gauss_newton";
    case SolverKind::kLevenbergMarquardt:
      return "lm";
    case SolverKind::kDogleg:
      return "dogleg";
  }
  return "";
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

SolveReport ReportFromSummary(const ceres::Solver::Summary& summary) {
  SolveReport report;
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.iterations = static_cast<int>(summary.iterations.size()) - 1;
  report.linear_solves = summary.num_linear_solves;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.failed = summary.termination_type == ceres::FAILURE ||
                  summary.termination_type == ceres::USER_FAILURE;
  report.termination = ceres::TerminationTypeToString(summary.termination_type);
  report.message = summary.message;
  report.wall_time = summary.total_time_in_seconds;
  report.evaluation_time = summary.residual_evaluation_time_in_seconds +
                           summary.jacobian_evaluation_time_in_seconds;
  report.linear_solver_time = summary.linear_solver_time_in_seconds;
  for (size_t i = 1; i < summary.iterations.size(); ++i) {
    report.iteration_times.push_back(
        summary.iterations[i].iteration_time_in_seconds);
    report.iteration_step_solver_times.push_back(
        summary.iterations[i].step_solver_time_in_seconds);
  }
  return report;
}

std::string TerminationWithMessage(const SolveReport& report) {
  if (report.message.empty()) return report.termination;
  return report.termination + ": " + report.message;
}

double CholeskyFactorMultiplyAdds(
    const std::vector<int>& block_sizes,
    const std::vector<std::pair<int, int>>& couplings) {
  const int n = static_cast<int>(block_sizes.size());
  if (n == 0) return 0.0;
  // The block graph's Laplacian plus the identity: positive definite, with
  // the normal equations' block pattern. Eigen's simplicial factor stores
  // every structural nonzero, so its pattern is the symbolic one.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(n + 4 * couplings.size());
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, 1.0);
  for (const auto& [a, b] : couplings) {
    if (a == b) continue;
    entries.emplace_back(a, a, 1.0);
    entries.emplace_back(b, b, 1.0);
    entries.emplace_back(a, b, -1.0);
    entries.emplace_back(b, a, -1.0);
  }
  Eigen::SparseMatrix<double> laplacian(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                             Eigen::AMDOrdering<int>>
      factor(laplacian);
  if (factor.info() != Eigen::Success) return 0.0;
  const Eigen::SparseMatrix<double> lower = factor.matrixL();
  // Row r of the permuted factor is block permuted_to_block[r].
  const Eigen::VectorXi permuted_to_block = factor.permutationPinv().indices();
  double multiply_adds = 0.0;
  for (int j = 0; j < n; ++j) {
    double rows = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(lower, j); it; ++it) {
      rows += block_sizes[permuted_to_block[it.row()]];
    }
    multiply_adds += block_sizes[permuted_to_block[j]] * rows * rows;
  }
  return multiply_adds;
}

ceres::Solver::Options BatchSlamSolverOptions(const SolveOptions& solve,
                                              int num_parameters) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  // The states form a block-tridiagonal chain coupled to few landmarks: a
  // fill-reducing sparse Cholesky of the normal equations is the cheapest.
  // Eigen's simplicial factorization suits the narrow band of a short run
  // better than CHOLMOD's supernodal one; once the factor outgrows the caches
  // the supernodal one's dense blocks win (kSupernodalFromParameters).
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type =
      num_parameters >= kSupernodalFromParameters ? ceres::SUITE_SPARSE
                                                 : ceres::EIGEN_SPARSE;
  options.max_num_iterations = solve.max_iterations;
  options.num_threads = solve.threads;
  // Tight enough that the six exact IMU approaches agree on the final cost to
  // far better than 1e-6 relative (one Gauss-Newton step past these changes
  // the cost by less than 1e-12 relative).
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  SetTrustRegionStrategy(solve.solver, &options);
  return options;
}

ceres::CallbackReturnType StopCallback::operator()(
    const ceres::IterationSummary& /*summary*/) {
  return should_stop_() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                        : ceres::SOLVER_CONTINUE;
}

std::string ConvergenceStatus(bool converged, const std::string& termination) {
  return std::string("converged: ") + (converged ? "yes" : "no") + " (" +
         termination + ")";
}

}  // namespace lieslam
