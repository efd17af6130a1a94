// Marginal covariances of a least-squares solution at the cost of one sparse
// Cholesky factorization: the requested blocks of (J^T J)^{-1} by selected
// inversion (the Takahashi recurrences) on the pattern of CHOLMOD's
// supernodal factor (docs/THEORY.md, "Marginal covariances").
//
// J is the Jacobian of the whitened (and robustified) residuals with respect
// to the tangent spaces of the variable parameter blocks, so the blocks are
// covariances in those tangent spaces, in the manifold's perturbation
// convention. Held (constant) blocks are not columns of J: the gauge they fix
// is part of the model, as in ceres::Covariance.
#ifndef LIESLAM_SOLVER_MARGINALS_H_
#define LIESLAM_SOLVER_MARGINALS_H_

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace lieslam {

// J^T J is singular to working precision: a gauge freedom not fixed, or a
// state no measurement determines. The message names the block.
class SingularInformationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the time of one computation went (s).
struct MarginalsTiming {
  double analyze = 0;      // J^T J, the ordering and the symbolic factorization
  double factorize = 0;    // numeric supernodal Cholesky of J^T J
  double invert = 0;       // selected inversion on the factor's pattern
  double extract = 0;      // copying the requested blocks out
  double nonzeros_in_factor = 0;
};

class Marginals {
 public:
  // `jacobian` has its columns in blocks of `block_sizes` (in order; they sum
  // to its column count). Computes the covariance of each block in `blocks`
  // and the cross-covariance of each pair in `off_diagonal` (a, b) with
  // a != b, which must lie on the factor's pattern (two blocks that share a
  // residual always do); only the part of the inverse these need is
  // computed. Throws SingularInformationError as above and
  // std::invalid_argument for sizes, blocks or pairs that do not fit the
  // Jacobian.
  Marginals(const ceres::CRSMatrix& jacobian, std::vector<int> block_sizes,
            const std::vector<int>& blocks,
            const std::vector<std::pair<int, int>>& off_diagonal = {});

  int num_blocks() const { return static_cast<int>(block_sizes_.size()); }
  // The covariance of requested block a (size_a x size_a); throws
  // std::out_of_range for a block that was not requested.
  const Eigen::MatrixXd& Block(int a) const;
  // The cross-covariance E[d_a d_b^T] of a requested pair, either order, or
  // Block(a) for a == b; throws std::out_of_range for a pair that was not
  // requested.
  Eigen::MatrixXd Block(int a, int b) const;
  const MarginalsTiming& timing() const { return timing_; }

 private:
  std::vector<int> block_sizes_;
  std::vector<Eigen::MatrixXd> diagonal_;
  std::map<std::pair<int, int>, Eigen::MatrixXd> off_diagonal_;
  MarginalsTiming timing_;
};

// The covariance of each of `blocks` (parameter blocks of `problem`, none
// held constant) in its tangent space, at the problem's current values,
// marginalizing every other variable block of the problem (none asked for:
// none returned). Sets the BLAS (OpenBLAS: process-wide) to `threads`
// threads, as the solves do. Throws as Marginals does, std::invalid_argument for a
// block that is not a variable block of `problem`, and std::runtime_error
// for a Jacobian that cannot be evaluated or is not finite.
std::vector<Eigen::MatrixXd> CovarianceBlocks(
    ceres::Problem& problem, const std::vector<const double*>& blocks,
    int threads = 1, MarginalsTiming* timing = nullptr);

}  // namespace lieslam

#endif  // LIESLAM_SOLVER_MARGINALS_H_
