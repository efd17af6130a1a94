// The rank-r relaxation of pose-graph optimization with the translations
// eliminated, as a smooth problem on St(d, r)^n, and a Riemannian
// trust-region method for it (docs/THEORY.md section 8.2).
//
// Variable. V = Y^T, d n x r: pose i owns rows d i .. d i + d - 1 (Y_i^T,
// Y_i in St(d, r)). Storing Y transposed makes every product with the data
// a sparse times dense product with r columns, and every solve a sparse
// triangular solve with r right-hand sides.
//
// Objective. With M the data matrix of certification.h split into its
// translation block L (the tau-weighted graph Laplacian, n x n), B = M_tY
// and M_YY, the translations minimizing F for given rotations are
// T(V) = -L^+ B V (n x r, t_1 = 0: L's null vector is the common shift), and
//   f(V) = min_T F(T, V) = tr(V^T Q V),  Q = M_YY - B^T L^+ B
// (SE-Sync's "simplified" form). f and its Euclidean gradient
// G = 2 Q V = dF/dY at T(V) (the envelope theorem) are evaluated edge by
// edge from the residuals at (T(V), V), a sum of squares: tr(V^T Q V) itself
// cancels terms of the size of tau ||t||^2.
//   Tangent space at V: rows Z_i with sym(Z_i V_i^T) = 0 (Y_i^T Z_i skew),
//   the projection Proj_V(Z)_i = Z_i - sym(Z_i V_i^T) V_i (V_i the d x r
//   rows of pose i).
//   Riemannian gradient  grad f = Proj_V(G).
//   Riemannian Hessian   Hess f[Z] = Proj_V(2 Q Z - 2 Lambda Z) with
//   Lambda_i = sym(V_i G_i^T) / 2: the Euclidean Hessian 2 Q plus the
//   curvature (Weingarten) term of the Stiefel factors, which Gauss-Newton
//   on residuals drops. At a critical point Lambda is the certificate's
//   multiplier. Q Z = M_YY Z - B^T (L^+ (B Z)) costs one sparse product and
//   one solve with the factor of L.
//   Retraction: polar on each block, (G_i)^{-1/2} (V_i + Z_i) with
//   G_i = (V_i + Z_i)(V_i + Z_i)^T.
//
// Preconditioner: P = M + lambda I, Cholesky-factored once for a staircase
// (M does not depend on the rank), lambda = (Gershgorin bound on
// lambda_max(M)) / kPreconditionerConditionNumber. Q^{-1} is the Y block of
// M^{-1}, so a residual R is preconditioned as Proj_V(Z) with
// [X; Z] = P^{-1} [0; R]: symmetric positive definite on the tangent space.
//
// Method: Absil, Baker and Gallivan's trust region with Steihaug-Toint
// truncated conjugate gradients in the preconditioner's norm, inner stop
// ||r_k|| <= max(||r_0|| min(kappa, ||r_0||^theta), half the outer target)
// for superlinear convergence without solving past what the outer loop asks.
#ifndef LIESLAM_SRC_PGO_RIEMANNIAN_TRUST_REGION_H_
#define LIESLAM_SRC_PGO_RIEMANNIAN_TRUST_REGION_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "lieslam/pgo/certification.h"

namespace lieslam {

// The preconditioner's condition-number bound. SE-Sync takes 1e6; with
// lieslam's cruder lambda_max (Gershgorin, not Lanczos) 1e8 halves the CG
// iterations on parking-garage (whose rotation weights reach down to 2e-9:
// 513 at 1e6, 237 at 1e8, 268 at 1e10 with rejected first steps) and
// changes none of the other benchmark graphs by more than a few.
constexpr double kPreconditionerConditionNumber = 1e8;

// Column of t_i in X (r x (d + 1) n); Y_i follows in the next d columns.
inline int TranslationColumn(int pose, int dim) { return (dim + 1) * pose; }

// The sparse data matrix M with F(X) = tr(X M X^T), both triangles.
Eigen::SparseMatrix<double> DataMatrix(const IsotropicGraph& graph);

class LiftedProblem {
 public:
  using Matrix = Eigen::MatrixXd;
  using SparseMatrix = Eigen::SparseMatrix<double>;
  // data: the graph's data matrix (certification.h layout, both triangles).
  // Throws std::runtime_error if the Laplacian cannot be factored.
  LiftedProblem(const IsotropicGraph& graph, const SparseMatrix& data);
  ~LiftedProblem();

