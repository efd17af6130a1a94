// Graduated non-convexity (GNC; Yang, Antonante, Tzoumas and Carlone, RA-L
// 2020) for pose graphs with wrong loop closures: the weights of the
// truncated least squares (TLS) or Geman-McClure (GM) surrogate, the
// control parameter's schedule, and the per-edge outcome of a robust solve.
//
// Edge i has the whitened residual r_i (its squared norm chi2_i = |r_i|^2)
// and the threshold c_i^2, the `inlier_probability` quantile of the
// chi-squared distribution of its dimension. GNC minimizes
// sum_i w_i chi2_i over the estimate, alternating with closed-form weights,
// while the control parameter mu moves the surrogate from a convex one to
// the robust cost (docs/THEORY.md, "Graduated non-convexity"):
//  - TLS, rho(r) = min(r^2, c^2); mu from c^2 / (2 r_max^2 - c^2) up by
//    the step factor; w = 1 for chi2 <= mu/(mu+1) c^2, 0 for chi2 >=
//    (mu+1)/mu c^2, sqrt(c^2 mu (mu+1) / chi2) - mu between.
//  - GM, rho(r) = c^2 r^2 / (c^2 + r^2); mu from 2 r_max^2 / c^2 down by the
//    step factor to 1; w = (mu c^2 / (chi2 + mu c^2))^2.
// r_max^2 / c^2 is the largest ratio chi2_i / c_i^2 at the start.
#ifndef LIESLAM_PGO_GNC_H_
#define LIESLAM_PGO_GNC_H_

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace lieslam {

enum class GncSurrogate { kTruncatedLeastSquares, kGemanMcClure };

// "gnc_tls" | "gnc_gm", the names of `pgo --robust`.
const char* GncSurrogateName(GncSurrogate surrogate);

// Which edges are inliers by assumption: they keep weight 1 throughout.
enum class KnownInliers { kNone, kOdometry, kList };

struct GncOptions {
  GncSurrogate surrogate = GncSurrogate::kTruncatedLeastSquares;
  KnownInliers known = KnownInliers::kNone;
  // kList: indices into the graph's edges (file order, 0-based), or the
  // file that OptimizeG2o reads them from (ReadEdgeIndices) when set.
  std::vector<int> known_edges;
  std::string known_edges_path;
  // Yang et al.'s factor: mu is multiplied (TLS) or divided (GM) by it
  // after every weight update.
  double mu_step = 1.4;
  // Each weighted solve warm-starts from the previous estimate and stops at
  // this many Levenberg-Marquardt iterations or this relative cost change
  // (Ceres's default; the inliers' final solve keeps the tight tolerances).
  // Few inexact steps are not enough: on MIT with 10% outliers from the
  // odometry start, 3 iterations (or conjugate-gradient steps) per solve
  // reject 8 of the 20 true loop closures, 20 exact ones none.
  int inner_iterations = 20;
  double inner_function_tolerance = 1e-6;
  // Their steps by at most this many Jacobi-preconditioned conjugate
  // gradient iterations on the normal equations instead of sparse Cholesky
  // (0): cheaper while the outliers' long edges fill the factor, but too
  // inexact on the bundled graphs (above).
  int inner_cg_iterations = 0;
  int max_outer_iterations = 200;
  // TLS has converged when every weight is exactly 0 or 1 (each residual
  // outside the band (mu/(mu+1), (mu+1)/mu) c^2: a tolerance on the weights
  // would count the tiny weights sqrt(mu c^2 / chi2) of the first, small mu
  // as zeros and stop at once); GM when mu has reached 1 and no weight
  // changed by more than this.
  double weight_tolerance = 1e-4;
};

// The GNC options that `pgo --robust=NAME --known_inliers=KNOWN` ask for:
// none unless NAME is gnc_tls or gnc_gm; KNOWN is none, odometry or the path
// of an edge list (read by OptimizeG2o).
std::optional<GncOptions> GncOptionsFromNames(const std::string& robust,
                                              const std::string& known);

// The weight of an edge with squared residual chi2 and threshold c2 at the
// control parameter mu.
double GncWeight(GncSurrogate surrogate, double chi2, double c2, double mu);
// The first mu for the largest ratio chi2 / c2 at the start (> 1; with none
// above 1 every edge is an inlier and there is nothing to graduate).
double GncInitialMu(GncSurrogate surrogate, double max_ratio);
// The next mu (GM: never below 1).
double GncNextMu(GncSurrogate surrogate, double mu, double step);

// What a robust solve made of one edge.
struct EdgeOutcome {
  int index = 0;  // into the graph's edges
  double chi2 = 0;       // |r|^2 at the solution (whitened, no loss)
  double threshold = 0;  // c^2
  // GNC's final weight, or the robust loss's rho'(chi2) (1 without one).
  double weight = 1;
  // GNC: kept in the final solve (known, or chi2 <= c^2 at GNC's
  // estimate); otherwise chi2 <= c^2 at the solution.
  bool inlier = true;
  bool known = false;
};

struct GncReport {
  GncSurrogate surrogate = GncSurrogate::kTruncatedLeastSquares;
  int outer_iterations = 0;  // weight updates
  int inner_iterations = 0;  // Levenberg-Marquardt iterations, all solves
  double final_mu = 0;
  // The weights met the convergence rule (else max_outer_iterations ended
  // it).
  bool converged = false;
  double time = 0;  // s, weighted solves and the inliers' solve
  int loop_closures = 0;
  int rejected_loop_closures = 0;
  int rejected_edges = 0;
  int known_inliers = 0;
  // sum chi2 / (residuals - free degrees of freedom) of the inliers at the
  // solution (0 without redundancy): near 1 when the file's information is
  // the measurements' inverse covariance. Far below 1 the chi-squared
  // thresholds are loose (docs/THEORY.md section 9).
  double variance_factor = 0;
};

// Edge indices, sorted and without repeats, from the list of
// `pgo --known_inliers=FILE`: one per line, the first comma- or
// space-separated field (the list `lieslam corrupt --truth` writes works);
// '#' comments, blank lines and a header line starting with a letter are
// skipped. Throws InputError "NAME:LINE: what" for anything else, or an
// index outside [0, num_edges).
std::vector<int> ReadEdgeIndices(std::istream& in, const std::string& name,
                                 int num_edges);
// The list in the file at `path` ("PATH: cannot open file" if it cannot be
// opened).
std::vector<int> ReadEdgeIndices(const std::string& path, int num_edges);

}  // namespace lieslam

#endif  // LIESLAM_PGO_GNC_H_
