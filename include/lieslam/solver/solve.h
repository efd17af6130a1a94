// One solve of a Ceres problem, the same for every problem of lieslam (pose
// graphs, IMU and gyro-velocity batch SLAM): the trust-region strategy behind
// the shared --solver flag, the options every solve takes, and the report
// built from ceres::Solver::Summary.
#ifndef LIESLAM_SOLVER_SOLVE_H_
#define LIESLAM_SOLVER_SOLVE_H_

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace lieslam {

enum class SolverKind { kLevenbergMarquardt, kDogleg, kGaussNewton };

// "lm" | "dogleg" | "gauss_newton"; throws std::invalid_argument otherwise.
SolverKind ParseSolverKind(const std::string& name);
// The inverse of ParseSolverKind.
const char* SolverKindName(SolverKind kind);

// Sets the trust-region strategy. kGaussNewton is Levenberg-Marquardt with an
// effectively unbounded trust region (the damping diag(J^T J) / radius is
// negligible) that accepts any decrease: plain Gauss-Newton steps, as in the
// thesis.
void SetTrustRegionStrategy(SolverKind kind, ceres::Solver::Options* options);

// The options of one solve; the defaults are the command line's.
struct SolveOptions {
  SolverKind solver = SolverKind::kLevenbergMarquardt;
  // 0: only evaluate the cost at the initial estimate (pose graphs).
  int max_iterations = 100;
  int threads = 1;
  // Keep a per-iteration record where the problem has one (the IMU batch
  // SLAM's errors against the truth after every iteration).
  bool record_iterations = false;
  // Polled after every solver iteration (StopCallback): true ends the solve
  // there, with the estimate so far (Ceres's USER_SUCCESS). The Python
  // package polls the interpreter's signals.
  std::function<bool()> should_stop;
};

// What a solve did, from Ceres's summary.
struct SolveReport {
  // Ceres's cost 0.5 * sum r^2 (robustified where a loss is set).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  // Iterations after the initial point (Ceres's list starts with iteration
  // 0) and factorizations (Levenberg-Marquardt: one per iteration; dogleg
  // reuses the last one after a rejected step).
  int iterations = 0;
  int linear_solves = 0;
  // Ceres's termination: CONVERGENCE; NO_CONVERGENCE (an iteration or time
  // limit: the estimate is usable but not a minimum); FAILURE.
  bool converged = false;
  bool failed = false;
  std::string termination;  // "CONVERGENCE", ...
  std::string message;      // Ceres's reason, e.g. "Function tolerance ..."
  double wall_time = 0.0;           // s, the whole solve
  double evaluation_time = 0.0;     // s, residuals and Jacobians
  double linear_solver_time = 0.0;  // s
  // Wall time of iterations 1..iterations (s): the first also runs the
  // symbolic analysis of the linear solver and first touches its buffers.
  std::vector<double> iteration_times;
  // Of each of those, the time in Ceres's trust-region step solver (s): the
  // linear solve (J^T J, factorization, triangular solves).
  std::vector<double> iteration_step_solver_times;
};

// Ends a solve, keeping its estimate, once `should_stop` returns true. Add
// it to the Ceres options' callbacks when SolveOptions::should_stop is set;
// it must outlive the solve.
class StopCallback final : public ceres::IterationCallback {
 public:
  explicit StopCallback(const std::function<bool()>& should_stop)
      : should_stop_(should_stop) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override;

 private:
  const std::function<bool()>& should_stop_;
};

// The report of a finished ceres::Solve; wall_time is Ceres's total time.
SolveReport ReportFromSummary(const ceres::Solver::Summary& summary);

// "TERMINATION: message", as pose-graph summaries print it; the termination
// alone when there is no message (an evaluation without iterations).
std::string TerminationWithMessage(const SolveReport& report);

// Problems with at least this many parameters factor with CHOLMOD's
// supernodal Cholesky, smaller ones with Eigen's simplicial one. Measured on
// the IMU batch SLAM of the default scenario at growing lengths (16
// parameters a state), linear-solver time of a solve, Eigen vs CHOLMOD: 1e3
// states 0.066 vs 0.087 s, 3e3 0.219 vs 0.276 s, 1e4 1.05-1.09 vs 1.01-1.04 s,
// 3e4 2.7-3.7 vs 1.7-1.8 s, 1e5 (one iteration) 11.4 vs 4.1 s
// (docs/notebook/2026-12-13-imu-scaling.md, "Scaling with the trajectory
// length"). The gyro-velocity problems use the same threshold unmeasured;
// Starry Night (under 15,000 parameters) is far below it.
constexpr int kSupernodalFromParameters = 150000;

// Estimated multiply-adds of one sparse Cholesky factorization of normal
// equations whose parameter blocks (of sizes block_sizes) are coupled by the
// index pairs `couplings` (blocks sharing a residual): with the factor L of
// the block pattern under an AMD ordering, the sum over scalar columns of the
// squared column count, b_j (sum_{i in column j of L} b_i)^2 per block
// column j.
double CholeskyFactorMultiplyAdds(
    const std::vector<int>& block_sizes,
    const std::vector<std::pair<int, int>>& couplings);

// From this many estimated multiply-adds (CholeskyFactorMultiplyAdds) a pose
// graph's normal equations go to CHOLMOD's supernodal factorization, below
// it to Eigen's simplicial one: the supernodal one runs its dense fronts on
// BLAS-3, which pays only when they are wide. Measured (`lieslam bench-pgo
// --bench_mode=strategies`, one pgo solve, median of 5, simplicial against
// supernodal): smallGrid3D (4.6e6 multiply-adds) 16 vs 21 ms, manhattan
// (7.3e6) 71 vs 75 ms, parking-garage (2.4e7) 155 vs 216 ms, sphere2500
// (5.7e8) 857 vs 391 ms; the threshold lies between the last two
// (docs/PERFORMANCE.md, "Sparse factorization of pose graphs").
constexpr double kSupernodalFromMultiplyAdds = 1e8;

// The Ceres options of the batch SLAM solves (IMU and gyro-velocity) of a
// problem with `num_parameters` parameters: trust region of options.solver,
// sparse normal Cholesky (Eigen's simplicial or, from
// kSupernodalFromParameters, CHOLMOD's supernodal factorization),
// convergence tolerances tight enough that solves reaching the same minimum
// agree on its cost to far better than 1e-6 relative.
ceres::Solver::Options BatchSlamSolverOptions(const SolveOptions& options,
                                              int num_parameters);

// "converged: yes|no (TERMINATION)": the status line every solve command
// prints and writes as the first comment of its output files.
std::string ConvergenceStatus(bool converged, const std::string& termination);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_SOLVE_H_