  int dim() const { return dim_; }
  int num_poses() const { return num_poses_; }

  // T(V), n x r.
  Matrix OptimalTranslations(const Matrix& v) const;
  // F at (T, V) from the residuals, with dF/dY (d n x r) in *gradient_y.
  double EvaluateResiduals(const Matrix& t, const Matrix& v, Matrix* gradient_y) const;
  // f(V) and G = 2 Q V.
  double Evaluate(const Matrix& v, Matrix* euclidean_gradient) const {
    return EvaluateResiduals(OptimalTranslations(v), v, euclidean_gradient);
  }
  // Lambda_i = sym(V_i G_i^T) / 2, stacked d x (d n).
  Matrix Multipliers(const Matrix& v, const Matrix& euclidean_gradient) const;
  // grad f = Proj_V(G).
  Matrix Gradient(const Matrix& v, const Matrix& euclidean_gradient) const;
  // Hess f[z] at v with its multipliers (tangent z).
  Matrix HessianProduct(const Matrix& v, const Matrix& multipliers,
                        const Matrix& z) const;
  // Proj_V in place.
  void Project(const Matrix& v, Matrix* z) const;
  Matrix Retract(const Matrix& v, const Matrix& z) const;
  // Proj_V of the Y block of P^{-1} [0; r]. P is factored on the first
  // call; throws std::runtime_error if that fails.
  Matrix Precondition(const Matrix& v, const Matrix& r) const;
  // Factorizations of P so far (0 or 1).
  int factorizations() const;

  // V of X (r x (d + 1) n, certification.h's layout), and X of V with T(V).
  Matrix RotationsOf(const Eigen::MatrixXd& x) const;
  Eigen::MatrixXd LiftedOf(const Matrix& v) const;

 private:
  std::vector<IsotropicEdge> edges_;
  int dim_;
  int num_poses_;
  SparseMatrix rotation_block_;  // M_YY
  SparseMatrix coupling_;        // B = M_tY
  // The Cholesky factors of L without pose 1's row and column (positive
  // definite: the graph is connected) and of P = M + lambda I in the order
  // [t_1 .. t_n, Y rows]; defined in the source, which alone sees CHOLMOD.
  struct Factors;
  std::unique_ptr<Factors> factors_;
};

struct TrustRegionOptions {
  // Stop when ||grad f||_F <= gradient_tolerance * max(1, ||grad f(V_0)||_F)
  // (the certificate's Lambda is exact only at a critical point).
  double gradient_tolerance = 1e-6;
  // or when an accepted step changes f by less than this, relative.
  double function_tolerance = 1e-15;
  int max_iterations = 500;
  int max_cg_iterations = 1000;
  // Steihaug-Toint's inner stop.
  double cg_kappa = 0.1;
  double cg_theta = 1.0;
};

struct TrustRegionSummary {
  int iterations = 0;     // outer steps
  int cg_iterations = 0;  // Hessian-vector products
  double gradient_norm = 0.0;  // ||grad f|| at the end
  // Stopped by the gradient or the function tolerance, not the iteration
  // limit or a collapsed radius.
  bool converged = false;
};

// Minimizes f from *v (feasible: every block's rows orthonormal).
TrustRegionSummary MinimizeTrustRegion(const LiftedProblem& problem,
                                       const TrustRegionOptions& options,
                                       Eigen::MatrixXd* v);

}  // namespace lieslam

#endif  // LIESLAM_SRC_PGO_RIEMANNIAN_TRUST_REGION_H_
